"""The vectorised null paths of edmd.analysis.displacement equal their straightforward
definitions bit for bit (one field at a time, one rng.permutation per shuffle, row-by-row
reductions)."""

import numpy as np
import pytest

from edmd.analysis import displacement as d

W, H = 12.0, 10.0


def fields(n=256, seed=0):
    rng = np.random.default_rng(seed)
    p = rng.uniform(0, 1, (n, 2)) * [W, H]
    rel = p - [W / 2, H / 2]
    u = np.column_stack([-rel[:, 1], rel[:, 0]]) + rng.standard_normal((n, 2))
    return p, u


def shuffles(rng, u, k):
    """The field, then k shuffles drawn one by one, as shuffled_null draws them."""
    return [u] + [u[rng.permutation(len(u))] for _ in range(k)]


def same(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.tobytes() == b.tobytes()


def test_permutations_are_the_stream_of_a_permutation_loop():
    for n, k in [(256, 40), (9, 3), (1, 2), (5, 0)]:
        r1, r2 = np.random.default_rng(7), np.random.default_rng(7)
        loop = np.array([r1.permutation(n) for _ in range(k)], dtype=np.intp).reshape(k, n)
        assert same(d._permutations(r2, n, k), loop)
        assert r1.bit_generator.state == r2.bit_generator.state


def test_rows_sums_each_row_as_alone_even_from_an_F_ordered_array():
    x = np.random.default_rng(1).standard_normal((41, 300)) * 1e8
    f = np.asfortranarray(x)[:, ::1]  # what ell[:, ok] gives
    assert same(np.mean(d._rows(f), axis=1), [np.mean(row) for row in x])


@pytest.mark.parametrize("n, cells, periodic, boundary",
                         [(256, (6, 5), False, "one_sided"), (256, 6, True, "one_sided"),
                          (40, (6, 9), False, "nan")])  # 40 disks: empty cells, NaNs
def test_eddy_strength_is_the_enstrophy_of_each_field(n, cells, periodic, boundary):
    p, u = fields(n)
    nx, ny = d._cells(cells)
    area = (W / nx) * (H / ny)

    def strength(f):
        omega = d.coarse_grained_vorticity(p, f, W, H, cells, periodic, boundary)
        return np.nanmean(omega**2) * area / np.mean(np.sum(f**2, axis=1))

    with np.errstate(invalid="ignore"):
        ref = [strength(f) for f in shuffles(np.random.default_rng(3), u, 30)]
        got = d.eddy_strength(p, u, W, H, cells, np.random.default_rng(3), 30, periodic,
                              boundary)
    assert same(got["strength"], ref[0]) and same(got["null"], ref[1:])
    assert got["null_mean"] == float(np.array(ref[1:]).mean())


@pytest.mark.parametrize("n, periodic", [(256, False), (256, True), (30, False)])
def test_coherence_null_is_shuffled_null_of_coherence(n, periodic):
    p, u = fields(n, 1)
    ref = d.shuffled_null(lambda q, f: d.coherence(q, f, W, H, (6, 5), periodic), p, u,
                          np.random.default_rng(4), 30)
    got = d.coherence_null(p, u, W, H, (6, 5), np.random.default_rng(4), 30, periodic)
    assert got == ref


@pytest.mark.filterwarnings("ignore:Mean of empty slice")
@pytest.mark.parametrize("n, levels", [(256, 3), (256, 4), (12, 3)])  # 12: sub-boxes < 3
def test_vortex_number_is_the_rotation_of_each_field(n, levels):
    p, u = fields(n, 2)
    grids = d._scale_levels(W, H, levels)

    def lam(f):
        out = []
        for nx, ny in grids:
            b = (np.clip((p[:, 1] * ny / H).astype(int), 0, ny - 1) * nx
                 + np.clip((p[:, 0] * nx / W).astype(int), 0, nx - 1))
            m = np.bincount(b, minlength=nx * ny).astype(float)
            c = [np.bincount(b, p[:, i], nx * ny) / np.maximum(m, 1) for i in (0, 1)]
            rx, ry = p[:, 0] - c[0][b], p[:, 1] - c[1][b]
            ang = np.bincount(b, rx * f[:, 1] - ry * f[:, 0], nx * ny)
            norm = np.bincount(b, np.hypot(rx, ry) * np.hypot(f[:, 0], f[:, 1]), nx * ny)
            ell = ang / norm
            out.append(np.mean(m[m >= 3] * ell[m >= 3] ** 2))
        return out

    with np.errstate(invalid="ignore", divide="ignore"):
        ref = np.array([lam(f) for f in shuffles(np.random.default_rng(5), u, 25)])
        got = d.vortex_number(p, u, W, H, np.random.default_rng(5), 25, levels)
    scale = ref[1:].mean(axis=0)
    assert same(got["ratios"], ref[0] / scale)
    assert same(got["null"], (ref[1:] / scale).max(axis=1))
    assert same(got["number"], float((ref[0] / scale).max()))  # NaN without a sub-box >= 3
