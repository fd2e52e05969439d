"""The dispersing billiard of the paper's Fig. 7: one disk caged by six fixed neighbours.

Geometry (a = 1): the six fixed centres sit on the tight triangular lattice stretched by phi,
at distance d = 2 a phi from the origin, 60 degrees apart, so neighbouring fixed centres are
also d apart. The moving disk's centre must stay at distance >= 2a (one diameter) from each
fixed centre: the billiard table is the plane minus six "exclusion circles" of radius R = 2a.

- The table around the origin is non-empty iff d > R, i.e. phi > 1 (at phi = 1 the disk is
  jammed at the origin).
- It is closed (the centre is caged) iff neighbouring exclusion circles overlap, d < 2R, i.e.
  phi < 2: the gap between two fixed disks, 2a phi - 2a, is then narrower than a diameter.
- For 1 < phi < 2 it is a curvilinear hexagon bounded by six concave arcs. Its corners are
  where neighbouring circles cross, at distance rho = sqrt(3) a phi - sqrt(4a^2 - a^2 phi^2)
  from the origin; each arc subtends a half-angle alpha = arcsin(rho / (2R)) at its centre
  (the corners of one arc are rho apart). Hence the exact area and perimeter below.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

RADIUS = 1.0  # a
EXCLUSION = 2.0 * RADIUS  # R: the moving centre keeps this distance from each fixed centre


def _check_phi(phi: float) -> None:
    if not 1.0 < phi < 2.0:
        raise ValueError(
            f"the cage is a closed, non-empty billiard only for 1 < phi < 2, got {phi}"
        )


def cage(phi: float) -> np.ndarray:
    """Centres [6, 2] of the six fixed neighbours: distance 2 a phi, angles 0, 60, .., 300 deg."""
    angles = np.deg2rad(60.0 * np.arange(6))
    return 2.0 * RADIUS * phi * np.column_stack([np.cos(angles), np.sin(angles)])


def corner_radius(phi: float) -> float:
    """rho = sqrt(3) a phi - sqrt(4 a^2 - a^2 phi^2): distance of the table's corners from 0."""
    _check_phi(phi)
    return float(np.sqrt(3.0) * RADIUS * phi - np.sqrt(EXCLUSION**2 - (RADIUS * phi) ** 2))


def _arc_half_angle(phi: float) -> float:
    return float(np.arcsin(corner_radius(phi) / (2.0 * EXCLUSION)))


def reachable_area(phi: float) -> float:
    """Exact area: regular hexagon of circumradius rho minus six circular segments of R."""
    rho, alpha = corner_radius(phi), _arc_half_angle(phi)
    hexagon = 1.5 * np.sqrt(3.0) * rho**2
    segment = 0.5 * EXCLUSION**2 * (2.0 * alpha - np.sin(2.0 * alpha))
    return float(hexagon - 6.0 * segment)


def reachable_perimeter(phi: float) -> float:
    """Exact perimeter: six arcs of length 2 R alpha."""
    return float(6.0 * 2.0 * EXCLUSION * _arc_half_angle(phi))


def mean_free_path(phi: float) -> float:
    """Santalo's formula for a 2D billiard: <free path> = pi * area / perimeter."""
    return float(np.pi * reachable_area(phi) / reachable_perimeter(phi))


def reachable_region(phi: float, n: int = 400) -> np.ndarray:
    """Boundary polygon [n, 2] of the region the moving centre can reach, counter-clockwise.

    n // 6 points on each of the six arcs (each arc from corner to corner, the next corner
    being the first point of the next arc), so n should be a multiple of 6.
    """
    _check_phi(phi)
    alpha = _arc_half_angle(phi)
    per_arc = max(n // 6, 2)
    s = np.linspace(1.0, -1.0, per_arc, endpoint=False)  # from corner at -30 deg towards +30 deg
    points = []
    for k, c in enumerate(cage(phi)):
        psi = np.deg2rad(60.0 * k) + np.pi + alpha * s  # angle seen from the fixed centre
        points.append(c + EXCLUSION * np.column_stack([np.cos(psi), np.sin(psi)]))
    return np.concatenate(points)


def polygon_area(polygon) -> float:
    """Shoelace area of a closed polygon [n, 2] (positive when counter-clockwise)."""
    x, y = np.asarray(polygon, dtype=float).T
    return float(0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def reachable_mask(phi: float, n: int = 400):
    """Pixel mask of the reachable region on an n x n grid over [-rho, rho]^2.

    A pixel centre is reachable if it is >= R from every fixed centre and within rho of the
    origin (every point of the caged region is; the free region outside the ring of
    exclusion circles starts further out). Returns (x, y, mask[iy, ix]); pixel area
    (x[1] - x[0])^2.
    """
    rho = corner_radius(phi)
    x = (np.arange(n) + 0.5) * (2.0 * rho / n) - rho
    X, Y = np.meshgrid(x, x)
    free = np.ones_like(X, dtype=bool)
    for cx, cy in cage(phi):
        free &= (X - cx) ** 2 + (Y - cy) ** 2 >= EXCLUSION**2
    return x, x.copy(), free & (X**2 + Y**2 <= rho**2)


class BilliardTrajectory(NamedTuple):
    points: np.ndarray  # [n_bounces + 1, 2] polyline of the moving centre (start, then bounces)
    velocities: np.ndarray  # [n_bounces + 1, 2] velocity leaving each point
    times: np.ndarray  # [n_bounces + 1] time at each point
    obstacles: np.ndarray  # [n_bounces] index (0..5) of the fixed disk hit at each bounce


def billiard_trajectory(phi: float, start, velocity, n_bounces: int) -> BilliardTrajectory:
    """Specular motion of the moving centre off the six exclusion circles (radius R = 2a).

    Free flight p(t) = p + v t until the first entering intersection with a circle,
    |p + v t - c|^2 = R^2 with (p - c).v < 0: t = (-b - sqrt(b^2 - |v|^2 (|p-c|^2 - R^2))) / |v|^2,
    b = (p - c).v. At the hit q the normal is n = (q - c)/R and v' = v - 2 (v.n) n, so |v| is
    conserved. q is projected back onto its circle so round-off cannot drift inside.
    """
    _check_phi(phi)
    centres = cage(phi)
    p = np.asarray(start, dtype=float).copy()
    v = np.asarray(velocity, dtype=float).copy()
    if np.any(np.sum((centres - p) ** 2, axis=1) < EXCLUSION**2) or p @ p > corner_radius(phi) ** 2:
        raise ValueError(f"start {p} is not inside the reachable region at phi = {phi}")
    vv = v @ v
    if vv == 0:
        raise ValueError("velocity must be non-zero")
    points = np.empty((n_bounces + 1, 2))
    velocities = np.empty((n_bounces + 1, 2))
    times = np.empty(n_bounces + 1)
    hit = np.empty(n_bounces, dtype=int)
    points[0], velocities[0], times[0] = p, v, 0.0
    t_now = 0.0
    for k in range(n_bounces):
        rel = p - centres
        b = rel @ v
        disc = b**2 - vv * (np.sum(rel**2, axis=1) - EXCLUSION**2)
        approaching = (b < 0) & (disc > 0)
        t = np.full(6, np.inf)
        t[approaching] = (-b[approaching] - np.sqrt(disc[approaching])) / vv
        t[t < 0] = np.inf  # only when already (round-off) inside: leave, do not re-hit
        j = int(np.argmin(t))
        if not np.isfinite(t[j]):
            raise RuntimeError(f"no obstacle ahead at bounce {k}: the trajectory escaped")
        q = p + v * t[j]
        normal = (q - centres[j]) / np.linalg.norm(q - centres[j])
        p = centres[j] + EXCLUSION * normal
        v = v - 2.0 * (v @ normal) * normal
        t_now += t[j]
        points[k + 1], velocities[k + 1], times[k + 1], hit[k] = p, v, t_now, j
    return BilliardTrajectory(points, velocities, times, hit)
