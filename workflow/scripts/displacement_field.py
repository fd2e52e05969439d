"""Displacement fields over dn = lag x snapshot interval (Fig. 6) and their eddy strength."""

import numpy as np

from edmd.analysis.displacement import (
    coarse_grained_field,
    coarse_grained_vorticity,
    displacement_field,
    eddy_strength,
)
from edmd.io import read_run
from script_common import mean_and_error, output_for, redirect_output, run_files, write_csv

redirect_output(snakemake)


def coherence(start, disp, width, height, cells):
    """Share of <|dx|^2> carried by the cell-mean field (count-weighted): 1 when every disk
    moves with its cell, ~ 1 / (disks per cell) for independent displacements."""
    _, _, ux, uy, counts = coarse_grained_field(start, disp, width, height, cells)
    mean_sq = np.nansum(counts * (ux**2 + uy**2)) / counts.sum()
    return mean_sq / np.mean(np.sum(disp**2, axis=1))


def coherence_ratio(start, disp, width, height, cells, rng, n_shuffles):
    null = [coherence(start, disp[rng.permutation(len(disp))], width, height, cells)
            for _ in range(n_shuffles)]
    return coherence(start, disp, width, height, cells) / np.mean(null)


p = snakemake.params
rng = np.random.default_rng(19950102)
summary = []
for scene, info in p.scenes.items():
    ratios, z_scores, coherences, example = [], [], [], None
    for path in run_files(snakemake, scene):
        run = read_run(path)
        snap = run.snapshots
        first = int(np.searchsorted(snap.n_col, info["transient"]))
        width, height = run.box_width, run.box_height
        cells = (p.grid, max(2, round(p.grid * height / width)))
        per_run = []
        # Non-overlapping intervals [k, k + lag] of the observation, one field each.
        for k in range(first, len(snap.n_col) - p.lag_snapshots, p.lag_snapshots):
            start, disp = snap.positions[k], displacement_field(
                snap.positions[k], snap.positions[k + p.lag_snapshots])
            eddy = eddy_strength(start, disp, width, height, cells, rng, n_shuffles=p.shuffles)
            per_run.append((eddy["ratio"], eddy["z_score"],
                            coherence_ratio(start, disp, width, height, cells, rng, p.shuffles)))
            if example is None:
                xc, yc, ux, uy, counts = coarse_grained_field(start, disp, width, height, cells)
                example = dict(
                    positions=start, displacements=disp, box_width=width, box_height=height,
                    x_cells=xc, y_cells=yc, ux=ux, uy=uy,
                    vorticity=coarse_grained_vorticity(start, disp, width, height, cells),
                    n_start=snap.n_col[k], n_end=snap.n_col[k + p.lag_snapshots],
                    seed=run.spec.seed, ratio=eddy["ratio"], z_score=eddy["z_score"],
                )
        ratios.append(np.mean([r for r, _, _ in per_run]))
        z_scores.append(np.mean([z for _, z, _ in per_run]))
        coherences.append(np.mean([c for _, _, c in per_run]))
    ratio, ratio_err = mean_and_error(ratios)
    z, z_err = mean_and_error(z_scores)
    coh, coh_err = mean_and_error(coherences)
    np.savez_compressed(output_for(snakemake.output.fields, scene, "displacement.npz"),
                        ratio_mean=ratio, ratio_err=ratio_err, ratios=np.array(ratios),
                        **example)
    summary.append(dict(
        scene=scene, geometry=info["geometry"], phi=info["phi"], e=info["e"],
        n_disks=info["n_disks"], seeds=len(ratios),
        lag_collisions=int(example["n_end"] - example["n_start"]),
        cells_x=cells[0], cells_y=cells[1],
        eddy_ratio=ratio, eddy_ratio_err=ratio_err, eddy_z=z, eddy_z_err=z_err,
        coherence_ratio=coh, coherence_ratio_err=coh_err,
    ))
    print(f"{scene}: enstrophy / shuffled = {ratio:.3f} +- {ratio_err:.3f}, coherence / "
          f"shuffled = {coh:.3f} +- {coh_err:.3f}")
write_csv(snakemake.output.table, summary)
