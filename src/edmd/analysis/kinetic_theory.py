"""Kinetic theory of rough hard disks (d = 2) with two temperatures, Maxwellian closure.

The collision rule is kernels.collide_rough (docs/model.md, "Rough disks that rotate"):
normal restitution alpha, roughness beta, moment of inertia I = kappa m a^2, eta = kappa (1+beta) / (2 (1+kappa)).
Temperatures: T_tr = m <|v|^2> / 2 (two degrees of freedom), T_rot = I <w^2> (one), so
E_tr = N T_tr and E_rot = N T_rot / 2.

Averaging the per-collision energy changes over Maxwellian pairs weighted by the approach
speed |g.n| (<g_n^2> = 4 T/m, <g_t^2> = 2 T/m, <(u_i + u_j)^2> = 2 T_rot/(kappa m), u = a w,
all independent) gives, with omega the collision frequency per disk,

    dT_tr/dt  = -omega (A T_tr - B T_rot),   A = (1 - alpha^2)/2 + eta (1 - eta),  B = eta^2/kappa
    dT_rot/dt = -omega (C T_rot - D T_tr),   C = 2 eta/kappa (1 - eta/kappa),      D = 2 eta^2/kappa

(the same steps in d = 3 give Huthmann & Zippelius's A, B, C; in d = 2 the normal loss is
(1 - alpha^2)/2 and the rotational equation carries d_t/d_r = 2). The ratio R = T_rot/T_tr
is stationary where both decay at the same rate: B R^2 + (C - A) R - D = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


def eta(kappa: float, beta: float) -> float:
    """The tangential impulse factor: J_t = -m eta g_ct."""
    return kappa * (1.0 + beta) / (2.0 * (1.0 + kappa))


@dataclass(frozen=True)
class TwoTemperatureTheory:
    """Maxwellian two-temperature theory of the homogeneous cooling state of rough disks."""

    alpha: float  # normal restitution
    beta: float  # roughness (-1 smooth, +1 perfectly rough)
    kappa: float  # I / (m a^2)

    @property
    def coefficients(self) -> tuple[float, float, float, float]:
        """(A, B, C, D) of the rate equations above (in units of the collision frequency)."""
        h, k = eta(self.kappa, self.beta), self.kappa
        a = 0.5 * (1.0 - self.alpha ** 2) + h * (1.0 - h)
        return a, h * h / k, 2.0 * h / k * (1.0 - h / k), 2.0 * h * h / k

    def mean_changes(self, t_tr: float, t_rot: float) -> tuple[float, float]:
        """(<dE_tr>, <dE_rot>) per collision (both disks) of a Maxwellian pair at (T_tr,
        T_rot): -2 (A T_tr - B T_rot) and -(C T_rot - D T_tr)."""
        a, b, c, d = self.coefficients
        return -2.0 * (a * t_tr - b * t_rot), -(c * t_rot - d * t_tr)

    @property
    def ratio(self) -> float:
        """Stationary T_rot / T_tr (the positive root); nan for smooth disks (beta = -1),
        whose rotation decouples."""
        a, b, c, d = self.coefficients
        if b == 0.0:
            return math.nan
        p = c - a
        root = math.sqrt(p * p + 4.0 * b * d)
        # The form without cancellation for either sign of p.
        return (root - p) / (2.0 * b) if p <= 0.0 else 2.0 * d / (p + root)

    @property
    def relaxation_rate(self) -> float:
        """Rate (per collision per disk) at which T_rot/T_tr approaches its stationary value:
        dR/dk = D + (A - C) R - B R^2 = -B (R - R+)(R - R-), so R - R+ decays like
        exp(-B (R+ - R-) k) = exp(-sqrt((A - C)^2 + 4 B D) k) near the end."""
        a, b, c, d = self.coefficients
        return math.sqrt((a - c) ** 2 + 4.0 * b * d)

    def ratio_after(self, k, r0: float = 0.0):
        """T_rot/T_tr after k collisions per disk from r0 (the Riccati equation above,
        solved exactly; k may be an array)."""
        import numpy as np

        a, b, c, d = self.coefficients
        lam = self.relaxation_rate
        rp = self.ratio
        rm = rp - lam / b  # the negative root
        q = (r0 - rp) / (r0 - rm) * np.exp(-lam * np.asarray(k, float))
        return (rp - q * rm) / (1.0 - q)

    @property
    def cooling_rate(self) -> float:
        """zeta / omega = A - B R: in the cooling state d ln T_tr/dt = -omega (A - B R), and
        per collision per disk (n_col = N k / 2) d ln T_tr / dk = -(A - B R)."""
        a, b, _, _ = self.coefficients
        return a - b * self.ratio

    def log_energy_slope(self, n_disks: int) -> float:
        """d ln E / d n_col in the cooling state (the project's eps = -this)."""
        return -2.0 * self.cooling_rate / n_disks

    def haff_time(self, t_tr0: float, number_density: float, area_fraction: float,
                  sigma: float = 2.0, mass: float = 1.0) -> float:
        """t0 of Haff's law T_tr(t) = T_tr0 / (1 + t/t0)^2: t0 = 2 / (omega_0 (A - B R)),
        omega_0 the Enskog collision frequency at T_tr0."""
        omega0 = enskog_frequency(t_tr0, number_density, area_fraction, sigma, mass)
        return 2.0 / (omega0 * self.cooling_rate)


def enskog_chi(area_fraction: float) -> float:
    """Pair correlation at contact of hard disks (Henderson): (1 - 7 phi/16)/(1 - phi)^2."""
    phi = area_fraction
    return (1.0 - 7.0 * phi / 16.0) / (1.0 - phi) ** 2


def enskog_frequency(t_tr: float, number_density: float, area_fraction: float,
                     sigma: float = 2.0, mass: float = 1.0) -> float:
    """Collisions per disk per unit time, 2 n sigma chi sqrt(pi T/m) (a disk sweeps a strip
    2 sigma wide; the mean relative speed of a Maxwellian pair is sqrt(pi T/m))."""
    return (2.0 * number_density * sigma * enskog_chi(area_fraction)
            * math.sqrt(math.pi * t_tr / mass))
