"""Reference engines, written apart from the package's kernels, for tests and benchmarks.

- `brute_force`: every disk moves at every event and every pair and wall is tested at every
  event, O(N^2) per event, float64: obviously correct, slow. The tests compare the engine's
  collision sequence against it; the engine benchmark times it for a speed ratio.
- `reference_run`: the same dynamics in any precision (np.longdouble by default, a 64-bit
  mantissa on x86-64: 2^-64 = 5e-20 against 2^-53 = 1e-16 for float64), O(N) per event; the
  accuracy benchmark measures the engine's trajectory against it (edmd.benchmarks.accuracy).
Both: disks of radius 1 in a box with specular walls, the collision rule of docs/model.md,
time counted in disk-disk collisions.
"""

from __future__ import annotations

import math

import numpy as np


def brute_force(positions, velocities, width, height, e, r, n_collisions):
    """Plain O(N^2)-per-event engine: every disk moves every event, all pairs and walls
    are tested every event. Written independently of the package's kernels."""
    x = positions.copy()
    v = velocities.copy()
    iu, ju = np.triu_indices(len(x), 1)
    pairs = []
    while len(pairs) < n_collisions:
        dr = x[iu] - x[ju]
        dv = v[iu] - v[ju]
        b = np.einsum("ij,ij->i", dr, dv)
        a = np.einsum("ij,ij->i", dv, dv)
        c = np.einsum("ij,ij->i", dr, dr) - 4.0
        disc = b * b - a * c
        with np.errstate(invalid="ignore", divide="ignore"):
            tp = np.where((b < 0) & (disc > 0), c / (-b + np.sqrt(np.maximum(disc, 0))), np.inf)
        with np.errstate(divide="ignore"):
            tw = np.stack([np.where(v[:, 0] < 0, (1 - x[:, 0]) / v[:, 0], np.inf),
                           np.where(v[:, 0] > 0, (width - 1 - x[:, 0]) / v[:, 0], np.inf),
                           np.where(v[:, 1] < 0, (1 - x[:, 1]) / v[:, 1], np.inf),
                           np.where(v[:, 1] > 0, (height - 1 - x[:, 1]) / v[:, 1], np.inf)])
        k = int(np.argmin(tp))
        w = np.unravel_index(int(np.argmin(tw)), tw.shape)
        dt = min(tp[k], tw[w])
        x += v * dt
        if tp[k] <= tw[w]:
            i, j = iu[k], ju[k]
            n = (x[j] - x[i]) / np.linalg.norm(x[j] - x[i])
            g = v[i] - v[j]
            gn = (g @ n) * n
            gt = g - gn
            dvel = 0.5 * (1 + r) * gn + 0.5 * (1 - e) * gt
            v[i] -= dvel
            v[j] += dvel
            pairs.append((i, j))
        else:
            side, i = w
            v[i, side // 2] *= -1
    return np.array(pairs), x, v


def _pair_times(x, v, ia, ja, t):
    """Absolute contact times of pairs (ia, ja) at time t (stable root; inf if never)."""
    dr = x[ia] - x[ja]
    dv = v[ia] - v[ja]
    b = np.einsum("ij,ij->i", dr, dv)
    a = np.einsum("ij,ij->i", dv, dv)
    c = np.einsum("ij,ij->i", dr, dr) - 4
    disc = b * b - a * c
    out = np.full(b.shape, np.inf, dtype=x.dtype)
    hit = (b < 0) & (disc > 0)
    root = c[hit] / (-b[hit] + np.sqrt(disc[hit]))
    out[hit] = t + np.maximum(root, 0)
    out[(b < 0) & (c <= 0)] = t  # overlapping by round-off and approaching: collide now
    return out


def _wall_times(x, v, width, height, t):
    out = np.full(x.shape[:1] + (4,), np.inf, dtype=x.dtype)
    with np.errstate(divide="ignore", invalid="ignore"):
        for axis, size in ((0, width), (1, height)):
            lo, hi = v[:, axis] < 0, v[:, axis] > 0
            out[lo, 2 * axis] = t + np.maximum((1 - x[lo, axis]) / v[lo, axis], 0)
            out[hi, 2 * axis + 1] = t + np.maximum((size - 1 - x[hi, axis]) / v[hi, axis], 0)
    return out


def reference_run(positions, velocities, width, height, e, r, n_collisions,
                  dtype=np.longdouble, record_every: int = 1):
    """An independent event-driven re-run in `dtype` (walls, disk-disk time n_col).

    Every disk moves at every event (no cells, no lazy times); absolute predicted times of
    all pairs and walls are stored and only those of the disks in the last event are
    recomputed (O(N) per event, plus an O(N^2) argmin in C). Written apart from the
    package's kernels. Returns a dict: n (recorded collision counts), x, v [R, N, 2] in
    `dtype`, t (time of each recorded collision), log_E after every collision (entry 0 the
    start), t_col (time of every collision), pairs (i, j) of every collision.
    """
    x = np.array(positions, dtype=dtype)
    v = np.array(velocities, dtype=dtype)
    width, height = dtype(width), dtype(height)
    e, r = dtype(e), dtype(r)
    n = x.shape[0]
    iu, ju = np.triu_indices(n, 1)
    pair_index = np.full((n, n), -1, np.int64)
    pair_index[iu, ju] = np.arange(iu.size)
    pair_index[ju, iu] = np.arange(iu.size)
    involving = [np.delete(pair_index[i], i) for i in range(n)]
    t = dtype(0)
    tp = _pair_times(x, v, iu, ju, t)
    tw = _wall_times(x, v, width, height, t)
    energy = (v * v).sum() / 2
    log_E = [math.log(energy)]
    t_col, pairs, rec_n, rec_x, rec_v, rec_t = [], [], [0], [x.copy()], [v.copy()], [t]
    done = 0
    while done < n_collisions:
        k = int(np.argmin(tp))
        w = int(np.argmin(tw))
        t_next = min(tp[k], tw.flat[w])
        if not np.isfinite(t_next):
            raise RuntimeError("reference engine: no further event")
        x += v * (t_next - t)
        t = t_next
        if tp[k] <= tw.flat[w]:
            i, j = int(iu[k]), int(ju[k])
            d = x[j] - x[i]
            nrm = d / np.sqrt(d @ d)
            g = v[i] - v[j]
            gn = (g @ nrm) * nrm
            gt = g - gn
            dvel = (1 + r) / 2 * gn + (1 - e) / 2 * gt
            v[i] -= dvel
            v[j] += dvel
            energy -= (1 - r * r) / 4 * (gn @ gn) + (1 - e * e) / 4 * (gt @ gt)
            done += 1
            pairs.append((i, j))
            t_col.append(t)
            log_E.append(math.log(energy))
            moved = (i, j)
            if done % record_every == 0:
                rec_n.append(done)
                rec_x.append(x.copy())
                rec_v.append(v.copy())
                rec_t.append(t)
        else:
            i, side = divmod(w, 4)
            v[i, side // 2] = -v[i, side // 2]
            moved = (i,)
        idx = np.unique(np.concatenate([involving[m] for m in moved]))
        tp[idx] = _pair_times(x, v, iu[idx], ju[idx], t)
        for m in moved:
            tw[m] = _wall_times(x[m:m + 1], v[m:m + 1], width, height, t)[0]
    return dict(n=np.array(rec_n), x=np.array(rec_x), v=np.array(rec_v),
                t=np.array(rec_t), log_E=np.array(log_E), t_col=np.array(t_col),
                pairs=np.array(pairs))
