"""The paper's scaled state: quantities with the mean exponential decay divided out.

E~ = E exp(eps n_col) and v~ = v exp(eps n_col / 2) (docs/model.md: the paper's printed
v exp(sqrt(eps) n_col) contradicts E~ and is a typo). Everything is done in log space
because E itself underflows a double in long runs.
"""

from __future__ import annotations

import numpy as np


def scaled_log_energy(log_E, eps, n0: int = 0, stride: int = 1):
    """log E~(n) = log E(n) + eps n, with n = n0 + k * stride for entry k of `log_E`.

    `n0` is the time step of entry 0 (use it when `log_E` is a slice of a longer record).
    log_E [entries] or [rows, entries] (a series per row); eps one rate or one per row.
    """
    log_E = np.asarray(log_E, dtype=float)
    n = n0 + stride * np.arange(log_E.shape[-1], dtype=float)
    eps = np.asarray(eps, dtype=float)
    return log_E + (eps[:, None] if eps.ndim else eps) * n


def scaled_energy(log_E, eps, n0: int = 0, stride: int = 1, normalise: str = "mean"):
    """E~ normalised to be of order one, computed without overflow, series by series along
    the last axis (as `scaled_log_energy`).

    normalise="mean" (default, for plots and spectra): E~ / <E~>, so the series has mean 1
    and its fluctuation is read directly as a fraction of the mean (the paper's Fig. 3 claim).
    normalise="initial": E~ / E~(entry 0) = E~ / E_0 * exp(-eps n0).
    A row of a 2-D log_E gives the bits of that row alone: the max and the mean run along the
    contiguous last axis, where numpy sums each row as a 1-D array.
    """
    log_tilde = scaled_log_energy(log_E, eps, n0=n0, stride=stride)
    if normalise == "mean":
        shifted = np.exp(log_tilde - log_tilde.max(axis=-1, keepdims=True))  # <= 1
        return shifted / shifted.mean(axis=-1, keepdims=True)
    if normalise == "initial":
        return np.exp(log_tilde - log_tilde[..., :1])
    raise ValueError(f"normalise must be 'mean' or 'initial', got {normalise!r}")


def scaled_velocities(velocities, log_velocity_unit, n_col, eps: float):
    """v~ = v_stored * exp(log_velocity_unit + eps n_col / 2).

    velocities: [S, N, 2] snapshots or [M, D, 2] traces (time on axis 0), in the engine's
    current unit; log_velocity_unit and n_col: [S] (one per time). The exponent is summed
    before exponentiating, so a physical velocity that would underflow never appears.
    """
    n = np.asarray(n_col, dtype=float)
    return _rescaled(velocities, log_velocity_unit, 0.5 * eps * n, "n_col", n.shape)


def energy_normalised_velocities(velocities, log_velocity_unit, log_E, n_disks: int):
    """u = v / sqrt(E(n) / N) = v~ / sqrt(E~(n) / N): velocities in units of the instantaneous
    rms velocity component (unit mass, 2D: E = sum |v|^2 / 2, so <v_c^2> = E / N).

    The factor exp(eps n / 2) cancels: u does not depend on eps, and it carries none of the
    global fluctuation of E~ (Fig. 3), only how one disk moves relative to the whole packing.
    velocities [M, ...] stored in the engine unit (time on axis 0); log_velocity_unit [M];
    log_E [M] = log E at the same times (the run's /energy/log_E interpolated to them).
    """
    log_E = np.asarray(log_E, dtype=float)
    return _rescaled(velocities, log_velocity_unit, -0.5 * (log_E - np.log(n_disks)), "log_E",
                     log_E.shape)


def _rescaled(velocities, log_velocity_unit, log_factor, name, shape):
    """velocities [M, ...] times exp(log_velocity_unit + log_factor), one factor per time
    (axis 0); the exponent is summed before exponentiating, so nothing underflows."""
    v = np.asarray(velocities, dtype=float)
    log_unit = np.asarray(log_velocity_unit, dtype=float)
    if log_unit.shape != (v.shape[0],) or shape != (v.shape[0],):
        raise ValueError(
            f"log_velocity_unit {log_unit.shape} and {name} {shape} must be ({v.shape[0]},)"
        )
    factor = np.exp(log_unit + log_factor)
    return v * factor.reshape((-1,) + (1,) * (v.ndim - 1))
