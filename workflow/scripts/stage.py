"""One analysis stage of one scene (the rules of workflow/rules/analyse.smk): the package
function named like the rule (edmd.pipeline.stages), its results written to the outputs of
the same names, its report in the rule's log."""

from contextlib import redirect_stdout

from edmd.pipeline import stages
from script_common import refusing_damaged_inputs

with open(snakemake.log[0], "w") as log, redirect_stdout(log), refusing_damaged_inputs():
    inputs = {k: v for k, v in snakemake.input.items() if k != "code"}
    results = stages.STAGES[snakemake.rule](inputs, dict(snakemake.params.items()))
    stages.write(results, dict(snakemake.output.items()))
    for row in results["row"]:
        print(", ".join(f"{key} = {value}" for key, value in row.items()))
