"""The scenes of a pipeline config: how each scene's keys are completed, and what it runs.

A scene's keys come from, in order of precedence:
1. the scene itself (config `scenes.<name>`);
2. for the rotating control of a reading (rough disks that rotate, elastic), the keys the
   reading's control sets itself, so that it differs from that control by rotation alone;
3. for the elastic control of a reading and its rotating control, e = r = 1
   (CONTROL_DEFAULTS);
4. for the control, the stationary scene, the rotating scenes and the rotating control of a
   reading, that reading's paper scene, so that an edited paper scene (phi, N, seeds,
   lengths, observables) carries them with it and the comparison stays like with like;
5. `scene_defaults:`, the keys every scene shares;
6. the schema's defaults (workflow/schemas/config.schema.yaml, filled in by pipeline.config).
Mappings (`observables`) merge key by key. `run_spec` is the one mapping from a complete
scene to the fields of the engine's RunSpec (src/edmd/sim/spec.py).
"""

from __future__ import annotations

import copy

# What makes a control elastic; the control's own keys still win (pipeline.config then refuses
# a control that is not elastic).
CONTROL_DEFAULTS = {"tangential_restitution": 1.0, "normal_restitution": 1.0}
DERIVED_ROLES = ("control", "stationary", "rotating", "rotating_control")
CONTROL_ROLES = ("control", "rotating_control")


def reading_roles(pair: dict):
    """(role, scene) of every scene a reading names; each of the list `rotating` is a
    role "rotating"."""
    for role, scene in pair.items():
        if role == "rotating" and isinstance(scene, list):
            yield from ((role, s) for s in scene)
        else:
            yield role, scene


def merged(*layers: dict) -> dict:
    """The layers merged left to right (later wins); mappings merge key by key."""
    out: dict = {}
    for layer in layers:
        for key, value in layer.items():
            if isinstance(value, dict) and isinstance(out.get(key), dict):
                out[key] = merged(out[key], value)
            else:
                out[key] = copy.deepcopy(value)
    return out


def base_scenes(readings: dict) -> dict:
    """{scene: (reading, role)} of every control and stationary scene: the paper scene of
    that reading is its base. Raises ValueError (a message naming the key) when a scene
    serves two readings or roles, or derives from a scene that derives itself."""
    roles: dict = {}
    for reading, pair in readings.items():
        for role, scene in reading_roles(pair):
            if scene in roles:
                other = roles[scene]
                raise ValueError(
                    f"readings.{reading}.{role} = {scene!r}: that scene is already the "
                    f"{other[1]} of reading {other[0]}; a scene serves one reading and role")
            roles[scene] = (reading, role)
    return {scene: (reading, role) for scene, (reading, role) in roles.items()
            if role in DERIVED_ROLES}


def expand_scenes(scenes: dict, readings: dict, defaults: dict | None = None) -> dict:
    """Every scene with the keys it inherits (see the module docstring; schema defaults are
    not filled in here). A reading naming a missing scene raises ValueError."""
    for reading, pair in readings.items():
        for role, scene in reading_roles(pair):
            if scene not in scenes:
                import difflib

                near = difflib.get_close_matches(scene, list(scenes), n=1)
                hint = f" (did you mean '{near[0]}'?)" if near else ""
                raise ValueError(f"readings.{reading}.{role} = {scene!r}: no such scene{hint}; "
                                 f"scenes are {', '.join(scenes)}")
    derived = base_scenes(readings)
    defaults = defaults or {}
    out = {}
    for name, own in scenes.items():
        if name in derived:
            reading, role = derived[name]
            paper = scenes[readings[reading]["paper"]]
            role_defaults = CONTROL_DEFAULTS if role in CONTROL_ROLES else {}
            control = scenes[readings[reading]["control"]] if role == "rotating_control" else {}
            out[name] = merged(defaults, paper, role_defaults, control, own)
        else:
            out[name] = merged(defaults, own)
    return out


def trace_disks(n_disks: int, count: int) -> list[int]:
    """`count` disk indices spread evenly over 0 .. n_disks - 1."""
    count = min(count, n_disks)
    return sorted({int(round(i * (n_disks - 1) / max(count - 1, 1))) for i in range(count)})


# RunSpec field -> the scene key it comes from (for messages that name the config key).
SPEC_KEYS = {
    "seed": "first_seed",
    "collisions": "collisions",
    "log_energy_stride": "observables.energy.stride",
    "snapshot_every": "observables.snapshots.every",
    "snapshot_start": "transient",
    "trace_every": "observables.traces.every",
    "trace_start": "transient",
    "trace_disks": "observables.traces.disks",
}


def run_spec(s: dict) -> dict:
    """The RunSpec fields of a complete scene (without the seed): the run simulates the
    transient and the observation in one, and records only the observables the scene names."""
    obs = s["observables"]
    return dict(
        geometry=s["geometry"],
        boundary=s["boundary"],
        lx=s["lx"],
        ly=s["ly"],
        phi=s["phi"],
        tangential_restitution=s["tangential_restitution"],
        normal_restitution=s["normal_restitution"],
        collisions=s["transient"] + s["collisions"],
        count_walls=s["count_walls"],
        log_energy_stride=obs["energy"]["stride"] if "energy" in obs else 0,
        snapshot_every=obs["snapshots"]["every"] if "snapshots" in obs else 0,
        snapshot_start=s["transient"] if "snapshots" in obs else 0,
        trace_every=obs["traces"]["every"] if "traces" in obs else 0,
        trace_start=s["transient"] if "traces" in obs else 0,
        trace_disks=(trace_disks(s["lx"] * s["ly"], obs["traces"]["disks"])
                     if "traces" in obs else []),
        # Rough disks only (a roughness without rotation is passed on: RunSpec refuses it),
        # so that the run description of the others stays as it was.
        **({"moment_of_inertia": s["moment_of_inertia"], "roughness": s.get("roughness")}
           if s["moment_of_inertia"] > 0 or "roughness" in s else {}),
    )


def movie_scenes(scenes: dict, readings: dict, every_per_disk: int) -> dict:
    """{movie_<scene>: scene} for the paper scene and the control of every reading, and its
    first rotating scene: the scene with one seed, its energy series and a snapshot every
    `every_per_disk` collisions per disk over the observation, and nothing else. Derived
    like the controls, so an edited paper scene moves its movie too."""
    out = {}
    for pair in readings.values():
        for name in [pair["paper"], pair["control"], *pair.get("rotating", [])[:1]]:
            s = scenes[name]
            n = s["lx"] * s["ly"]
            observables = {"snapshots": {"every": every_per_disk * n}}
            if "energy" in s["observables"]:
                observables["energy"] = dict(s["observables"]["energy"])
            out[f"movie_{name}"] = dict(copy.deepcopy(s), seeds=1, observables=observables)
    return out


def roughness(s: dict) -> float:
    """beta of a rotating scene: its `roughness`, or -e (the infinite-inertia limit)."""
    beta = s.get("roughness")
    return -s["tangential_restitution"] if beta is None else beta


def scene_info(name: str, s: dict) -> dict:
    """What every table row, figure title and caption states about a scene."""
    return dict(
        scene=name,
        geometry=s["geometry"],
        phi=s["phi"],
        e=s["tangential_restitution"],
        r=s["normal_restitution"],
        n_disks=s["lx"] * s["ly"],
        lx=s["lx"],
        ly=s["ly"],
        seeds=s["seeds"],
        first_seed=s["first_seed"],
        transient=s["transient"],
        collisions=s["collisions"],
        count_walls=s["count_walls"],
        # Rough disks: what replaces e in every label (alpha is r).
        **({"kappa": s["moment_of_inertia"], "beta": roughness(s)}
           if s["moment_of_inertia"] > 0 else {}),
    )
