# Figures are drawn by config figure_jobs jobs (one Python process each, a rule figures_<k>
# per job; a job of one figure is named after it; `figure_jobs` below says how they are cut),
# each on up to config threads_per_job cores (forked workers, edmd.workers). A process costs
# about a second of imports and matplotlib's first draw, a figure 0.5-3 CPU s (FIGURE_COST);
# figure_jobs: 8 gives one job per figure (a restyled figure then reruns alone). Each figure
# still has one function in src/edmd/plots/ and one PDF + PNG pair.

# What each figure reads (named inputs <figure>_<key> of its job) and its params.
FIGURE_INPUTS = {
    "fig1_box": dict(),
    "fig2_energy": dict(
        series=expand(analysis_file("{scene}", "energy.npz"), scene=PAPER_SCENES)
    ),
    "fig3_scaled_energy": dict(
        series=expand(analysis_file("{scene}", "energy.npz"), scene=PAPER_SCENES)
    ),
    "fig4_spectrum": dict(
        spectra=expand(analysis_file("{scene}", "spectrum.npz"), scene=SPECTRUM_SCENES)
    ),
    "fig5_pdf": dict(
        pdfs=expand(analysis_file("{scene}", "pdf.npz"), scene=SNAPSHOT_SCENES)
    ),
    "fig6_displacement": dict(
        fields=expand(
            analysis_file("{scene}", "displacement.npz"), scene=SNAPSHOT_SCENES
        )
    ),
    "fig7_billiard": dict(),
    "figS1_lorentzian": dict(
        spectra=expand(analysis_file("{scene}", "lorentzian.npz"), scene=TRACE_SCENES)
    ),
    "figS2_rotation": dict(
        series=expand(
            analysis_file("{scene}", "energy.npz"), scene=FIGS2_ENERGY_SCENES
        ),
        spectra=expand(
            analysis_file("{scene}", "spectrum.npz"), scene=FIGS2_ENERGY_SCENES
        ),
        pdfs=expand(analysis_file("{scene}", "pdf.npz"), scene=FIGS2_SNAPSHOT_SCENES),
        eddies=f"{TABLES}/displacement.csv",
    ),
}
FIGURE_PARAMS = {
    "fig1_box": dict(box=config["figures"]["box"]),
    "fig2_energy": dict(scenes=scene_infos(PAPER_SCENES)),
    "fig3_scaled_energy": dict(scenes=scene_infos(PAPER_SCENES)),
    "fig4_spectrum": dict(scenes=scene_infos(SPECTRUM_SCENES)),
    "fig5_pdf": dict(scenes=scene_infos(SNAPSHOT_SCENES), readings=readings_params()),
    "fig6_displacement": dict(
        scenes=scene_infos(SNAPSHOT_SCENES), readings=readings_params()
    ),
    "fig7_billiard": dict(billiard=config["figures"]["billiard"]),
    "figS1_lorentzian": dict(
        scenes=scene_infos(TRACE_SCENES), readings=readings_params()
    ),
    "figS2_rotation": dict(
        energy_scenes=scene_infos(FIGS2_ENERGY_SCENES),
        snapshot_scenes=scene_infos(FIGS2_SNAPSHOT_SCENES),
        readings=readings_params(),
    ),
}


# CPU seconds of each figure on the paper's config (its job's log says "drawn in"), less
# the first figure's start-up: what the figure jobs are balanced by.
FIGURE_COST = {
    "fig1_box": 0.7,
    "fig7_billiard": 0.5,
    "fig2_energy": 1.0,
    "fig3_scaled_energy": 0.6,
    "fig6_displacement": 1.3,
    "fig5_pdf": 1.2,
    "fig4_spectrum": 2.0,
    "figS1_lorentzian": 1.1,
    "figS2_rotation": 3.0,
}


def figure_jobs():
    """{job name: figures}, config figure_jobs jobs. With two or more (and fewer than one
    per figure), the figures that read no analysis (fig1, fig7) form the first job, which
    runs on one core beside the analyses; the others, in FIGURE_NAMES order (the order
    their inputs are ready), are cut into consecutive parts of near-equal drawing time
    (FIGURE_COST), so that each job starts when its stages are done and none is left
    alone at the end. A job of one figure is named after that figure, others
    figures_<k>."""
    n = min(config["figure_jobs"], len(FIGURE_NAMES))
    inputless = [name for name in FIGURE_NAMES if not FIGURE_INPUTS[name]]
    parts, rest = [], list(FIGURE_NAMES)
    if inputless and 1 < n <= len(rest) - len(inputless) + 1:
        parts.append(inputless)
        rest = [name for name in rest if name not in inputless]
    k = n - len(parts)
    cost = [0.0]  # cost[i]: drawing time of rest[:i]
    for name in rest:
        cost.append(cost[-1] + FIGURE_COST[name])
    # Cut j of k - 1 where the cost comes closest to j shares of the total (the later cut on
    # a tie), leaving at least one figure to every job.
    cuts = [0]
    for j in range(1, k):
        share = cost[-1] * j / k
        allowed = range(cuts[-1] + 1, len(rest) - (k - j) + 1)
        cuts.append(min(allowed, key=lambda c: (abs(cost[c] - share), -c)))
    cuts.append(len(rest))
    parts += [rest[a:b] for a, b in zip(cuts, cuts[1:])]
    return {
        names[0] if len(names) == 1 else f"figures_{i + 1}": names
        for i, names in enumerate(parts)
    }


def figure_job_threads(names):
    """Cores of a figure job: one per figure up to threads_per_job; one for the job of the
    figures that read no analysis, which fills a core the analyses leave idle."""
    if not any(FIGURE_INPUTS[name] for name in names):
        return 1
    return min(config["threads_per_job"], len(names))


def figure_job_priority(names):
    reads = any(FIGURE_INPUTS[name] for name in names)
    return PRIORITY["figures" if reads else "figures_without_inputs"]


for job, names in figure_jobs().items():

    rule:
        name:
            job
        input:
            unpack(figure_job_inputs(names)),
            code=code_of("figures.py"),
        output:
            [report_figure(name, name.split("_")[0]) for name in names],
            usage=benchmark_tsv(job),
        log:
            f"{LOGS}/figures/{job}.log",
        priority: figure_job_priority(names)
        conda:
            "../envs/edmd.yaml"
        threads: figure_job_threads(names)
        resources:
            runtime=10,
            mem_mb=2000,
        params:
            figures={name: FIGURE_PARAMS[name] for name in names},
            files={name: figure_files(name) for name in names},
            costs={name: FIGURE_COST[name] for name in names},
        script:
            "../scripts/figures.py"
