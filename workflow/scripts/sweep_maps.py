"""One map of a sweep (rule sweep_map, edmd.plots.sweeps): a measure family as heat maps over
(e, phi), or measures against N for a sweep over the system size."""

from edmd.pipeline.files import read_table
from edmd.plots import save
from edmd.plots.sweeps import phase_map_figure, size_figure
from script_common import redirect_output, refusing_damaged_inputs

redirect_output(snakemake)
sweep, family, p = snakemake.wildcards.sweep, snakemake.wildcards.family, snakemake.params
with refusing_damaged_inputs():
    rows = read_table(snakemake.input.table)
if p.kind == "size":
    fig = size_figure(rows, p.measures, f"sweep {sweep}", p.paper_scenes)
else:
    fig = phase_map_figure(rows, p.measures, f"sweep {sweep}, {family}", p.paper_scenes)
save(fig, list(snakemake.output))
print(f"{sweep} {family}: {len(p.measures)} measures")
