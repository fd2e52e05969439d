"""Maps of one sweep (edmd.plots.sweeps): heat maps over (e, phi) per measure family, or
measures against N for a sweep over the system size."""

from edmd.plots import save
from edmd.plots.sweeps import phase_map_figure, size_figure
from edmd.pipeline.files import read_table
from script_common import redirect_output


def main(snakemake):
    redirect_output(snakemake)
    rows = read_table(snakemake.input.table)
    sweep = snakemake.params.sweep
    for family, measures in snakemake.params.families.items():
        if snakemake.params.kind == "size":
            fig = size_figure(rows, measures, f"sweep {sweep}", snakemake.params.paper_scenes)
        else:
            fig = phase_map_figure(rows, measures, f"sweep {sweep}, {family}",
                                   snakemake.params.paper_scenes)
        save(fig, [p for p in snakemake.output if f"_{family}." in p])
        print(f"{sweep} {family}: {len(measures)} measures")


if "snakemake" in globals():
    main(snakemake)
