"""What each figure reads: one function per figure (the rules of workflow/rules/figures.smk),
from its input files and params to the Figure drawn by its function in edmd.plots.

`inputs` maps each named input of the rule to its list of files, one per scene of the
params' `scenes`, in their order; every array file names the scene that made it (its
`scene` array), and a file that holds another scene is refused. `p` is the rule's params: the scenes' descriptions (`scenes`,
pipeline.scenes.scene_info) and the readings.
"""

from __future__ import annotations


def by_scene(paths, scenes: dict, keys=None) -> dict:
    """{scene: the file's arrays with its `info`}, for the files of `paths` (one per scene of
    `scenes`, in its order): a file that holds another scene is refused, naming it."""
    from edmd.pipeline.files import DamagedFileError, load_arrays

    out = {}
    for path, scene in zip(paths, scenes, strict=True):
        data = load_arrays(path, None if keys is None else [*keys, "scene"])
        held = str(data.pop("scene"))
        if held != scene:
            raise DamagedFileError(f"{path}: holds scene {held}, not {scene}; delete it and "
                                   "run snakemake again")
        out[scene] = dict(data, info=scenes[scene])
    return out


def _pairs(data, readings):
    """One row per geometry reading: its paper scene against its elastic control."""
    return [dict(paper=data[pair["paper"]], control=data[pair["control"]])
            for pair in readings.values()]


def fig1_box(inputs, p):
    from edmd.plots.box import box_figure
    from edmd.sim.geometry import area_fraction, box_size, lattice_positions
    from edmd.sim.spec import RunSpec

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

    series = by_scene(inputs["series"], p["scenes"],
                      ["n_col", "log_E", "eps", "transient", "seeds"])
    for d in series.values():
        d["transient"] = int(d["transient"])
    return energy_figure(series)


def fig3_scaled_energy(inputs, p):
    from edmd.plots.energy import scaled_energy_figure

    series = by_scene(inputs["series"], p["scenes"],
                      ["n_col", "log_E_scaled", "transient", "seeds"])
    for d in series.values():
        d["transient"] = int(d["transient"])
    return scaled_energy_figure(series)


def fig4_spectrum(inputs, p):
    from edmd.plots.spectrum import spectrum_figure

    return spectrum_figure(by_scene(inputs["spectra"], p["scenes"]))


def fig5_pdf(inputs, p):
    from edmd.plots.pdf import pdf_figure

    return pdf_figure(_pairs(by_scene(inputs["pdfs"], p["scenes"]), p["readings"]))


def fig6_displacement(inputs, p):
    from edmd.plots.displacement import displacement_figure

    return displacement_figure(_pairs(by_scene(inputs["fields"], p["scenes"]),
                                      p["readings"]))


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

    return lorentzian_figure(_pairs(by_scene(inputs["spectra"], p["scenes"]),
                                    p["readings"]))


def figS2_rotation(inputs, p):
    from edmd.pipeline.files import read_table
    from edmd.plots.rotation import rotation_figure

    energy = by_scene(inputs["series"], p["energy_scenes"])
    spectra = by_scene(inputs["spectra"], p["energy_scenes"])
    pdfs = by_scene(inputs["pdfs"], p["snapshot_scenes"])
    table = {row["scene"]: row for row in read_table(inputs["eddies"][0])}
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
