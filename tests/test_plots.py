"""Figure functions on synthetic arrays: they draw, state the run parameters, keep their
legends and panel labels clear, and save byte-identical files."""

import re

import numpy as np
import pytest

from edmd.plots import describe, save
from edmd.plots.energy import thin
from edmd.plots.spectrum import fit_line

INFO = dict(geometry="tight", phi=1.1, e=0.5, r=1.0, n_disks=256, seeds=10, transient=100,
            collisions=1000, scene="paper_tight")
CONTROL = dict(INFO, e=1.0, scene="elastic_tight")


def test_describe_states_reading_phi_e_n_and_seeds():
    text = describe(INFO)
    for piece in ("tight reading", "1.1", "e = 0.5", "N = 256", "10 seeds"):
        assert piece in text


def test_fit_line_recovers_the_intercept_of_a_power_law():
    x = np.linspace(-4, -2, 8)
    assert fit_line(x, 0.7 - 2 * x, np.full(8, 0.1), -2.0) == pytest.approx(0.7)


def test_thin_keeps_at_most_the_requested_points():
    assert thin(15361, 2000) == 8 and len(range(0, 15361, thin(15361, 2000))) <= 2000
    assert thin(10, 2000) == 1


def _energy_series(rng):
    n = np.arange(1101)
    log_E = -1e-3 * n + np.cumsum(rng.normal(0, 0.01, (3, n.size)), axis=1)
    return dict(n_col=n, log_E=log_E, log_E_scaled=log_E + 1e-3 * n, eps=np.full(3, 1e-3),
                transient=100, info=INFO)


def _spectrum(rng):
    f = np.fft.rfftfreq(1024, 10.0)
    P = np.r_[0, f[1:] ** -2.0]
    binned_f = np.linspace(-4, -2, 6)
    return dict(f=f, power=P, power_err=0.1 * P, null_power=P, null_power_err=0.1 * P,
                slope=-2.0, slope_err=0.05, null_slope=-2.0, null_slope_err=0.02,
                fit_fmin=f[1], fit_fmax=0.01, binned_log_f=binned_f,
                binned_log_P=-2 * binned_f, binned_err=np.full(6, 0.05), segments=10,
                length=1024, dt=10.0, window="hann", info=INFO)


def _pdf(info, k):
    v = np.linspace(-5.85, 5.85, 40)
    d = np.exp(-np.abs(v) * np.sqrt(2)) / np.sqrt(2)
    return dict(v=v, density=d, error=0.1 * d, density_normalised=d, error_normalised=0.1 * d,
                gauss_sigma=1.0, exp_b=0.7, gauss_sigma_normalised=1.0, exp_b_normalised=0.7,
                kurtosis_pooled=k, kurtosis_pooled_err=0.1, kurtosis_normalised=k,
                kurtosis_normalised_err=0.1, snapshots=40, info=info)


def _field(rng, info):
    p = rng.uniform(0, 30, (64, 2))
    return dict(positions=p, displacements=rng.normal(0, 1, (64, 2)), box_width=30.0,
                box_height=30.0, x_cells=np.arange(3) * 10 + 5, y_cells=np.arange(3) * 10 + 5,
                vorticity=rng.normal(0, 1, (3, 3)), n_start=100, n_end=1100, seed=1,
                ratio_mean=2.0, ratio_err=0.1, levels=3, info=info)


def _lorentz(info):
    f = np.fft.rfftfreq(256, 8.0)
    return dict(f=f, power=100 / (1 + (2 * np.pi * f * 100) ** 2), tau=100.0, tau_err=2.0,
                A=100.0, fit_fmax=0.0125, series=16, dt=8.0, info=info)


def _figures(rng, info=INFO, control=CONTROL):
    from edmd.plots.billiard import billiard_figure
    from edmd.plots.box import box_figure
    from edmd.plots.displacement import displacement_figure
    from edmd.plots.energy import energy_figure, scaled_energy_figure
    from edmd.plots.lorentzian import lorentzian_figure
    from edmd.plots.pdf import pdf_figure
    from edmd.plots.spectrum import spectrum_figure

    lattice = dict(phi=1.0, positions=rng.uniform(1, 9, (4, 2)), width=10.0, height=10.0,
                   area_fraction=0.5)
    series = {"paper_tight": dict(_energy_series(rng), info=info)}
    theta = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    return {
        "box": box_figure([dict(reading="tight", lx=2, ly=2, dense=lattice,
                                expanded=dict(lattice, phi=1.3, width=13.0, height=13.0))]),
        "energy": energy_figure(series),
        "scaled": scaled_energy_figure(series),
        "spectrum": spectrum_figure({"paper_tight": dict(_spectrum(rng), info=info)}),
        "pdf": pdf_figure([dict(paper=_pdf(info, 2.0), control=_pdf(control, 0.0))]),
        "displacement": displacement_figure([dict(paper=_field(rng, info),
                                                  control=_field(rng, control))]),
        "billiard": billiard_figure(1.1, 2.2 * np.c_[np.cos(theta[::10]), np.sin(theta[::10])],
                                    0.2 * np.c_[np.cos(theta), np.sin(theta)],
                                    rng.uniform(-0.1, 0.1, (5, 2)), 0.14, 0.31),
        "lorentzian": lorentzian_figure([dict(paper=_lorentz(info), control=_lorentz(control))]),
        "rotation": _rotation_figure(rng, info, control),
    }


def _rotation_figure(rng, info=INFO, control=CONTROL):
    from edmd.plots.rotation import rotation_figure

    rough = dict(info, scene="rough_tight", kappa=0.5, beta=-info["e"])
    rough_control = dict(control, scene="rough_elastic_tight", kappa=0.5, beta=1.0)
    infos = [dict(info, scene="paper_tight"), dict(control, scene="elastic_tight"), rough,
             rough_control]
    series = _energy_series(rng)
    rotating = dict(series, log_E_rot=series["log_E"] - 2.0, info=rough)
    rotating["log_E_rot"][:, 0] = -np.inf  # no spin at the start
    eddy = dict(vortex_number=50.0, vortex_number_err=5.0, vortex_null_mean=1.7,
                lag_snapshots=20.0)
    return rotation_figure([dict(
        reading="tight", info=infos[0], energies=[dict(series, info=infos[0]), rotating],
        spectra=[dict(_spectrum(rng), info=i) for i in (infos[0], rough)],
        pdfs=[_pdf(i, 1.0) for i in infos],
        eddies=[dict(eddy, info=i, control=k % 2 == 1) for k, i in enumerate(infos)])])


def test_every_figure_draws_and_states_its_parameters():
    import matplotlib.pyplot as plt

    figures = _figures(np.random.default_rng(1))
    for name, fig in figures.items():
        text = " ".join(t.get_text() for t in fig.findobj(match=lambda a: hasattr(a, "get_text")))
        assert "Fig." in text, name
        if name not in ("box", "billiard"):
            assert "tight reading" in text and "N = 256" in text, name
        plt.close(fig)


def figure_text(fig):
    return " ".join(t.get_text() for t in fig.findobj(match=lambda a: hasattr(a, "get_text")))


def test_titles_and_legends_name_the_parameters_of_the_data_they_show():
    """Another e, phi, r and N than the paper's: no title or legend names the paper's values,
    and a control that differs from its paper scene in phi says so."""
    import matplotlib.pyplot as plt

    info = dict(INFO, phi=1.3, e=0.8, r=0.9, n_disks=64)
    control = dict(info, e=1.0, r=1.0, phi=1.2, scene="elastic_tight")
    for name, fig in _figures(np.random.default_rng(4), info, control).items():
        text = figure_text(fig)
        plt.close(fig)
        if name in ("box", "billiard"):
            continue
        # Fig. S2 names kappa = 0.5 of its rough disks: there only e = 0.5 is the paper's.
        paper_e = re.search(r"\be = 0\.5\b", text) if name == "rotation" else "0.5" in text
        assert "e = 0.8" in text and not paper_e and "1.1" not in text, (name, text)
        assert "N = 64" in text and "N = 256" not in text, name
        assert "r = 0.9" in text, name
        if name in ("pdf", "lorentzian"):
            assert "1.3 vs 1.2" in text and "e = 0.8 vs 1" in text, (name, text)
    fig = _figures(np.random.default_rng(4))["spectrum"]
    assert "Hann window" in figure_text(fig)
    plt.close("all")


def test_saved_figures_are_byte_identical(tmp_path):
    import matplotlib.pyplot as plt

    blobs = []
    for k in range(2):
        fig = _figures(np.random.default_rng(2))["spectrum"]
        paths = [tmp_path / f"s{k}.pdf", tmp_path / f"s{k}.png"]
        save(fig, paths)
        plt.close(fig)
        blobs.append([p.read_bytes() for p in paths])
    assert blobs[0] == blobs[1]


def test_pdf_fonts_are_vector_and_searchable(tmp_path):
    """Every font of a figure PDF is Type 3 (outlines drawn by the PDF itself, as
    edmd.mplstyle asks, with ps.fonttype equal so matplotlib sizes its subsets alike) and
    carries a ToUnicode map, so its text can be searched and copied."""
    import re

    import matplotlib.pyplot as plt

    from edmd.plots.pdf import pdf_figure

    fig = pdf_figure([dict(paper=_pdf(INFO, 2.0), control=_pdf(CONTROL, 0.0))])
    save(fig, tmp_path / "p.pdf")
    plt.close(fig)
    assert plt.rcParams["ps.fonttype"] == plt.rcParams["pdf.fonttype"] == 3
    data = (tmp_path / "p.pdf").read_bytes()
    fonts = re.findall(rb"/Type /Font\b", data)
    assert fonts and len(fonts) == data.count(b"/Subtype /Type3") == data.count(b"/ToUnicode")
    assert b"FontFile2" not in data  # no embedded TrueType program
    assert set(re.findall(rb"/BaseFont /[A-Z]{6}\+([\w-]+)", data)) >= {b"DejaVuSans",
                                                                      b"DejaVuSans-Oblique"}


def test_no_legend_covers_data_in_any_saved_figure(tmp_path):
    """After `save`, no legend inside an axes covers a line, marker, error bar or band."""
    import matplotlib.pyplot as plt

    from edmd.plots import legend_overlaps

    plt.close("all")
    for name, fig in _figures(np.random.default_rng(4)).items():
        save(fig, tmp_path / f"{name}.png")
        renderer = fig.canvas.get_renderer()
        assert not any(legend_overlaps(ax, renderer) for ax in fig.axes), name
        plt.close(fig)


def test_no_figure_legend_covers_an_axis_label_or_tick_label(tmp_path):
    """A legend of the whole figure (Fig. 7's, below its panels) has room of its own: it
    covers no axis label or tick label of any panel."""
    import matplotlib.pyplot as plt

    plt.close("all")
    for name, fig in _figures(np.random.default_rng(4)).items():
        save(fig, tmp_path / f"{name}.png")
        renderer = fig.canvas.get_renderer()
        labels = [text for ax in fig.axes for axis in (ax.xaxis, ax.yaxis)
                  for text in [axis.label, *axis.get_ticklabels()] if text.get_text()]
        for legend in fig.legends:
            box = legend.get_window_extent(renderer)
            assert not [t.get_text() for t in labels
                        if box.overlaps(t.get_window_extent(renderer))], name
        plt.close(fig)


@pytest.mark.parametrize("loc", ["upper left", "lower right"])
def test_a_legend_over_data_moves_to_a_clear_place_of_its_axes(tmp_path, loc):
    """A curve through the legend's corner (as after a config edit moves the curves): save
    moves the legend to a place of its axes that covers nothing, on its own side first,
    and leaves the y range (and so the layout) as it was."""
    from edmd.plots import legend_overlaps, use_style

    plt = use_style()
    fig, ax = plt.subplots()
    x = np.linspace(0, 1, 200)
    ax.plot(x, np.where(x < 0.5, 0.97, 0.5) if loc.startswith("upper") else
            np.where(x > 0.5, 0.03, 0.5), label="step")
    ax.set_ylim(0, 1)
    ax.legend(loc=loc)
    fig.canvas.draw()
    assert legend_overlaps(ax, fig.canvas.get_renderer())
    save(fig, tmp_path / "f.png")
    renderer = fig.canvas.get_renderer()
    assert not legend_overlaps(ax, renderer)
    assert ax.get_ylim() == (0, 1)
    box, frame = ax.get_legend().get_window_extent(renderer), ax.get_window_extent(renderer)
    upper = box.y0 > frame.y0 + 0.5 * frame.height
    assert upper == loc.startswith("upper")  # the legend's own side had room
    plt.close(fig)


@pytest.mark.parametrize("loc", ["upper left", "lower right"])
def test_a_legend_with_no_clear_place_is_cleared_by_widening_the_axes(tmp_path, loc):
    """Curves along the top and the bottom leave no clear place in the axes: save widens
    the y range on the legend's side until the legend covers no data."""
    from edmd.plots import legend_overlaps, use_style

    plt = use_style()
    fig, ax = plt.subplots()
    x = np.linspace(0, 1, 200)
    ax.plot(x, np.full_like(x, 0.95), label="top")
    ax.plot(x, np.full_like(x, 0.05), label="bottom")
    ax.set_ylim(0, 1)
    ax.legend(loc=loc)
    fig.canvas.draw()
    assert legend_overlaps(ax, fig.canvas.get_renderer())
    save(fig, tmp_path / "f.png")
    renderer = fig.canvas.get_renderer()
    assert not legend_overlaps(ax, renderer)
    box, frame = ax.get_legend().get_window_extent(renderer), ax.get_window_extent(renderer)
    vertical, horizontal = loc.split()  # not moved: still in the corner it was given
    assert (frame.y1 - box.y1 < box.y0 - frame.y0) == (vertical == "upper")
    assert (box.x0 - frame.x0 < frame.x1 - box.x1) == (horizontal == "left")
    lo, hi = ax.get_ylim()
    assert (hi > 1 and lo == 0) if loc.startswith("upper") else (lo < 0 and hi == 1)
    plt.close(fig)


def _panel_label_clashes(fig):
    """Panel labels "(a)", "(b)", ... whose box overlaps a title or a tick label of any
    axes."""
    import re

    from matplotlib.text import Text

    renderer = fig.canvas.get_renderer()
    labels = [t for ax in fig.axes for t in ax.texts if re.fullmatch(r"\([a-l]\)", t.get_text())]
    # The titles (centre, left, right) are the axes' own texts besides those it was given.
    others = [t for ax in fig.axes for t in ax.get_children()
              if isinstance(t, Text) and t not in ax.texts and t.get_text()]
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            span = 1e-9 * (hi - lo)
            others += [tick.label1 for tick, at in zip(axis.get_major_ticks(),
                                                       axis.get_majorticklocs())
                       if lo - span <= at <= hi + span and tick.label1.get_visible()
                       and tick.label1.get_text()]
    return [label.get_text() for label in labels for other in others
            if label.get_window_extent(renderer).overlaps(other.get_window_extent(renderer))]


def test_no_panel_label_collides_with_a_title_or_tick_label(tmp_path):
    import matplotlib.pyplot as plt

    from edmd.plots.benchmarks import estimator_figure

    plt.close("all")
    figures = _figures(np.random.default_rng(5))
    rows = [dict(reading=reading, length=length, runs=runs, cpu_s=1e-5 * length * runs,
                 n_disks=256, phi=1.1, e=0.5, seeds=48, transient=5120,
                 **{k: v for key in ("eps", "slope", "kurtosis")
                    for k, v in ((key, 0.0006431), (f"{key}_err", 3.9e-5 * runs ** -0.5))})
            for reading in ("tight", "literal") for length in (5120, 10240)
            for runs in (1, 10)]
    figures["estimators"] = estimator_figure(rows, 10240, 10)
    for name, fig in figures.items():
        save(fig, tmp_path / f"{name}.png")
        assert not _panel_label_clashes(fig), name
        plt.close(fig)


@pytest.mark.parametrize("key, value, words", [
    ("count_walls", True, ["$n_{col}$ (disk-disk and wall collisions)"]),
    ("count_walls", False, ["$n_{col}$ (disk-disk collisions)"]),
])
def test_labels_name_what_was_computed(key, value, words):
    """A parameter that changes what a number means reaches the labels of the figures that
    show it: what n_col counts (count_walls) on every n_col axis."""
    import matplotlib.pyplot as plt

    info = dict(INFO, **{key: value})
    figures = _figures(np.random.default_rng(2), info=info, control=dict(CONTROL, **{key: value}))
    shown = {name: " ".join(t.get_text() for t in fig.findobj(
        match=lambda a: hasattr(a, "get_text"))) for name, fig in figures.items()}
    for name in ("energy", "scaled", "rotation"):
        for word in words:
            assert word in shown[name], (name, word)
    for fig in figures.values():
        plt.close(fig)


def test_fig_s2_states_the_transient_of_every_run_it_shows():
    """Was: the paper scene's transient, whatever the rotating scenes ran."""
    import matplotlib.pyplot as plt

    from edmd.plots import figure_text
    from edmd.plots import rotation as rotation_module

    fig = _rotation_figure(np.random.default_rng(3))
    assert "transient 100, 1000 collisions observed" in figure_text(fig)
    plt.close(fig)
    rows = dict(eddies=[dict(info=dict(INFO, transient=100)),
                        dict(info=dict(INFO, transient=5120))])
    assert rotation_module._lengths([rows]) == "transient 100 / 5120, 1000 collisions observed"
