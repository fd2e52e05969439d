"""Displacement fields over long intervals and their eddies (paper Fig. 6).

The paper shows Delta x_i(n) = x_i(n + dn) - x_i(n), dn = 20 x 256 collisions, and sees
"eddy like structure", a long-range correlation of the time-averaged motion. Here the claim
is made quantitative: bin the displacements on a grid, take the vorticity of the cell means,
and compare the enstrophy with the same field after permuting displacements among disks
(which keeps every displacement and every position, and destroys only their pairing).

Box convention: the box is [0, box_width] x [0, box_height] (engine coordinates). Grids are
indexed [iy, ix] (row = y), like an image with origin="lower".
"""

from __future__ import annotations

import numpy as np


def displacement_field(pos_a, pos_b):
    """Delta x_i = pos_b_i - pos_a_i for positions [N, 2] at two times.

    For periodic runs pass the unwrapped positions the engine stores (docs/run-file.md), so
    a disk crossing the boundary does not show a jump of one box length.
    """
    a = np.asarray(pos_a, dtype=float)
    b = np.asarray(pos_b, dtype=float)
    if a.shape != b.shape or a.shape[-1] != 2:
        raise ValueError(f"positions must both be [N, 2], got {a.shape} and {b.shape}")
    return b - a


def _cells(n_cells) -> tuple[int, int]:
    nx, ny = (n_cells, n_cells) if np.isscalar(n_cells) else n_cells
    return int(nx), int(ny)


def _grid_cells(p, box_width, box_height, nx, ny, periodic=False):
    """Cell index iy * nx + ix [N] of every position p [N, 2] and the disks per cell
    [ny, nx]: the cells of coarse_grained_field (wrapped when `periodic`, else clipped)."""
    x, y = p[:, 0], p[:, 1]
    if periodic:
        x, y = np.mod(x, box_width), np.mod(y, box_height)
    dx, dy = box_width / nx, box_height / ny
    flat = (np.clip((y / dy).astype(int), 0, ny - 1) * nx
            + np.clip((x / dx).astype(int), 0, nx - 1))
    return flat, np.bincount(flat, minlength=nx * ny).reshape(ny, nx)


def coarse_grained_field(positions, displacements, box_width, box_height, n_cells, periodic=False):
    """Mean displacement per grid cell (nx x ny cells; n_cells an int or (nx, ny)).

    Each disk is assigned to the cell containing its position (use the start positions, or
    midpoints, consistently); positions are wrapped into the box when `periodic`, clipped
    onto the edge cells otherwise. Empty cells are NaN.
    Returns (x_centres [nx], y_centres [ny], ux [ny, nx], uy [ny, nx], counts [ny, nx]).
    """
    nx, ny = _cells(n_cells)
    p = np.asarray(positions, dtype=float)
    u = np.asarray(displacements, dtype=float)
    dx, dy = box_width / nx, box_height / ny
    flat, counts = _grid_cells(p, box_width, box_height, nx, ny, periodic)
    with np.errstate(invalid="ignore", divide="ignore"):
        ux = np.bincount(flat, u[:, 0], nx * ny).reshape(ny, nx) / counts
        uy = np.bincount(flat, u[:, 1], nx * ny).reshape(ny, nx) / counts
    xc = (np.arange(nx) + 0.5) * dx
    yc = (np.arange(ny) + 0.5) * dy
    return xc, yc, ux, uy, counts


def _vorticity_of_grid(ux, uy, dx, dy, periodic=False, boundary="one_sided"):
    """omega = d(uy)/dx - d(ux)/dy on a cell grid [iy, ix], or on a stack of grids
    [..., iy, ix] at once (element by element the same arithmetic, so the same bits)."""
    if periodic:
        duy_dx = (np.roll(uy, -1, axis=-1) - np.roll(uy, 1, axis=-1)) / (2.0 * dx)
        dux_dy = (np.roll(ux, -1, axis=-2) - np.roll(ux, 1, axis=-2)) / (2.0 * dy)
        return duy_dx - dux_dy
    # Centred differences inside; at the walls numpy's first-order one-sided differences.
    omega = np.gradient(uy, dx, axis=-1) - np.gradient(ux, dy, axis=-2)
    if boundary == "nan":
        omega[..., 0, :] = omega[..., -1, :] = omega[..., :, 0] = omega[..., :, -1] = np.nan
    elif boundary != "one_sided":
        raise ValueError(f"boundary must be 'one_sided' or 'nan', got {boundary!r}")
    return omega


def coarse_grained_vorticity(
    positions, displacements, box_width, box_height, n_cells, periodic=False, boundary="one_sided"
):
    """Vorticity omega = d(u_y)/dx - d(u_x)/dy of the cell-mean displacement field [ny, nx].

    u is the displacement (a velocity integrated over dn), so omega is twice the mean
    rotation angle of a neighbourhood over the interval: u = (-y, x) gives omega = 2.
    Derivatives are centred differences between neighbouring cells. Boundary handling:
    periodic=True wraps around; otherwise boundary="one_sided" (default) uses first-order
    one-sided differences in the edge cells, boundary="nan" leaves them NaN. Any difference
    touching an empty cell is NaN.
    """
    nx, ny = _cells(n_cells)
    _, _, ux, uy, _ = coarse_grained_field(
        positions, displacements, box_width, box_height, (nx, ny), periodic=periodic
    )
    return _vorticity_of_grid(ux, uy, box_width / nx, box_height / ny, periodic, boundary)


def _permutations(rng, n, n_shuffles):
    """`n_shuffles` permutations of range(n) as rows [n_shuffles, n]: the same random
    stream as a loop calling rng.permutation(n), since Generator.permuted shuffles row after
    row with the same Fisher-Yates draws as rng.permutation (one call instead of K)."""
    out = np.tile(np.arange(n, dtype=np.intp), (n_shuffles, 1))
    return rng.permuted(out, axis=1, out=out)


def _with_shuffles(rng, n, n_shuffles):
    """Rows [1 + n_shuffles, n] of disk indices: the identity, then `_permutations`. The
    fields u[rows[k]] are the field and its shuffles, so one pass over them gives a
    statistic (row 0) and its null (rows 1:)."""
    return np.vstack([np.arange(n, dtype=np.intp), _permutations(rng, n, n_shuffles)])


def _cell_sums(flat, weights, n_bins):
    """Per-cell sums of weights [..., N] (cell index `flat` [N] of every disk): [..., n_bins].

    One bincount over all leading rows at once; each cell still sums its disks in their
    order, so every row equals np.bincount(flat, row, n_bins) bit for bit.
    """
    w = np.asarray(weights, dtype=float)
    rows = int(np.prod(w.shape[:-1], dtype=int))
    idx = (np.arange(rows)[:, None] * n_bins + flat[None, :]).ravel()
    return np.bincount(idx, w.reshape(-1), rows * n_bins).reshape(w.shape[:-1] + (n_bins,))


def _rows(a):
    """a [K, ...] as C-contiguous rows [K, M]. A reduction along axis 1 of these runs numpy's
    pairwise sum over each row as over that row alone, so it has the bits of the row-by-row
    reduction; on a strided or F-ordered array (ell[:, ok] is one) numpy adds across rows
    instead, in another order."""
    a = np.ascontiguousarray(a)
    return a.reshape(len(a), -1)


def _cell_means(p, u, rows, box_width, box_height, nx, ny, periodic):
    """Cell means ux, uy [K, ny, nx] (C order) of the fields u[rows[k]] (displacements
    u [N, 2], rows [K, N] of disk indices), and the disks per cell [ny, nx]."""
    flat, counts = _grid_cells(p, box_width, box_height, nx, ny, periodic)
    shape = (len(rows), ny, nx)
    with np.errstate(invalid="ignore", divide="ignore"):
        ux = _cell_sums(flat, np.take(u[:, 0], rows), nx * ny).reshape(shape) / counts
        uy = _cell_sums(flat, np.take(u[:, 1], rows), nx * ny).reshape(shape) / counts
    return ux, uy, counts


def _enstrophy_ratio(p, u, rows, box_width, box_height, nx, ny, periodic, boundary):
    """Enstrophy ratio [K] of the fields u[rows[k]] (u [N, 2], rows [K, N] of disk indices)."""
    dx, dy = box_width / nx, box_height / ny
    ux, uy, _ = _cell_means(p, u, rows, box_width, box_height, nx, ny, periodic)
    omega = _vorticity_of_grid(ux, uy, dx, dy, periodic, boundary)
    mean_sq = np.nanmean(_rows(omega**2), axis=1)
    # |Delta x_i|^2 per disk, then permuted: the numbers each permuted field would give.
    return mean_sq * (dx * dy) / np.mean(_rows(np.sum(u**2, axis=1)[rows]), axis=1)


def eddy_strength(
    positions,
    displacements,
    box_width,
    box_height,
    n_cells,
    rng,
    n_shuffles: int = 200,
    periodic=False,
    boundary="one_sided",
) -> dict:
    """Coarse-grained enstrophy of the displacement field against a shuffled null.

    Strength S = <omega^2>_cells * (cell area) / <|Delta x|^2>_disks: dimensionless, the
    rotational part of the cell-mean field relative to the typical displacement.
    Null: the same displacements randomly permuted among the disks, `n_shuffles` times.
    Permuting keeps the denominator, so S / S_null compares enstrophies directly; cells of
    m disks carry noise ~ 1/m in S_null, which is why a null is needed at all.

    Returns dict: strength, null_mean, null_std, ratio (= strength / null_mean),
    ratio_err (= null_std / null_mean: the spread the ratio has when there are no eddies;
    a single field gives no other error), z_score (= (strength - null_mean) / null_std),
    p_value (= (1 + #{S_null >= S}) / (1 + n_shuffles)), null (array of S_null).
    """
    nx, ny = _cells(n_cells)
    p = np.asarray(positions, dtype=float)
    u = np.asarray(displacements, dtype=float)
    ratios = _enstrophy_ratio(p, u, _with_shuffles(rng, len(u), n_shuffles), box_width,
                              box_height, nx, ny, periodic, boundary)
    strength, null = ratios[0], ratios[1:]
    null_mean, null_std = float(null.mean()), float(null.std(ddof=1))
    return {
        "strength": float(strength),
        "null_mean": null_mean,
        "null_std": null_std,
        "ratio": float(strength / null_mean),
        "ratio_err": null_std / null_mean,
        "z_score": float((strength - null_mean) / null_std),
        "p_value": float((1 + np.sum(null >= strength)) / (1 + n_shuffles)),
        "null": null,
    }


def displacement_correlation(
    positions, displacements, r_bins, use_directions=True, subtract_mean=True, periodic_box=None
):
    """Spatial correlation C(r) = < u_i . u_j > over pairs i < j with |x_i - x_j| in each r bin.

    use_directions=True (default): u_i = Delta x_i / |Delta x_i|, the unit direction, so
    C = <cos(angle between displacements)>: 1 aligned, 0 independent, < 0 counter-moving
    (an eddy of diameter D gives C(r ~ D) < 0). use_directions=False: C is normalised by
    <|u|^2> instead. subtract_mean=True removes the mean displacement first, so a drift of
    the whole packing does not pass for long-range correlation. periodic_box=(W, H) uses
    minimum-image distances.

    Returns (r_centres, C, C_err, pair_counts). C_err = std / sqrt(pairs) per bin, a lower
    bound (pairs sharing a disk are not independent). Empty bins give NaN.
    """
    p = np.asarray(positions, dtype=float)
    u = np.asarray(displacements, dtype=float)
    if subtract_mean:
        u = u - u.mean(axis=0)
    if use_directions:
        norm = np.linalg.norm(u, axis=1)
        ok = norm > 0
        p, u = p[ok], u[ok] / norm[ok, None]
    else:
        u = u / np.sqrt(np.mean(np.sum(u**2, axis=1)))
    i, j = np.triu_indices(len(p), k=1)
    sep = p[i] - p[j]
    if periodic_box is not None:
        box = np.asarray(periodic_box, dtype=float)
        sep -= box * np.round(sep / box)
    r = np.hypot(sep[:, 0], sep[:, 1])
    prod = np.sum(u[i] * u[j], axis=1)
    edges = np.asarray(r_bins, dtype=float)
    nb = edges.size - 1
    b = np.searchsorted(edges, r, side="right") - 1
    inside = (b >= 0) & (b < nb)
    b, prod = b[inside], prod[inside]
    counts = np.bincount(b, minlength=nb)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.bincount(b, prod, nb) / counts
        var = np.bincount(b, prod**2, nb) / counts - mean**2
        err = np.sqrt(np.maximum(var, 0.0) / counts)
    return 0.5 * (edges[1:] + edges[:-1]), mean, err, counts


def coherence(positions, displacements, box_width, box_height, n_cells, periodic=False):
    """Share of <|Delta x|^2> carried by the cell-mean field (count-weighted).

    Q = sum_cells m_c |U_c|^2 / sum_i |Delta x_i|^2, U_c the mean displacement of the m_c disks
    in cell c: 1 when every disk moves with its cell, ~ 1 / (disks per cell) for independent
    displacements (measure it against `shuffled_null`). Direction-blind: a uniform drift,
    a shear and an eddy all count.
    """
    _, _, ux, uy, counts = coarse_grained_field(
        positions, displacements, box_width, box_height, n_cells, periodic=periodic
    )
    u = np.asarray(displacements, dtype=float)
    return float(np.nansum(counts * (ux**2 + uy**2)) / np.sum(u**2))


def coherence_null(positions, displacements, box_width, box_height, n_cells, rng,
                   n_shuffles=100, periodic=False) -> dict:
    """`coherence` against displacements permuted among disks: the result of
    shuffled_null(lambda q, u: coherence(q, u, ...), ...), computed for all shuffles at once.

    Returns dict: value, null_mean, null_std, ratio (= value / null_mean), z_score.
    """
    nx, ny = _cells(n_cells)
    p = np.asarray(positions, dtype=float)
    u = np.asarray(displacements, dtype=float)
    rows = _with_shuffles(rng, len(u), n_shuffles)  # the field, then its shuffles
    ux, uy, counts = _cell_means(p, u, rows, box_width, box_height, nx, ny, periodic)
    # `coherence` of every field (axis-1 sums over C-contiguous rows: see _rows).
    q = (np.nansum(_rows(counts * (ux**2 + uy**2)), axis=1)
         / np.sum(_rows(np.take(u**2, rows, axis=0)), axis=1))
    return _null_summary(q[0], q[1:])


def _null_summary(value, null):
    """A statistic against its shuffled null: value, null_mean, null_std, ratio, z_score."""
    mean, std = float(np.mean(null)), float(np.std(null, ddof=1))
    return {
        "value": float(value),
        "null_mean": mean,
        "null_std": std,
        "ratio": float(value / mean),
        "z_score": float((value - mean) / std),
    }


def _scale_levels(box_width, box_height, levels):
    """Sub-box grids (nx, ny) of the vortex number: level 0 the whole box, level k ~ 2^k
    roughly square sub-boxes along the shorter side."""
    grids = [(1, 1)]
    short = min(box_width, box_height)
    for k in range(1, levels):
        side = short / 2**k
        grids.append((max(1, round(box_width / side)), max(1, round(box_height / side))))
    return grids


def _rotation_per_level(p, u, rows, box_width, box_height, grids):
    """For each grid: mean over sub-boxes of m_b l_b^2, l_b the normalised angular momentum,
    of the fields u[rows[k]] (u [N, 2], rows [K, N] of disk indices): [K, levels]."""
    ux, uy = np.take(u[:, 0], rows), np.take(u[:, 1], rows)  # [K, N] each
    speed = np.hypot(u[:, 0], u[:, 1])[rows]  # |Delta x_i| per disk, then permuted
    out = []
    for nx, ny in grids:
        ix = np.clip((p[:, 0] * nx / box_width).astype(int), 0, nx - 1)
        iy = np.clip((p[:, 1] * ny / box_height).astype(int), 0, ny - 1)
        b = iy * nx + ix
        m = np.bincount(b, minlength=nx * ny).astype(float)
        ok = m >= 3
        cx = np.bincount(b, p[:, 0], nx * ny) / np.maximum(m, 1)
        cy = np.bincount(b, p[:, 1], nx * ny) / np.maximum(m, 1)
        rx, ry = p[:, 0] - cx[b], p[:, 1] - cy[b]
        ang = _cell_sums(b, rx * uy - ry * ux, nx * ny)
        norm = _cell_sums(b, np.hypot(rx, ry) * speed, nx * ny)
        with np.errstate(invalid="ignore", divide="ignore"):
            ell = ang / norm
        out.append(np.mean(_rows(m[ok] * ell[:, ok] ** 2), axis=1))  # see _rows
    return np.stack(out, axis=1)  # [K, levels], C order as a stack of rows


def vortex_number(positions, displacements, box_width, box_height, rng, n_shuffles=100,
                  levels=3) -> dict:
    """Eddy number: the rotation of the displacement field at every scale, over its shuffled null.

    At level k the box is cut into sub-boxes (level 0: the whole box; then ~2^k per shorter
    side, `_scale_levels`). In sub-box b with m_b disks, start positions r_i about their
    centroid c_b,
        l_b = sum_i (r_i - c_b) x Delta x_i / sum_i |r_i - c_b| |Delta x_i|,
    the normalised angular momentum: 1 for a rigid rotation filling the sub-box, 0 for a
    translation (the centroid makes any uniform drift drop out), O(1 / sqrt(m_b)) at random.
    Lambda_k = <m_b l_b^2>_b is O(1) for independent displacements at every level and grows
    ~ m_b for an eddy the size of the sub-boxes, so one box-filling vortex (level 0) and
    several small ones (level >= 1) both register, unlike the cell enstrophy, which an eddy
    filling a few coarse cells hardly changes (its vorticity sits in cells shared with the
    walls). Like any vorticity measure it also counts a shear (rotation plus strain); the
    quiver plot tells the two apart.
    Null: displacements permuted among the disks (`n_shuffles` times); per level
    R_k = Lambda_k / <Lambda_k>_null; the eddy number is R = max_k R_k, and the same maximum
    over each shuffled field gives its null distribution (so the look-elsewhere effect of
    taking a maximum is in the null too).
    Returns dict: number (R), null_mean, null_std, z_score, p_value, level (argmax k),
    ratios (R_k), grids, null (R of each shuffle).
    """
    p = np.asarray(positions, dtype=float)
    u = np.asarray(displacements, dtype=float)
    grids = _scale_levels(box_width, box_height, levels)
    lam = _rotation_per_level(p, u, _with_shuffles(rng, len(u), n_shuffles), box_width,
                              box_height, grids)
    lam, null_lam = lam[0], lam[1:]  # the field, then its shuffles
    scale = null_lam.mean(axis=0)
    ratios = lam / scale
    null = (null_lam / scale).max(axis=1)
    number = float(ratios.max())
    std = float(null.std(ddof=1))
    return {
        "number": number,
        "null_mean": float(null.mean()),
        "null_std": std,
        "z_score": float((number - null.mean()) / std),
        "p_value": float((1 + np.sum(null >= number)) / (1 + n_shuffles)),
        "level": int(np.argmax(ratios)),
        "ratios": ratios,
        "grids": grids,
        "null": null,
    }


def shuffled_null(statistic, positions, displacements, rng, n_shuffles=100) -> dict:
    """Any field statistic(positions, displacements) against displacements permuted among disks.

    Returns dict: value, null_mean, null_std, ratio (= value / null_mean), z_score.
    """
    p = np.asarray(positions, dtype=float)
    u = np.asarray(displacements, dtype=float)
    value = statistic(p, u)
    null = np.array([statistic(p, u[rng.permutation(len(u))]) for _ in range(n_shuffles)])
    return _null_summary(value, null)


def displacement_protocol(runs, transient: int, lag: int, grid: int, shuffles: int,
                          levels: int, rng) -> dict:
    """Fig. 6 for the runs of one scene: displacement fields and their eddy measures.

    runs: one dict per run with "n_col" [S] and "positions" [S, N, 2] of its snapshots,
    "box_width", "box_height" and "seed". Each run is cut into non-overlapping intervals of
    `lag` snapshot intervals after the transient, one displacement field each; each field
    gets the vortex number (`vortex_number`, `levels` scales, the eddy measure of the claims
    table), the cell enstrophy and the coherence (`grid` cells along x), each over
    `shuffles` shuffled fields. Means per run, then mean and standard error over runs.
    Returns the numbers of the scene's table row, the per-run values and the first field of
    the first run (`example`, what Fig. 6 draws).
    """
    from edmd.analysis.errors import mean_and_error

    per_seed, example = [], None
    for run in runs:
        n_col, positions = run["n_col"], run["positions"]
        first = int(np.searchsorted(n_col, transient))
        width, height = float(run["box_width"]), float(run["box_height"])
        cells = (grid, max(2, round(grid * height / width)))
        per_run = []
        for k in range(first, len(n_col) - lag, lag):
            start, disp = positions[k], displacement_field(positions[k], positions[k + lag])
            eddy = eddy_strength(start, disp, width, height, cells, rng, n_shuffles=shuffles)
            vortex = vortex_number(start, disp, width, height, rng, n_shuffles=shuffles,
                                   levels=levels)
            coh = coherence_null(start, disp, width, height, cells, rng, n_shuffles=shuffles)
            per_run.append((vortex["number"], vortex["z_score"], vortex["level"],
                            eddy["ratio"], eddy["z_score"], coh["ratio"], vortex["null_mean"]))
            if example is None:
                xc, yc, ux, uy, counts = coarse_grained_field(start, disp, width, height, cells)
                example = dict(
                    positions=start, displacements=disp, box_width=width, box_height=height,
                    x_cells=xc, y_cells=yc, ux=ux, uy=uy,
                    vorticity=coarse_grained_vorticity(start, disp, width, height, cells),
                    n_start=n_col[k], n_end=n_col[k + lag],
                    seed=run["seed"], ratio=eddy["ratio"], z_score=eddy["z_score"],
                    vortex_number=vortex["number"], vortex_z=vortex["z_score"],
                    vortex_level=vortex["level"], vortex_ratios=vortex["ratios"],
                )
        per_seed.append(np.mean(per_run, axis=0))
    per_seed = np.array(per_seed)  # [runs, 7]: one mean per run, errors over runs
    (vn, vn_err), (vz, vz_err), (lvl, _), (ratio, ratio_err), (z, z_err), (coh, coh_err), (
        vnull, _) = (mean_and_error(col) for col in per_seed.T)
    return dict(
        example=example, ratios=per_seed[:, 3], vortex_numbers=per_seed[:, 0],
        runs=len(per_seed), cells=cells, lag_collisions=int(example["n_end"] - example["n_start"]),
        vortex_number=vn, vortex_number_err=vn_err, vortex_null_mean=vnull, vortex_z=vz,
        vortex_z_err=vz_err, vortex_level_mean=lvl, eddy_ratio=ratio, eddy_ratio_err=ratio_err,
        eddy_z=z, eddy_z_err=z_err, coherence_ratio=coh, coherence_ratio_err=coh_err,
    )
