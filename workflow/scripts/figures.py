"""Draw the figures of one figure job (rule figures_<k>, config figure_jobs): one loader per figure.

Each loader reads that figure's analysis files (named inputs "<figure>_<key>") and its params
(params.figures[<figure>]) and returns the Figure from its function in edmd.plots. One process
draws several figures: matplotlib, numpy and the script preamble are paid once per job, also
when the job's threads draw them in forked workers (edmd.workers).
"""

import time

from edmd.plots import figure_text, save
from edmd.workers import run_tasks
from script_common import as_list, load_npz, record_usage, redirect_output


def fig1_box(inputs, p):
    from edmd.sim.geometry import area_fraction, box_size, lattice_positions
    from edmd.sim.spec import RunSpec
    from edmd.plots.box import box_figure

    box = p["box"]

    def state(reading, phi):
        # Not validated: phi = 1 (the jammed packing) is drawn, never simulated.
        spec = RunSpec(geometry=reading, lx=box["lx"], ly=box["ly"], phi=phi)
        width, height = box_size(spec)
        positions = lattice_positions(spec.lx, spec.ly, phi, reading, height)
        return dict(phi=phi, positions=positions, width=width, height=height,
                    area_fraction=area_fraction(len(positions), width, height))

    return box_figure([dict(reading=reading, lx=box["lx"], ly=box["ly"],
                            dense=state(reading, box["phi_dense"]),
                            expanded=state(reading, box["phi_expanded"]))
                       for reading in ("tight", "literal")])


def fig2_energy(inputs, p):
    from edmd.plots.energy import energy_figure

    series = {}
    for (scene, info), path in zip(p["scenes"].items(), inputs("series")):
        d = load_npz(path, ["n_col", "log_E", "eps", "transient", "seeds"])
        series[scene] = dict(n_col=d["n_col"], log_E=d["log_E"], eps=d["eps"],
                             transient=int(d["transient"]), seeds=d["seeds"], info=info)
    return energy_figure(series)


def fig3_scaled_energy(inputs, p):
    from edmd.plots.energy import scaled_energy_figure

    series = {}
    for (scene, info), path in zip(p["scenes"].items(), inputs("series")):
        d = load_npz(path, ["n_col", "log_E_scaled", "transient", "seeds"])
        series[scene] = dict(n_col=d["n_col"], log_E_scaled=d["log_E_scaled"],
                             transient=int(d["transient"]), seeds=d["seeds"], info=info)
    return scaled_energy_figure(series)


def _by_scene(inputs, key, p):
    return {scene: dict(load_npz(path), info=info)
            for (scene, info), path in zip(p["scenes"].items(), inputs(key))}


def _pairs(data, p):
    """One row per geometry reading: its paper scene against its elastic control."""
    return [dict(paper=data[pair["paper"]], control=data[pair["control"]])
            for pair in p["readings"].values()]


def fig4_spectrum(inputs, p):
    from edmd.plots.spectrum import spectrum_figure

    return spectrum_figure(_by_scene(inputs, "spectra", p))


def fig5_pdf(inputs, p):
    from edmd.plots.pdf import pdf_figure

    return pdf_figure(_pairs(_by_scene(inputs, "pdfs", p), p))


def fig6_displacement(inputs, p):
    from edmd.plots.displacement import displacement_figure

    return displacement_figure(_pairs(_by_scene(inputs, "fields", p), p))


def fig7_billiard(inputs, p):
    import numpy as np

    from edmd.analysis.billiard import (
        billiard_trajectory,
        cage,
        mean_free_path,
        reachable_area,
        reachable_region,
    )
    from edmd.plots.billiard import billiard_figure

    b = p["billiard"]
    angle = np.random.default_rng(b["seed"]).uniform(0, 2 * np.pi)
    path = billiard_trajectory(b["phi"], (0.0, 0.0), (np.cos(angle), np.sin(angle)),
                               b["bounces"])
    return billiard_figure(b["phi"], cage(b["phi"]), reachable_region(b["phi"], 600),
                           path.points, reachable_area(b["phi"]), mean_free_path(b["phi"]))


def figS1_lorentzian(inputs, p):
    from edmd.plots.lorentzian import lorentzian_figure

    return lorentzian_figure(_pairs(_by_scene(inputs, "spectra", p), p))


def figS2_rotation(inputs, p):
    from edmd.plots.rotation import rotation_figure
    from edmd.pipeline.files import read_table

    energy = {scene: dict(load_npz(path), info=info) for (scene, info), path in
              zip(p["energy_scenes"].items(), inputs("series"))}
    spectra = {scene: dict(load_npz(path), info=info) for (scene, info), path in
               zip(p["energy_scenes"].items(), inputs("spectra"))}
    pdfs = {scene: dict(load_npz(path), info=info) for (scene, info), path in
            zip(p["snapshot_scenes"].items(), inputs("pdfs"))}
    table = {row["scene"]: row for row in read_table(inputs("eddies")[0])}
    rows = []
    for reading, pair in p["readings"].items():
        if not pair.get("rotating"):
            continue
        shown = [pair["paper"], *pair["rotating"]]
        compared = [pair["paper"], pair["control"], *pair["rotating"], pair["rotating_control"]]
        controls = {pair["control"], pair["rotating_control"]}
        eddies = [dict({k: float(table[s][k]) for k in
                        ("vortex_number", "vortex_number_err", "vortex_null_mean",
                         "lag_snapshots")},
                       info=p["snapshot_scenes"][s], control=s in controls) for s in compared]
        rows.append(dict(reading=reading, info=p["energy_scenes"][pair["paper"]],
                         energies=[energy[s] for s in shown],
                         spectra=[spectra[s] for s in shown],
                         pdfs=[dict(pdfs[s], control=s in controls) for s in compared],
                         eddies=eddies))
    return rotation_figure(rows)


def draw(name):
    """Draw one figure of the job and save its files; return what its log says."""
    def inputs(key):
        return as_list(snakemake.input[f"{name}_{key}"])

    start = time.process_time()
    fig = globals()[name](inputs, snakemake.params.figures[name])  # imports pyplot, styled
    save(fig, snakemake.params.files[name])
    import matplotlib.pyplot as plt

    plt.close(fig)
    # The CPU time is what FIGURE_COST (workflow/rules/figures.smk) balances jobs by.
    return (f"{name}: drawn in {time.process_time() - start:.2f} CPU s; its titles and "
            f"legends:\n{figure_text(fig)}")


def main(snakemake):
    redirect_output(snakemake)
    record_usage(snakemake)
    names = list(snakemake.params.figures)
    # On the job's threads: forked workers share the imports, the longest figure first.
    for text in run_tasks(draw, names, snakemake.threads, cost=snakemake.params.costs.get):
        print(text)


if "snakemake" in globals():
    main(snakemake)
