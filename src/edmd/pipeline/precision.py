"""How many seeds a measure needs, how long a run must be to cool as far as another, and
whether a trend over N is resolved: the rules behind the sweeps' conclusions.

Pure functions (numbers in, numbers and sentences out); tests: tests/test_precision.py.

- Seeds. Every error of the tables is a standard error over independent seeds
  (edmd.analysis.errors.mean_and_error), so it falls as 1/sqrt(seeds): a first round of
  `seeds` seeds with error s reaches the target t with ceil(seeds (s / t)^2) seeds.
- Equal cooling. Over n collisions ln E drops by about eps n, but eps itself falls as the
  disks cluster, so no single factor on the lengths makes two sizes cool alike. A run is
  observed at equal cooling when its transient ends where ln E has fallen as far as the
  reference's did over its transient, and its observation where it has fallen as far as
  the reference's did by its end (each read off the ensemble-mean ln E of probe runs);
  the ratio of eps N gives the first probe's length.
- Trends. Against 1/N, a weighted straight line (scipy.optimize.curve_fit, the errors as
  absolute sigmas): a trend is stated only when its slope is `sigmas` errors from 0.
"""

from __future__ import annotations

import math

import numpy as np


def seeds_needed(error: float, seeds: int, target: float) -> int:
    """Seeds for a standard error of `target`, from `seeds` seeds that gave `error`."""
    if not (math.isfinite(error) and error >= 0 and seeds >= 2 and target > 0):
        raise ValueError(f"seeds_needed: error {error!r} from {seeds} seeds, target {target!r}: "
                         "needs a finite error from at least 2 seeds and a positive target")
    return max(2, math.ceil(seeds * (error / target) ** 2 - 1e-9))


def ensemble_size(errors: dict, seeds: int, targets: dict, cap: int) -> dict:
    """The seeds a point runs: enough for every measure's target, at least the first round,
    at most `cap`. errors, targets: {measure: value}. Returns dict(seeds=, needed=,
    limiting=) with `needed` the uncapped count and `limiting` the measure that asks most
    (None without targets). A measure without a finite error asks for the cap."""
    needed, limiting = seeds, None
    for measure, target in targets.items():
        error = errors.get(measure, math.nan)
        n = seeds_needed(error, seeds, target) if math.isfinite(error) else cap
        if n > needed:
            needed, limiting = n, measure
    return dict(seeds=min(cap, needed), needed=needed, limiting=limiting)


def equal_cooling_factor(eps_n_reference: float, eps_n: float) -> float:
    """The factor on a run's lengths per disk that makes it cool as far as the reference."""
    if not (eps_n_reference > 0 and eps_n > 0):
        raise ValueError(f"equal cooling: eps N = {eps_n!r} against the reference's "
                         f"{eps_n_reference!r}; both must be positive (an inelastic point "
                         "whose energy decays)")
    return eps_n_reference / eps_n


def trend(x, y, yerr) -> dict:
    """Weighted straight line y = a + b x over the finite points: dict(intercept, slope,
    slope_err, points). NaN slope with fewer than 3 points."""
    from scipy.optimize import curve_fit

    pts = [(a, b, c) for a, b, c in zip(x, y, yerr)
           if all(map(math.isfinite, (a, b, c))) and c > 0]
    if len(pts) < 3:
        return dict(intercept=math.nan, slope=math.nan, slope_err=math.nan, points=len(pts))
    xs, ys, es = map(np.asarray, zip(*pts))
    (a, b), cov = curve_fit(lambda t, a, b: a + b * t, xs, ys, sigma=es, absolute_sigma=True)
    return dict(intercept=float(a), slope=float(b), slope_err=float(np.sqrt(cov[1, 1])),
                points=len(pts))


def resolved(value: float, error: float, sigmas: float) -> bool:
    return math.isfinite(value) and math.isfinite(error) and abs(value) > sigmas * error


def trend_sentence(fit: dict, what: str, sigmas: float) -> str:
    """What a fit of `what` against 1/N says, with its numbers and the rule."""
    if fit["points"] < 3:
        return f"{what}: {fit['points']} points with errors, too few for a trend over 1/N"
    b, db = fit["slope"], fit["slope_err"]
    numbers = f"slope against 1/N {b:.3g} ± {db:.2g} over {fit['points']} sizes"
    if not resolved(b, db, sigmas):
        return (f"{what}: no trend with N resolved ({numbers}, within {sigmas:g} errors of "
                "0)")
    direction = "falls" if b > 0 else "grows"
    return f"{what} {direction} with N ({numbers}, {abs(b) / db:.1f} errors from 0)"


def size_or_age(collisions_fit: dict, cooling_fit: dict, differences, sigmas: float) -> str:
    """Which explanation the two families support. collisions_fit, cooling_fit: trend() of
    the measure against 1/N at equal collisions per disk and at equal cooling; differences:
    [(N, cooling - collisions value, its error)] at each N the families share beyond the
    reference. A trend at equal cooling in the same direction is size; a resolved difference
    between the families is age; a trend at equal cooling in the other direction means the
    trend at equal collisions per disk is age, and size pulls the other way."""
    at = ", ".join(f"N = {n:g}: {d:+.2f} ± {e:.2f}" for n, d, e in differences)
    rule = (f"(a trend or a difference counts when it is more than {sigmas:g} errors from 0; "
            f"equal cooling minus equal collisions per disk: {at or 'none'})")
    if not math.isfinite(collisions_fit["slope"]) or not math.isfinite(cooling_fit["slope"]):
        return "too few sizes in one of the families to tell size from age " + rule
    trend_c = resolved(collisions_fit["slope"], collisions_fit["slope_err"], sigmas)
    trend_q = resolved(cooling_fit["slope"], cooling_fit["slope_err"], sigmas)
    same = trend_c and trend_q and (collisions_fit["slope"] > 0) == (cooling_fit["slope"] > 0)
    aged = any(resolved(d, e, sigmas) for _, d, e in differences)
    if trend_q and not same and trend_c:
        return ("age: at equal cooling the trend with N is the reverse of the one at equal "
                "collisions per disk, so that one comes from observing the larger systems "
                "younger, and size acts the other way " + rule)
    if trend_q and aged:
        return "both: the trend with N holds at equal cooling, and age changes it " + rule
    if trend_q:
        return ("size: the trend with N holds at equal cooling, and age makes no resolved "
                "difference " + rule)
    if aged:
        return "age: at equal cooling no trend with N is resolved, and the families differ " \
            + rule
    return ("neither is resolved: no trend at equal cooling and no difference between the "
            "families " + rule)


def collisions_to_drop(n, log_e, drop: float):
    """The first collision count n at which ln E has fallen by `drop` from its start, or
    None if it never does within the series."""
    fallen = log_e[0] - np.asarray(log_e, dtype=float)
    hit = np.flatnonzero(fallen >= drop)
    return int(n[hit[0]]) if hit.size else None


def cooling_lengths(scene: dict, keys, transient: int, collisions: int,
                    unit_key: str = "observables.energy.stride") -> tuple[dict, float]:
    """A scene with the given transient and observation (in collisions) whose other lengths
    among `keys` (sampling intervals) are the scene's times the observation's factor, so the
    observation holds as many samples; and that factor. The intervals are whole collisions,
    the transient and observation whole multiples of the energy stride (`unit_key`): the
    observation starts on a sample, the spectrum samples fall on samples."""
    import copy

    from edmd.pipeline.sweep_plan import get_key, set_key

    factor = collisions / scene["collisions"]
    out = copy.deepcopy(scene)
    for key in keys:
        if key not in ("transient", "collisions"):
            set_key(out, key, max(1, round(get_key(scene, key) * factor)))
    unit = get_key(out, unit_key) if unit_key in keys else 1
    out["transient"] = max(1, round(transient / unit)) * unit
    out["collisions"] = max(1, round(collisions / unit)) * unit
    return out, out["collisions"] / scene["collisions"]
