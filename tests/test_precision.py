"""The rules behind the sweeps' conclusions (edmd.pipeline.precision): the seeds a precision
asks for, the lengths that cool a system as far as another, and when a trend is stated."""

import math

import numpy as np
import pytest

from edmd.pipeline.precision import (
    collisions_to_drop,
    cooling_lengths,
    ensemble_size,
    equal_cooling_factor,
    seeds_needed,
    size_or_age,
    trend,
    trend_sentence,
)


def test_seeds_needed_follows_the_inverse_square_root():
    # 10 seeds with standard error 0.3 (per-seed sd 0.95): +-0.1 needs 9x the seeds.
    assert seeds_needed(0.3, 10, 0.1) == 90
    assert seeds_needed(0.05, 10, 0.1) == 3  # already better: fewer would do
    assert seeds_needed(0.1, 10, 0.1) == 10


def test_ensemble_size_on_synthetic_scatter_reaches_the_target():
    """Per-seed values of sd 0.8 (as the paper point's kurtosis): sized from a first round
    of 10, the ensemble's standard error lands near the target of 0.1."""
    rng = np.random.default_rng(7)
    reached = []
    for _ in range(200):
        first = rng.normal(1.0, 0.8, 10)
        error = first.std(ddof=1) / math.sqrt(10)
        size = ensemble_size({"kurtosis_normalised": error}, 10,
                             {"kurtosis_normalised": 0.1}, cap=1000)
        assert size["seeds"] == max(10, seeds_needed(error, 10, 0.1))
        assert size["limiting"] == ("kurtosis_normalised" if size["seeds"] > 10 else None)
        reached.append(0.8 / math.sqrt(size["seeds"]))
    # (0.8 / 0.1)^2 = 64 seeds on average; the reached error is 0.1 within the first
    # round's own scatter of the sd (about 25%).
    assert np.median(reached) == pytest.approx(0.1, rel=0.15)


def test_ensemble_size_caps_and_keeps_the_first_round():
    size = ensemble_size({"kurtosis_normalised": 0.3, "eps_drift": 0.01}, 10,
                         {"kurtosis_normalised": 0.1, "eps_drift": 0.05}, cap=40)
    assert size == dict(seeds=40, needed=90, limiting="kurtosis_normalised")
    assert ensemble_size({"eps_drift": 0.01}, 10, {"eps_drift": 0.05}, cap=40) == dict(
        seeds=10, needed=10, limiting=None)
    # No finite error (a measure the point lacks): as many as allowed.
    assert ensemble_size({}, 10, {"kurtosis_normalised": 0.1}, cap=40)["seeds"] == 40
    with pytest.raises(ValueError, match="at least 2 seeds"):
        seeds_needed(0.3, 1, 0.1)


def test_equal_cooling_lengths_on_a_synthetic_eps():
    """A reference of 256 disks with eps N = 0.28 loses 5.6 of ln E over its transient (20
    collisions per disk) and 16.8 by its end (60). A system of 16384 disks whose eps N
    starts at 0.036 and falls as it ages (eps N = 0.036 / (1 + n / 1.6e7), n its collisions)
    cools as far only
    after the collisions the closed form gives, not the eps ratio's 7.8x."""
    n_disks = 16384
    n = np.arange(0, 2_000_000_000, 16384)
    eps0, age = 0.036 / n_disks, 1e6 * 16  # ln E = -eps0 age ln(1 + n / age)
    log_e = -eps0 * age * np.log1p(n / age)
    drops = (0.28 * 20, 0.28 * 60)
    start, end = (collisions_to_drop(n, log_e, d) for d in drops)
    exact = [age * np.expm1(d / (eps0 * age)) for d in drops]
    assert start == pytest.approx(exact[0], abs=16384) and end == pytest.approx(exact[1],
                                                                               abs=16384)
    assert end > 7.8 * 60 * n_disks  # older, slower: longer than the eps ratio says
    assert collisions_to_drop(n[:10], log_e[:10], drops[1]) is None
    # The scene: that transient and observation, intervals scaled with the observation.
    scene = dict(transient=20 * n_disks, collisions=40 * n_disks,
                 observables=dict(energy=dict(stride=64), snapshots=dict(every=n_disks)))
    keys = ["transient", "collisions", "observables.energy.stride",
            "observables.snapshots.every"]
    scaled, factor = cooling_lengths(scene, keys, start, end - start)
    stride = scaled["observables"]["energy"]["stride"]
    assert factor == pytest.approx((end - start) / (40 * n_disks), rel=1e-3)
    assert stride == round(64 * (end - start) / (40 * n_disks))
    assert scaled["transient"] % stride == 0 and scaled["collisions"] % stride == 0
    assert abs(scaled["transient"] - start) <= stride / 2
    assert scaled["collisions"] // scaled["observables"]["snapshots"]["every"] == 40
    assert scene["collisions"] == 40 * n_disks  # the source is not changed
    assert equal_cooling_factor(0.28, 0.036) == pytest.approx(7.78, rel=1e-3)
    with pytest.raises(ValueError, match="must be positive"):
        equal_cooling_factor(0.28, 0.0)


N = np.array([256, 1024, 4096, 16384])


def test_trend_sentence_states_a_trend_only_when_resolved():
    value = 0.1 + 250 / N  # falls from 1.08 to 0.12
    fit = trend(1 / N, value, np.full(4, 0.05))
    assert fit["slope"] == pytest.approx(250, rel=1e-6)
    text = trend_sentence(fit, "kurtosis", sigmas=2)
    assert text.startswith("kurtosis falls with N (slope against 1/N 250")
    # The same means with errors of 0.6 each: not resolved, and the sentence says so.
    loose = trend_sentence(trend(1 / N, value, np.full(4, 0.6)), "kurtosis", sigmas=2)
    assert loose.startswith("kurtosis: no trend with N resolved")
    assert "within 2 errors of 0" in loose
    few = trend_sentence(trend(1 / N[:2], value[:2], [0.1, 0.1]), "kurtosis", sigmas=2)
    assert "too few" in few


def test_size_or_age_from_the_two_families():
    falls = trend(1 / N, 0.1 + 250 / N, np.full(4, 0.05))
    flat = trend(1 / N, np.full(4, 1.0), np.full(4, 0.05))
    same = [(1024, 0.02, 0.1), (4096, -0.05, 0.1)]
    older = [(1024, 0.5, 0.1), (4096, 0.8, 0.1)]
    assert size_or_age(falls, falls, same, 2).startswith("size:")
    assert size_or_age(falls, flat, older, 2).startswith("age:")
    assert size_or_age(falls, falls, older, 2).startswith("both:")
    assert size_or_age(falls, flat, same, 2).startswith("neither")
    grows = trend(1 / N, 13 - 500 / N, np.full(4, 0.5))  # at equal cooling: the reverse
    assert size_or_age(falls, grows, older, 2).startswith(
        "age: at equal cooling the trend with N is the reverse")
    assert "N = 4096: +0.80 ± 0.10" in size_or_age(falls, flat, older, 2)
