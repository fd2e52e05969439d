"""Checks of a pipeline config (config/*.yaml) with one-line messages that name the key.

`check_config(config, schema)` is the one validation path of the workflow
(workflow/rules/common.smk calls it), in three steps:
1. types, ranges and key names: the JSON schema (workflow/schemas/config.schema.yaml),
   checked by jsonschema, its first error reported as one line naming the dotted key, the
   value and what is allowed:
       scenes.paper_tight.colisions: unknown key (did you mean 'collisions'?); allowed here: ...
       scenes.paper_tight.tangential_restitution = 1.5: must be a number in [0, 1]
2. the scenes completed (edmd.pipeline.scenes: scene_defaults, a control or stationary scene from its
   reading's paper scene) and the schema's defaults filled in;
3. what one key cannot say alone (`check_cross_keys`): every scene mapped once to the
   engine's RunSpec (edmd.pipeline.scenes.run_spec) and checked by RunSpec.validate, its message
   named as the scene's key (its memory against this machine's included); the sampling the
   analyses need; readings that pair an inelastic paper scene with an elastic control of the
   same geometry; few enough simulate jobs to plan.
Config files themselves are read strictly first (`load_config_file`: duplicate keys and YAML
errors named with file and line).
"""

from __future__ import annotations

import copy
import dataclasses
import difflib
import functools
import math
from pathlib import Path

from edmd.pipeline import scenes as scene_keys
from edmd.analysis.spectra import samples_for_fit
from edmd.sim.spec import RunSpec, SpecError

SPEC_FIELDS = {f.name for f in dataclasses.fields(RunSpec)}


class ConfigError(ValueError):
    """A config value is not allowed; the message is one line naming the dotted key."""


# ----------------------------------------------------------------------------- helpers
def _show(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _fail(path: str, value, allowed: str):
    raise ConfigError(f"{path} = {_show(value)}: must be {allowed}")


def _join(path: str, key) -> str:
    return f"{path}.{key}" if path else str(key)


def _fmt(x) -> str:
    return f"{x:g}" if isinstance(x, float) else str(x)


def _hint(word, options) -> str:
    near = difflib.get_close_matches(str(word), [str(o) for o in options], n=1, cutoff=0.5)
    return f" (did you mean '{near[0]}'?)" if near else ""


def load_schema(schema) -> dict:
    if isinstance(schema, dict):
        return schema
    import yaml

    # libyaml's parser when present: the schema is read on every Snakemake start.
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    return yaml.load(Path(schema).read_text(), Loader=loader)


# ----------------------------------------------------------------------------- 1. the schema
@functools.cache  # built once: a sweep checks every one of its points (hundreds) alike
def _validator_classes():
    """jsonschema's Draft 2020-12 validator, strict about numbers (4.0 is not a seed count,
    nan is not a restitution) and names (a `pattern:` matches the whole string: jsonschema's
    re.search with "...$" accepts a trailing newline), and the same validator filling in
    `default:` values."""
    import re

    from jsonschema import Draft202012Validator, ValidationError, validators

    def integer(checker, x):
        return isinstance(x, int) and not isinstance(x, bool)

    def number(checker, x):
        return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)

    types = Draft202012Validator.TYPE_CHECKER.redefine_many(
        {"integer": integer, "number": number})

    def full_match(validator, pattern, instance, schema):
        if validator.is_type(instance, "string") and not re.fullmatch(pattern, instance):
            yield ValidationError(f"{instance!r} does not match {pattern!r}")

    strict = validators.extend(Draft202012Validator, {"pattern": full_match},
                               type_checker=types)
    check_properties = Draft202012Validator.VALIDATORS["properties"]

    def fill_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for key, sub in properties.items():
                if key not in instance and "default" in sub:
                    instance[key] = copy.deepcopy(sub["default"])
        yield from check_properties(validator, properties, instance, schema)

    return strict, validators.extend(strict, {"properties": fill_defaults})


TYPES = {"object": "a mapping", "array": "a list", "string": "a string",
         "integer": "an integer", "number": "a number", "boolean": "true or false"}


def _range(schema: dict) -> str:
    """'a number in [0, 1]', 'a positive integer (>= 1)', ... from the schema's bounds."""
    what = "an integer" if schema.get("type") == "integer" else "a number"
    lo, hi = schema.get("minimum"), schema.get("maximum")
    xlo, xhi = schema.get("exclusiveMinimum"), schema.get("exclusiveMaximum")
    if what == "an integer" and lo == 1 and hi is None and xhi is None:
        return "a positive integer (>= 1)"
    left = f"[{_fmt(lo)}" if lo is not None else f"({_fmt(xlo)}" if xlo is not None else None
    right = f"{_fmt(hi)}]" if hi is not None else f"{_fmt(xhi)})" if xhi is not None else None
    if left and right:
        return f"{what} in {left}, {right}"
    if left:
        return f"{what} {'>=' if lo is not None else '>'} {left[1:]}"
    return f"{what} {'<=' if hi is not None else '<'} {right[:-1]}"


def _message(error) -> str:
    """One line for a jsonschema error: the dotted key, the value, what is allowed."""
    path = ".".join(str(p) for p in error.absolute_path)
    kind, schema, value = error.validator, error.schema, error.instance
    if "propertyNames" in error.schema_path:  # a bad key: value is the key itself
        key = _join(path, value)
        if kind == "enum":
            return (f"{key}: unknown key{_hint(value, schema['enum'])}; allowed here: "
                    f"{', '.join(schema['enum'])}")
        return f"{key}: bad name {value!r}: must match {schema['pattern']} (letters, digits, _)"
    where = path or "(the config)"
    if kind == "type":
        allowed = TYPES[schema["type"]]
        if schema["type"] == "number" and isinstance(value, float):
            allowed = "a finite number"
        return f"{where} = {_show(value)}: must be {allowed}"
    if kind == "enum":
        return (f"{where} = {_show(value)}: must be one of "
                f"{', '.join(map(str, schema['enum']))}{_hint(value, schema['enum'])}")
    if kind in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        return f"{where} = {_show(value)}: must be {_range(schema)}"
    if kind == "additionalProperties":
        allowed = list(schema.get("properties", {}))
        extra = [k for k in value if k not in allowed]
        return (f"{_join(path, extra[0])}: unknown key{_hint(extra[0], allowed)}; allowed "
                f"here: {', '.join(allowed)}")
    if kind == "required":
        missing = [k for k in schema["required"] if k not in value]
        return f"{_join(path, missing[0])}: missing (required)"
    if kind == "minProperties":
        return f"{where} = {_show(value)}: must be a mapping with at least " \
               f"{schema['minProperties']} entry"
    return f"{where} = {_show(value)}: {error.message}"


def check_schema(config: dict, schema: dict):
    """Types, ranges and key names; raise ConfigError naming the first bad key."""
    strict, _ = _validator_classes()
    errors = sorted(strict(schema).iter_errors(config),
                    key=lambda e: (len(e.absolute_path), list(map(str, e.absolute_path))))
    if errors:
        raise ConfigError(_message(errors[0]))


def fill_defaults(config: dict, schema: dict) -> dict:
    """The schema's `default:` values filled into `config` (as snakemake.utils.validate)."""
    _, filling = _validator_classes()
    for _error in filling(schema).iter_errors(config):
        pass  # already reported by check_schema; a filled default is valid by the schema
    return config


# ----------------------------------------------------------------------------- 3. cross-key checks
def _check_run_spec(name: str, s: dict):
    """The engine's validation of the scene's run (the one scene -> RunSpec mapping), its
    message named as the scene's config key."""
    try:
        RunSpec(**scene_keys.run_spec(s), seed=s["first_seed"]).validate()
    except SpecError as err:
        text = str(err)
        field = text.split(" ", 1)[0]
        if field not in SPEC_FIELDS:  # a bound of the whole run (its memory)
            raise ConfigError(f"scenes.{name}: {text}") from None
        key = scene_keys.SPEC_KEYS.get(field, field)
        raise ConfigError(f"scenes.{name}.{key}{text[len(field):]}") from None


# Collisions per CPU second of the engine in its slowest measured state, a dilute gas (area
# fraction 0.02: 0.09e6; dense states run at 0.6e6 to 2e6): a run's time is estimated from it,
# so the estimate errs on the long side.
SLOWEST_RATE = 1e5


def _check_time(name: str, s: dict, limits: dict):
    """The run's estimated CPU time within limits.cpu_hours_per_run."""
    collisions = s["transient"] + s["collisions"]
    hours = collisions / SLOWEST_RATE / 3600
    bound = limits["cpu_hours_per_run"]
    if hours > bound:
        raise ConfigError(
            f"scenes.{name}: transient + collisions = {collisions:.4g} collisions per run "
            f"would take up to {hours:,.0f} CPU hours (at {SLOWEST_RATE:.0e} collisions per CPU "
            f"second, the engine's slowest measured rate); the bound is "
            f"limits.cpu_hours_per_run = {bound:g}: shorten the run or raise the bound")


def _check_sampling(name: str, s: dict, analysis: dict):
    """Lengths and sampling intervals that fit the series the analyses need."""
    p = f"scenes.{name}"
    lx, ly = s["lx"], s["ly"]
    transient, collisions = s["transient"], s["collisions"]
    # A transient longer than the observation is legitimate: eps relaxes over ~15,000
    # collisions in the tight box (the `stationary` scenes discard 8x the paper's observation).
    if transient > 100 * collisions:
        _fail(f"{p}.transient", transient, f"<= 100 x collisions = {100 * collisions} (a "
              "discarded transient that long is more likely a typo; raise collisions)")
    obs = s["observables"]
    if "energy" in obs:
        stride = obs["energy"]["stride"]
        if stride > collisions:
            _fail(f"{p}.observables.energy.stride", stride,
                  f"<= collisions = {collisions} (at least one energy sample)")
        if transient % stride:
            _fail(f"{p}.observables.energy.stride", stride,
                  f"a divisor of transient = {transient} (the observation starts on a sample)")
        windows = analysis["dissipation"]["windows"]
        if collisions // stride < windows:
            _fail(f"{p}.collisions", collisions,
                  f">= {windows * stride} (analysis.dissipation.windows = {windows} windows "
                  f"of at least one energy sample every {stride} collisions)")
    if "snapshots" in obs:
        every = obs["snapshots"]["every"]
        lag = analysis["displacement"]["lag_snapshots"]
        if every > collisions:
            _fail(f"{p}.observables.snapshots.every", every,
                  f"<= collisions = {collisions} (at least one snapshot in the observation)")
        if collisions // every < lag:
            _fail(f"{p}.collisions", collisions,
                  f">= {lag * every} (analysis.displacement.lag_snapshots = {lag} snapshot "
                  f"intervals of {every} collisions must fit into the observation)")
        grid = analysis["displacement"]["grid"]
        if grid > lx:
            _fail("analysis.displacement.grid", grid,
                  f"<= lx = {lx} of scene {name} (cells narrower than a disk spacing are empty)")
    if "traces" in obs:
        tr = obs["traces"]
        if tr["disks"] > lx * ly:
            _fail(f"{p}.observables.traces.disks", tr["disks"],
                  f"<= the number of disks lx * ly = {lx * ly}")
        if tr["every"] > collisions:
            _fail(f"{p}.observables.traces.every", tr["every"],
                  f"<= collisions = {collisions}")
        segment = analysis["lorentzian"]["segment"]
        if collisions // tr["every"] + 1 < segment:
            _fail(f"{p}.collisions", collisions,
                  f">= {(segment - 1) * tr['every']} (analysis.lorentzian.segment = {segment} "
                  f"trace samples every {tr['every']} collisions)")
    if s["first_seed"] + s["seeds"] - 1 > 2**63 - 1:
        _fail(f"{p}.first_seed", s["first_seed"], "small enough that every seed fits in 64 bits")


def _check_readings(config: dict):
    scenes, readings, spectrum = config["scenes"], config["readings"], config["analysis"][
        "spectrum"]
    for reading, pair in readings.items():
        if pair.get("rotating") and "rotating_control" not in pair:
            raise ConfigError(f"readings.{reading}.rotating_control: missing (the rotating "
                              "scenes' elastic control, required with rotating)")
        for role, scene in scene_keys.reading_roles(pair):
            s = scenes[scene]
            if s["geometry"] != reading:
                raise ConfigError(f"readings.{reading}.{role} = {scene!r}: that scene has "
                                  f"geometry {s['geometry']!r}, expected {reading!r}")
            if "energy" not in s["observables"]:
                raise ConfigError(f"scenes.{scene}.observables: must record energy "
                                  f"(it is the {role} of reading {reading}; eps scales every "
                                  "observable)")
            turning = s["moment_of_inertia"] > 0
            if turning != role.startswith("rotating"):
                what = "a rotating scene" if role == "rotating" else f"the {role}"
                _fail(f"scenes.{scene}.moment_of_inertia", s["moment_of_inertia"],
                      ("0" if turning else "> 0") + f": scene {scene!r} is {what} of "
                      f"reading {reading}" + (" (disks that do not rotate)" if turning
                                              else " (rough disks that rotate)"))
        if pair.get("rotating"):
            rc = scenes[pair["rotating_control"]]
            if rc["normal_restitution"] != 1.0 or scene_keys.roughness(rc) not in (-1.0, 1.0):
                _fail(f"scenes.{pair['rotating_control']}.roughness", rc.get("roughness"),
                      "-1 or +1 with normal_restitution 1: the rotating control of reading "
                      f"{reading} must conserve energy")
        control, paper = scenes[pair["control"]], scenes[pair["paper"]]
        for key in ("tangential_restitution", "normal_restitution"):
            if control[key] != 1.0:
                _fail(f"scenes.{pair['control']}.{key}", control[key],
                      f"1.0: the control of reading {reading} must be elastic")
        if paper["tangential_restitution"] == 1.0 and paper["normal_restitution"] == 1.0:
            _fail(f"scenes.{pair['paper']}.tangential_restitution", 1.0,
                  f"< 1: the paper's run of reading {reading} must dissipate energy "
                  "(e < 1 or r < 1)")
        if "stationary" in pair:
            stationary = scenes[pair["stationary"]]
            if (stationary["tangential_restitution"] == 1.0
                    and stationary["normal_restitution"] == 1.0):
                _fail(f"scenes.{pair['stationary']}.tangential_restitution", 1.0,
                      f"< 1: the stationary run of reading {reading} repeats the paper's "
                      "claims on a dissipating gas (e < 1 or r < 1)")
        # The power spectrum of E~ (Fig. 4, Fig. S2) is taken for the paper's scene, the
        # stationary one and the rotating ones.
        for name in [pair["paper"], *filter(None, [pair.get("stationary")]),
                     *pair.get("rotating", [])]:
            _check_spectrum_sampling(name, scenes[name], spectrum)


def _check_spectrum_sampling(name: str, s: dict, spectrum: dict):
    stride = s["observables"]["energy"]["stride"]
    every = spectrum["sample_every"]
    where = f"scenes.{name}"
    if every % stride:
        _fail("analysis.spectrum.sample_every", every,
              f"a multiple of {where}.observables.energy.stride = {stride}")
    need = samples_for_fit(spectrum["fit_bins"])
    if s["collisions"] // every < need:
        _fail(f"{where}.collisions", s["collisions"],
              f">= {need * every} (the spectrum fit with analysis.spectrum.fit_bins = "
              f"{spectrum['fit_bins']} needs {need} samples every "
              f"analysis.spectrum.sample_every = {every} collisions)")


# Snakemake plans a simulate job in about 3 ms of CPU (measured: 12,000 jobs took 39 s), so
# 2,000 jobs keep `snakemake -n` within seconds.
MAX_SIMULATE_JOBS = 2000


def _check_jobs(config: dict):
    """Few enough runs (one simulate job per seed) to plan; the memory of each scene's runs
    is bounded by RunSpec.validate (_check_run_spec)."""
    seeds = {name: s["seeds"] for name, s in config["scenes"].items()}
    if sum(seeds.values()) > MAX_SIMULATE_JOBS:
        most = max(seeds, key=seeds.get)
        _fail(f"scenes.{most}.seeds", seeds[most],
              f"smaller: the scenes' {sum(seeds.values())} seeds are as many simulate jobs "
              f"(one per seed), more than the {MAX_SIMULATE_JOBS} Snakemake plans in seconds "
              "(about 3 ms each)")


def check_scene(name: str, scene: dict, schema, analysis: dict):
    """One complete scene (e.g. a sweep's point, edmd.pipeline.sweep_plan) through the checks of a config
    scene: the schema's scene definition, then its run (RunSpec) and its sampling; the
    message names `scenes.<name>.<key>`."""
    schema = load_schema(schema)
    one = {"$defs": schema["$defs"], "type": "object",
           "properties": {"scenes": {"type": "object",
                                     "additionalProperties": {"$ref": "#/$defs/scene"}}}}
    check_schema({"scenes": {name: scene}}, one)
    _check_run_spec(name, scene)
    _check_sampling(name, scene, analysis)


def check_cross_keys(config: dict):
    """What the schema cannot express (its `maximum:`s bound each key alone): each scene's
    run, its memory and time included, its sampling, the readings, the number of jobs,
    Fig. 1."""
    # Paper scenes before the scenes derived from them: a bad inherited value is reported
    # where it was written.
    derived = scene_keys.base_scenes(config["readings"])
    names = sorted(config["scenes"], key=lambda name: name in derived)
    for name in names:
        _check_run_spec(name, config["scenes"][name])
        _check_time(name, config["scenes"][name], config["limits"])
        _check_sampling(name, config["scenes"][name], config["analysis"])
    _check_readings(config)
    _check_jobs(config)
    box = config["figures"]["box"]
    if box["phi_expanded"] < box["phi_dense"]:
        _fail("figures.box.phi_expanded", box["phi_expanded"],
              f">= figures.box.phi_dense = {box['phi_dense']}")


# ----------------------------------------------------------------------------- config files
def load_config_file(path) -> dict:
    """A YAML config file read strictly: a duplicate key (YAML keeps the last silently) or a
    syntax error raises ConfigError naming the file and the line."""
    import yaml

    class StrictLoader(yaml.SafeLoader):
        pass

    def mapping(loader, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            key = loader.construct_object(key_node, deep=deep)
            if key in seen:
                raise ConfigError(f"{path}:{key_node.start_mark.line + 1}: duplicate key "
                                  f"{key!r} (first at line {seen[key] + 1}); YAML would keep "
                                  "only the last: remove one")
            seen[key] = key_node.start_mark.line
        return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)

    StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, mapping)
    try:
        text = Path(path).read_text()
    except OSError as err:
        raise ConfigError(f"{path}: cannot be read ({err.strerror})") from None
    try:
        return yaml.load(text, Loader=StrictLoader) or {}
    except yaml.MarkedYAMLError as err:
        mark = err.problem_mark or err.context_mark
        line = f":{mark.line + 1}" if mark else ""
        what = " ".join(filter(None, (err.context, err.problem)))
        raise ConfigError(f"{path}{line}: YAML syntax error: {what}") from None
    except yaml.YAMLError as err:
        raise ConfigError(f"{path}: YAML error: {' '.join(str(err).split())}") from None


def check_config_files(paths) -> None:
    """Read every config file strictly (see load_config_file); JSON files are YAML too."""
    for path in paths:
        load_config_file(path)


# ----------------------------------------------------------------------------- entry point
def check_config(config: dict, schema) -> dict:
    """Check `config` in place, complete its scenes and fill in the schema's defaults, and
    return it; raise ConfigError (one line naming the key) at the first problem."""
    schema = load_schema(schema)
    check_schema(config, schema)
    try:
        config["scenes"] = scene_keys.expand_scenes(config["scenes"], config["readings"],
                                                    config.get("scene_defaults"))
    except ValueError as err:
        raise ConfigError(str(err)) from None
    fill_defaults(config, schema)
    check_cross_keys(config)
    return config
