"""Parameter sweeps: a named sweep of config `sweeps:` expands into scenes (plain dicts).

A sweep takes a base scene and changes any of its keys, over a grid (every combination of the
axes) and/or a list of points (each combined with every grid combination):

    e_phi:
      base: paper_tight
      grid: {tangential_restitution: [0.5, 1.0], phi: [1.1, 2.0], transient: [20, 320]}
      per_disk: [transient, collisions]      # these values are collisions per disk

Keys listed in `per_disk` (run lengths and sampling intervals, dotted for observables) are
given in collisions per disk, both in the axes and as the base's value divided by its N; the
scene gets value x N, so every N sees the same number of collisions per disk.

Names derive from the values that the sweep varies (`sw_e0p5_phi1p1_tight_tr20`), so a point
has the same name in every sweep and is simulated once. A point equal to an existing scene
(a paper scene, after defaults) reuses that scene's name and runs. Every expanded scene is
checked as config scenes are (the schema's scene definition, src/edmd/pipeline/config.py), the
message naming the sweep, the point and the key. Pure Python; tests: tests/test_sweeps.py.
"""

from __future__ import annotations

import copy
import itertools
import math
import json
import re
from dataclasses import dataclass, field

from edmd.pipeline.config import ConfigError, check_scene, load_schema

# Short labels of the keys in scene names; other keys use their own name (dots -> _).
ALIASES = {"tangential_restitution": "e", "normal_restitution": "r", "transient": "tr",
           "collisions": "obs", "geometry": "", "boundary": ""}
ELASTIC = {"tangential_restitution": 1.0, "normal_restitution": 1.0}


@dataclass
class Point:
    """One point of a sweep: the scene that runs it and the values the sweep set."""

    scene: str  # scene name (a sweep scene, or an existing scene it equals)
    values: dict  # {key: value as written in the sweep (per disk for per_disk keys)}
    n_disks: int
    reused: bool  # True: an existing config scene, simulated by the paper's rules
    control: str | None = None  # the e = r = 1 scene with every other key equal, if any


@dataclass
class SweepPlan:
    scenes: dict = field(default_factory=dict)  # {name: scene} new scenes only
    points: dict = field(default_factory=dict)  # {sweep: [Point]}
    per_disk: dict = field(default_factory=dict)  # {sweep: [keys]}
    bases: dict = field(default_factory=dict)  # {sweep: base scene name}
    same_as: dict = field(default_factory=dict)  # {sized scene: config scene it runs again}

    def scene_names(self, sweep: str, reused: bool | None = None) -> list[str]:
        return [p.scene for p in self.points[sweep] if reused is None or p.reused == reused]


def get_key(scene: dict, key: str):
    node = scene
    for part in key.split("."):
        node = node[part]
    return node


def set_key(scene: dict, key: str, value):
    parts = key.split(".")
    node = scene
    for part in parts[:-1]:
        node = node.setdefault(part, {})
    node[parts[-1]] = value


def _has(scene: dict, key: str) -> bool:
    try:
        get_key(scene, key)
        return True
    except (KeyError, TypeError):
        return False


def value_label(value) -> str:
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, (int, float)):
        text = f"{value:g}"
    else:
        text = str(value)
    return re.sub(r"[^A-Za-z0-9]", "", text.replace(".", "p").replace("-", "m"))


def scene_name(values: dict, order: list[str]) -> str:
    """sw_<alias><value>_...: deterministic in the values, in the sweep's key order (keys a
    point does not set are left out)."""
    parts = [ALIASES.get(k, k.replace(".", "_")) + value_label(values[k]) for k in order
             if k in values]
    return "sw_" + "_".join(parts)


def canonical(scene: dict) -> str:
    return json.dumps(scene, sort_keys=True)


def _n_disks(scene: dict) -> int:
    return scene["lx"] * scene["ly"]


# Each point is checked and planned when the workflow is read (about a millisecond each) and
# becomes a scene of its own: 2,000 points keep `snakemake -n` within seconds.
MAX_POINTS = 2000


def _combinations(sweep: str, cfg: dict):
    """[(values, where)] of a sweep: grid x points, in config order; `where` names the entry."""
    grid = cfg.get("grid") or {}
    points = cfg.get("points") or [{}]
    for key, values in grid.items():
        if not isinstance(values, list) or not values:
            raise ConfigError(f"sweeps.{sweep}.grid.{key} = {values!r}: must be a non-empty "
                              "list of values")
        if len(set(map(json.dumps, values))) < len(values):
            raise ConfigError(f"sweeps.{sweep}.grid.{key} = {values!r}: repeats a value")
    count = math.prod(len(values) for values in grid.values()) * len(points)
    if count > MAX_POINTS:
        raise ConfigError(f"sweeps.{sweep}: {count} points (grid x points) is more than "
                          f"{MAX_POINTS}, the points planned in seconds; use fewer values or "
                          "split the sweep")
    seen = {}
    for i, point in enumerate(points):
        if not isinstance(point, dict):
            raise ConfigError(f"sweeps.{sweep}.points[{i}] = {point!r}: must be a mapping "
                              "of scene keys to values")
        clash = set(point) & set(grid)
        if clash:
            raise ConfigError(f"sweeps.{sweep}.points[{i}]: key {sorted(clash)[0]} is also a "
                              "grid axis; give it in one place")
        key = canonical(point)
        if key in seen:
            raise ConfigError(f"sweeps.{sweep}.points[{i}] repeats points[{seen[key]}]")
        seen[key] = i
        for combo in itertools.product(*grid.values()):
            values = {**point, **dict(zip(grid, combo))}
            yield values, (f"points[{i}]" if cfg.get("points") else "grid")


def _check(sweep: str, where: str, values: dict, scene: dict, schema, analysis):
    """The checks of a config scene (pipeline.config.check_scene), the message renamed to the
    sweep and its point."""
    label = ", ".join(f"{k}={v}" for k, v in values.items())
    prefix = f"sweeps.{sweep}.{where} ({label})"
    try:
        check_scene("__point__", scene, schema, analysis)
    except ConfigError as err:
        text = str(err).replace("scenes.__point__", prefix)
        raise ConfigError(text.replace("scene __point__", prefix)) from None


def expand_sweeps(sweeps: dict, scenes: dict, schema, analysis: dict) -> SweepPlan:
    """Expand config `sweeps:` against config `scenes:` (defaults filled in, as check_config
    leaves them). Raises ConfigError naming the sweep, the point and the key."""
    schema = load_schema(schema)
    plan = SweepPlan()
    by_content = {canonical(s): name for name, s in scenes.items()}
    config_scenes = dict(by_content)
    for sweep, cfg in (sweeps or {}).items():
        base_name = cfg.get("base")
        if base_name not in scenes:
            raise ConfigError(f"sweeps.{sweep}.base = {base_name!r}: must name a scene "
                              f"({', '.join(scenes)})")
        base = scenes[base_name]
        per_disk = list(cfg.get("per_disk") or [])
        for key in per_disk:
            if not _has(base, key) or isinstance(get_key(base, key), bool) or not isinstance(
                    get_key(base, key), int):
                raise ConfigError(f"sweeps.{sweep}.per_disk: {key!r} must be an integer key "
                                  f"of base scene {base_name} (a run length or interval)")
        n_base = _n_disks(base)
        # A point whose seeds a precision sizes is its own scene (no other sweep's, nor a
        # config scene's, ensemble of another size): its content includes the targets.
        sized = {k: cfg[k] for k in ("precision", "max_seeds") if cfg.get("precision")}
        _check_precision(sweep, cfg, base)
        combos = list(_combinations(sweep, cfg))
        order = list(dict.fromkeys(k for values, _ in combos for k in values))
        points = []
        for values, where in combos:
            scene = copy.deepcopy(base)
            for key, value in values.items():
                if key in per_disk:
                    continue
                set_key(scene, key, value)
            n = _n_disks(scene)
            for key in per_disk:
                per = values[key] if key in values else get_key(base, key) / n_base
                total = per * n
                if abs(total - round(total)) > 1e-9 or round(total) < 1:
                    raise ConfigError(
                        f"sweeps.{sweep}.{where} ({key}={per:g} per disk): {per:g} x N = "
                        f"{total:g} collisions for N = {n}; must be a positive integer")
                set_key(scene, key, int(round(total)))
            _check(sweep, where, values, scene, schema, analysis)
            content = canonical({"scene": scene, **sized} if sized else scene)
            if content in by_content:
                name = by_content[content]
            else:
                name = scene_name(values, order) + ("_sized" if sized else "")
                if name in scenes or name in plan.scenes:
                    raise ConfigError(f"sweeps.{sweep}.{where}: scene name {name} already "
                                      "names a different scene")
                by_content[content] = name
                plan.scenes[name] = scene
                if sized and canonical(scene) in config_scenes:
                    plan.same_as[name] = config_scenes[canonical(scene)]
            if any(p.scene == name for p in points):
                continue  # two entries describing one scene: run once
            points.append(Point(scene=name, values=values, n_disks=n,
                                reused=name in scenes))
        all_scenes = {**scenes, **plan.scenes}
        for p in points:
            scene = all_scenes[p.scene]
            elastic = copy.deepcopy(scene)
            elastic.update(ELASTIC)
            if canonical(elastic) != canonical(scene):
                p.control = by_content.get(canonical(
                    {"scene": elastic, **sized} if sized else elastic))
        sizes = sorted({p.n_disks for p in points})
        for n in cfg.get("equal_cooling") or []:
            if n not in sizes or n == n_base:
                raise ConfigError(f"sweeps.{sweep}.equal_cooling: N = {n} is not a size of the "
                                  f"sweep other than its base's {n_base} "
                                  f"({', '.join(map(str, sizes))})")
        plan.points[sweep] = points
        plan.per_disk[sweep] = per_disk
        plan.bases[sweep] = base_name
    return plan


def _check_precision(sweep: str, cfg: dict, base: dict):
    """precision: {measure: positive standard error} of measures of the sweep table, a cap
    of seeds no smaller than the first round."""
    from edmd.pipeline.sweep_table import MEASURES

    for measure, target in (cfg.get("precision") or {}).items():
        if measure not in MEASURES:
            raise ConfigError(f"sweeps.{sweep}.precision.{measure}: not a measure of the "
                              f"sweep table ({', '.join(MEASURES)})")
        if isinstance(target, bool) or not isinstance(target, (int, float)) or target <= 0:
            raise ConfigError(f"sweeps.{sweep}.precision.{measure} = {target!r}: must be a "
                              "positive standard error")
    if cfg.get("precision") and cfg.get("max_seeds", 0) < base["seeds"]:
        raise ConfigError(f"sweeps.{sweep}.max_seeds = {cfg.get('max_seeds')!r}: with "
                          f"precision, must be at least the first round's {base['seeds']} "
                          "seeds")


def cooling_pairs(plan: SweepPlan, sweep: str, scenes: dict, sizes) -> dict:
    """{point scene: reference scene} of a sweep over N with equal_cooling: every inelastic
    point whose N is one of `sizes` and not the base's, paired with the point at the base's N
    that has the same values otherwise."""
    base_n = _n_disks(scenes[plan.bases[sweep]])
    points = plan.points[sweep]
    same = ("geometry", "phi", "tangential_restitution", "normal_restitution",
            "moment_of_inertia", "roughness", "boundary")

    def key(p):
        s = scenes[p.scene]
        return tuple(json.dumps(s.get(k)) for k in same)

    refs = {key(p): p.scene for p in points if p.n_disks == base_n}
    return {p.scene: refs[key(p)] for p in points
            if p.n_disks != base_n and p.n_disks in sizes and not is_elastic(scenes[p.scene])
            and key(p) in refs}


def is_elastic(scene: dict) -> bool:
    return all(scene[k] == v for k, v in ELASTIC.items())


def job_batches(plan: SweepPlan, sweep: str, jobs: int, cost) -> dict:
    """{job name: [scene]}: the sweep's new points in `jobs` jobs of near-equal cost
    (longest first into the cheapest job), each job's scenes in sweep order."""
    todo = [p.scene for p in plan.points[sweep] if not p.reused]
    if not todo:
        return {}
    k = max(1, min(jobs, len(todo)))
    loads, members = [0.0] * k, [[] for _ in range(k)]
    for scene in sorted(todo, key=lambda s: -cost(s)):
        j = loads.index(min(loads))
        loads[j] += cost(scene)
        members[j].append(scene)
    rank = {s: i for i, s in enumerate(todo)}
    width = len(str(k))
    return {f"job{j + 1:0{width}d}": sorted(m, key=rank.get) for j, m in enumerate(members)
            if m}


def scaled_analysis(analysis: dict, plan: SweepPlan, sweep: str, base: dict, scene: dict):
    """The analysis settings for a sweep scene: the spectrum's sampling interval scales with
    N when the energy stride does (the same number of samples per run at every N)."""
    out = copy.deepcopy(analysis)
    if "observables.energy.stride" in plan.per_disk[sweep]:
        factor = _n_disks(scene) / _n_disks(base)
        every = out["spectrum"]["sample_every"] * factor
        if abs(every - round(every)) > 1e-9:
            raise ConfigError(f"sweeps.{sweep}: analysis.spectrum.sample_every x N / N_base = "
                              f"{every:g} for N = {_n_disks(scene)}; must be an integer")
        out["spectrum"]["sample_every"] = int(round(every))
    return out
