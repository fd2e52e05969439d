"""Benchmark 2, summary: per reading, the accuracy horizon, the Lyapunov rate and the
ensemble agreement of eps and of the collision rate (engine against the longdouble reference)."""

from edmd.benchmarks.accuracy import accuracy_summary, plain
from edmd.plots import save
from edmd.plots.benchmarks import accuracy_figure
from edmd.pipeline.files import read_table, write_csv
from script_common import redirect_output

redirect_output(snakemake)
summary, runs_all, records_all = [], [], []
for runs_path, records_path in zip(snakemake.input.runs, snakemake.input.records):
    runs, records = read_table(runs_path), read_table(records_path)
    runs_all += runs
    records_all += records
    row = accuracy_summary(runs)
    summary.append(row)
    print(plain(row))
write_csv(snakemake.output.table, [plain(r) for r in summary])
save(accuracy_figure(summary, runs_all, records_all), snakemake.output.figure)
