"""A plain brute-force event-driven engine, independent of the package's kernels.

Every disk moves at every event and every pair and wall is tested at every event: O(N^2)
per event, obviously correct, slow. The tests compare the fast engine against it and the
engine benchmark times it for a speed ratio.
"""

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
