"""Nonlinear least squares for the few-parameter fits of the analyses (Levenberg-Marquardt).

The fits here have two or three parameters, a few hundred points and an analytic Jacobian.
scipy.optimize would do them too, but importing it costs about half a second in every job
that fits, more than all of that job's fits together; this is numpy only.

`levenberg_marquardt` minimises |r(p)|^2 with Marquardt's scaled damping (each parameter's
scale the largest diagonal of J^T J it has had), the damping lowered after each step that
lowers the cost and raised until one does. Box bounds are kept by an active set: a
parameter on its bound whose descent direction points out of the box is held there for
that step, the step of the others is solved without it, and a step that would cross a
bound is cut back to it. It stops when a step changes no parameter by
more than `xtol` of its size, or lowers the cost by less than `ftol` of it.

`covariance` is the parameters' covariance from the Jacobian at the minimum, as
scipy.optimize.curve_fit computes it: pinv(J^T J) (singular values below round-off
dropped), scaled by the residual variance |r|^2 / (n - p) unless the errors are absolute.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


class FitError(RuntimeError):
    """The fit reached no minimum (too many iterations, or a residual that is not finite)."""


@dataclass
class Fit:
    p: np.ndarray  # the parameters at the minimum
    cost: float  # |r(p)|^2
    jacobian: np.ndarray  # dr/dp at p, [n, n_params]


def levenberg_marquardt(residual, jacobian, p0, lower=None, upper=None, xtol: float = 1e-10,
                        ftol: float = 1e-14, max_iter: int = 500) -> Fit:
    """Minimise |residual(p)|^2 from p0 within lower <= p <= upper (None: unbounded).

    residual(p) -> r [n]; jacobian(p) -> dr/dp [n, len(p)]. Raises FitError if the
    residual is not finite at p0 or no minimum is reached within max_iter steps.
    """
    p = np.asarray(p0, dtype=float).copy()
    lo = np.full(p.size, -np.inf) if lower is None else np.asarray(lower, dtype=float)
    hi = np.full(p.size, np.inf) if upper is None else np.asarray(upper, dtype=float)
    p = np.clip(p, lo, hi)
    r = residual(p)
    cost = float(r @ r)
    if not np.isfinite(cost):
        raise FitError("the residual is not finite at the starting point")
    damping, scale = 1e-3, np.zeros(p.size)
    for _ in range(max_iter):
        J = jacobian(p)
        g = J.T @ r  # half the gradient of the cost
        A = J.T @ J
        # Held: on a bound with the descent direction (-g) pointing out of the box.
        free = ~(((p <= lo) & (g > 0)) | ((p >= hi) & (g < 0)))
        if not free.any() or np.all(g[free] == 0):
            return Fit(p, cost, J)
        # Scales only grow (as in MINPACK): a parameter the cost has stopped feeling
        # (a weight near 0) keeps the damping it had, instead of taking a huge step.
        scale = np.maximum(scale, np.diag(A))
        Af, gf = A[np.ix_(free, free)], g[free]
        damp = np.diag(np.maximum(scale[free], np.finfo(float).tiny))
        while True:
            step = np.zeros_like(p)
            try:
                step[free] = np.linalg.solve(Af + damping * damp, -gf)
            except np.linalg.LinAlgError:
                damping *= 10.0
                continue
            trial = np.clip(p + step, lo, hi)
            r_trial = residual(trial)
            cost_trial = float(r_trial @ r_trial)
            if np.isfinite(cost_trial) and cost_trial <= cost:
                break
            damping *= 4.0
            if damping > 1e16:  # no step lowers the cost: p is the minimum to round-off
                return Fit(p, cost, J)
        moved = np.abs(trial - p)
        decrease = cost - cost_trial
        p, r, cost = trial, r_trial, cost_trial
        damping = max(damping / 3.0, 1e-12)
        if np.all(moved <= xtol * (np.abs(p) + xtol)) or decrease <= ftol * cost:
            return Fit(p, cost, jacobian(p))
    raise FitError(f"no minimum within {max_iter} steps")


def covariance(fit: Fit, absolute_sigma: bool = False) -> np.ndarray:
    """Covariance of the parameters at the minimum (see the module's docstring); inf where
    the residual variance is undefined (as many points as parameters)."""
    J = fit.jacobian
    _, s, vt = np.linalg.svd(J, full_matrices=False)
    keep = s > np.finfo(float).eps * max(J.shape) * s[0]
    s, vt = s[keep], vt[keep]
    cov = (vt.T / s**2) @ vt
    if absolute_sigma:
        return cov
    dof = J.shape[0] - J.shape[1]
    return cov * (fit.cost / dof) if dof > 0 else np.full_like(cov, np.inf)
