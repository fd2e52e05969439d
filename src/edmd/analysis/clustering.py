"""Density clustering of a snapshot: how far the disks bunch compared with an ideal gas.

Two measures, both 1 for independent uniform positions (an ideal gas), 0 for a perfect
lattice commensurate with the probe, and large when disks gather:

- `occupancy_variance_ratio`: the variance of the number of disks in equal cells over its
  ideal-gas (multinomial) value lambda (1 - 1/M), lambda = N / M. All N disks in one cell
  give N.
- `low_k_structure_factor`: S(k) = |sum_j exp(i k . r_j)|^2 / N at the smallest wave vectors
  of the box, (2 pi / W, 0) and (0, 2 pi / H), averaged.

A hard-disk liquid in equilibrium sits below 1 (excluded volume: its compressibility), so
the sweeps compare an inelastic run with its elastic (e = 1) control at the same density.
"""

from __future__ import annotations

import numpy as np


def cell_grid(n_disks: int, width: float, height: float, disks_per_cell: float = 16.0):
    """(cells along x, cells along y): about `disks_per_cell` disks per cell, cells near
    square, at least 2 cells in all."""
    cells = max(2.0, n_disks / disks_per_cell)
    nx = max(1, int(round(np.sqrt(cells * width / height))))
    ny = max(1, int(round(cells / nx)))
    if nx * ny < 2:
        nx, ny = (2, 1) if width >= height else (1, 2)
    return nx, ny


def cell_counts(positions, width: float, height: float, cells) -> np.ndarray:
    """Disks per cell of a (nx, ny) grid over [0, W] x [0, H]; positions [..., N, 2]."""
    nx, ny = cells
    p = np.asarray(positions, float)
    ix = np.clip((p[..., 0] / width * nx).astype(np.int64), 0, nx - 1)
    iy = np.clip((p[..., 1] / height * ny).astype(np.int64), 0, ny - 1)
    flat = ix * ny + iy
    lead = flat.shape[:-1]
    flat = flat.reshape(-1, flat.shape[-1])
    counts = np.zeros((flat.shape[0], nx * ny), np.int64)
    for row, f in zip(counts, flat):
        row += np.bincount(f, minlength=nx * ny)
    return counts.reshape(*lead, nx * ny)


def occupancy_variance_ratio(positions, width: float, height: float, cells) -> np.ndarray:
    """Variance of the cell occupancy over its ideal-gas value, per snapshot ([..., N, 2] ->
    [...]). Expectation exactly 1 for independent uniform positions."""
    counts = cell_counts(positions, width, height, cells).astype(float)
    m = counts.shape[-1]
    lam = counts.sum(axis=-1, keepdims=True) / m
    variance = np.mean((counts - lam) ** 2, axis=-1)
    return variance / (lam[..., 0] * (1.0 - 1.0 / m))


def low_k_structure_factor(positions, width: float, height: float) -> np.ndarray:
    """S(k) at the two smallest wave vectors of the box, averaged, per snapshot."""
    p = np.asarray(positions, float)
    n = p.shape[-2]
    sx = np.abs(np.exp(2j * np.pi * p[..., 0] / width).sum(axis=-1)) ** 2 / n
    sy = np.abs(np.exp(2j * np.pi * p[..., 1] / height).sum(axis=-1)) ** 2 / n
    return 0.5 * (sx + sy)


def clustering_summary(snapshots, transient: int, collisions: int,
                       disks_per_cell: float = 16.0) -> dict:
    """Both measures over the observation [transient, transient + collisions) of a scene's
    runs, per run then mean and standard error over runs: over the first and second half of
    the observation (its growth along n_col) and over all of it.

    snapshots: one (n_col [S], positions [S, N, 2], box width, box height) per run.
    """
    half = transient + collisions // 2
    values = {k: [] for k in ("occupancy_first", "occupancy_second", "occupancy",
                              "sk_first", "sk_second", "sk")}
    cells = (0, 0)
    for n_col, positions, width, height in snapshots:
        n_col = np.asarray(n_col)
        keep = (n_col >= transient) & (n_col < transient + collisions)
        n_col, pos = n_col[keep], np.asarray(positions)[keep]
        cells = cell_grid(pos.shape[1], width, height, disks_per_cell)
        series = {"occupancy": occupancy_variance_ratio(pos, width, height, cells),
                  "sk": low_k_structure_factor(pos, width, height)}
        first, second = n_col < half, n_col >= half
        for name, s in series.items():
            values[f"{name}_first"].append(s[first].mean())
            values[f"{name}_second"].append(s[second].mean())
            values[name].append(s.mean())
    row = dict(seeds=len(values["sk"]), cells_x=cells[0], cells_y=cells[1])
    for key, vals in values.items():
        x = np.asarray(vals, float)
        row[key] = float(x.mean())
        row[f"{key}_err"] = float(x.std(ddof=1) / np.sqrt(x.size)) if x.size > 1 else float("nan")
    return row


def clustering_of_run_files(paths, transient: int, collisions: int,
                            disks_per_cell: float = 16.0) -> dict:
    """clustering_summary of run files (docs/run-file.md), read through edmd.sim.runfile."""
    from edmd.sim.runfile import read_datasets

    def snapshots():
        for path in paths:
            run = read_datasets(path, ["snapshots/n_col", "snapshots/positions"],
                                attrs=["box_width", "box_height"])
            yield (run["snapshots/n_col"], run["snapshots/positions"],
                   float(run["box_width"]), float(run["box_height"]))

    return clustering_summary(snapshots(), transient, collisions, disks_per_cell)
