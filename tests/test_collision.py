"""Property tests of the collision rule and the contact-time root over random inputs."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from numba import njit

from edmd.sim import kernels as K

speed = st.floats(-10, 10, allow_nan=False)
restitution = st.floats(0, 1)
angle = st.floats(0, 2 * math.pi)


@settings(max_examples=300, deadline=None)
@given(speed, speed, speed, speed, angle, restitution, st.floats(0.01, 1))
def test_rule_conserves_momentum_and_loses_the_stated_energy(ax, ay, bx, by, theta, e, r):
    """Momentum is conserved; energy lost = (1-r^2)/4 g_n^2 + (1-e^2)/4 g_t^2."""
    disks = np.zeros(2, K.DISK)
    disks["vx"], disks["vy"] = [ax, bx], [ay, by]
    before = np.array([[ax, ay], [bx, by]])
    nx, ny = math.cos(theta), math.sin(theta)
    loss, gn = K.collide(disks, 0, 1, nx, ny, e, r)
    vel = np.stack([disks["vx"], disks["vy"]], axis=1)
    np.testing.assert_allclose(vel.sum(axis=0), before.sum(axis=0), atol=1e-12)
    g = before[0] - before[1]
    g_n = (g @ [nx, ny]) * np.array([nx, ny])
    g_t = g - g_n
    expected = 0.25 * (1 - r * r) * (g_n @ g_n) + 0.25 * (1 - e * e) * (g_t @ g_t)
    lost = 0.5 * ((before ** 2).sum() - (vel ** 2).sum())
    assert math.isclose(loss, expected, rel_tol=1e-9, abs_tol=1e-12)
    assert math.isclose(lost, expected, rel_tol=1e-9, abs_tol=1e-10 * (1 + (before ** 2).sum()))
    # Normal relative velocity reverses and shrinks by r; tangential shrinks by e.
    g2 = vel[0] - vel[1]
    assert math.isclose(g2 @ [nx, ny], -r * gn, abs_tol=1e-9 * (1 + abs(gn)))


@njit
def approach(dx, dy, dvx, dvy):
    return K.fma(dx, dvx, dy * dvy)


@settings(max_examples=400, deadline=None)
@given(st.floats(2.0, 12.0), angle, st.floats(0.01, 5), st.floats(-1.2, 1.2),
       st.floats(-1e-9, 1e-6))
def test_contact_time_root(distance, theta, rel_speed, aim, gap):
    """For a pair at separation d moving at relative speed u with impact parameter aim*2,
    the root is the first contact: |dr + dv t| = 2 at t, never before, and pairs that miss
    or recede get inf. Near-touching (d = 2 + gap) and near-grazing (|aim| ~ 1) included."""
    d = distance if distance > 2.01 else 2.0 + gap
    dx, dy = d * math.cos(theta), d * math.sin(theta)
    # Relative velocity pointing from i towards j (dr = r_i - r_j points away from j),
    # tilted so that the impact parameter is about 2 * aim.
    tilt = math.asin(max(-1.0, min(1.0, 2 * aim / d)))
    dvx = -rel_speed * math.cos(theta + tilt)
    dvy = -rel_speed * math.sin(theta + tilt)
    t = K.pair_time(dx, dy, dvx, dvy)
    b = approach(dx, dy, dvx, dvy)  # as pair_time rounds it (fused)
    if b >= 0:
        assert t == math.inf  # receding pairs never collide
        return
    ts = np.linspace(0, t if math.isfinite(t) else 10 * d / rel_speed, 2001)
    sep = np.hypot(dx + dvx * ts, dy + dvy * ts)
    if math.isfinite(t):
        assert t >= 0
        if d * d - 4 > 0:
            assert abs(math.hypot(dx + dvx * t, dy + dvy * t) - 2.0) < 1e-9 * d
            assert sep[:-1].min() >= 2.0 - 1e-9 * d  # no earlier contact
    else:
        assert sep.min() >= 2.0 - 1e-9 * d  # a miss: the pair never comes within 2


def test_overlapping_approaching_pair_collides_now():
    """Round-off policy: an approaching overlapped pair collides at once; receding: never."""
    assert K.pair_time(1.999, 0.0, -1.0, 0.0) == 0.0
    assert K.pair_time(1.999, 0.0, 1.0, 0.0) == math.inf
