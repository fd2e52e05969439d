"""The benchmarks' headline numbers as Markdown, read from the benchmark CSVs.

The README points at the file this writes (results/benchmarks/summary.md, rule
bench_summary) instead of quoting numbers typed by hand, so a rerun of
`snakemake benchmarks` on another machine or after an engine change updates every figure
in it. Pure text from rows: the rows are what `edmd.benchmarks.throughput`, `edmd.benchmarks.accuracy` and the
benchmark scripts write.
"""

from __future__ import annotations

import math


def _millions(rate: float) -> str:
    return f"{rate / 1e6:#.2g}" if rate < 1e6 else f"{rate / 1e6:#.3g}"


def _power(x: float) -> str:
    """1e-6, 4e-15: a small number as its power of ten."""
    mantissa, exponent = f"{float(x):.0e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def _n(n) -> str:
    """256, 4,096, 10^6: sizes as the text writes them."""
    n = int(n)
    e = round(math.log10(n)) if n > 0 else 0
    return f"10^{e}" if n == 10**e and e >= 6 else f"{n:,}"


def _count(x) -> str:
    """10^8, 2 x 10^7, 30,000: collision counts as the text writes them."""
    x = float(x)
    if x < 1e6:
        return f"{x:,.0f}"
    e = math.floor(math.log10(x))
    m = x / 10**e
    return f"10^{e}" if round(m, 2) == 1 else f"{m:.2g} x 10^{e}"


def _closest(rows, key, target):
    return min(rows, key=lambda r: abs(float(r[key]) - target))


def engine_lines(rows, paper_fraction: float = 0.72) -> list[str]:
    """Throughput table (N against area fraction) and the size, brute-force and queue ratios."""
    tp = [r for r in rows if r.get("table") == "throughput"]
    fractions = sorted({round(float(r["area_fraction"]), 2) for r in tp})
    sizes = sorted({int(r["N"]) for r in tp})
    rate = "collisions_per_cpu_second"
    rule = f", e = {float(tp[0]['e']):g}" if "e" in tp[0] else ""
    out = ["Engine throughput, million disk-disk collisions per CPU second (walls, tight lattice "
           f"start{rule}; best of {int(tp[0]['repeats'])} runs each, "
           "as the machine is shared):", "",
           "| N | " + " | ".join(f"area fraction {f:g}" for f in fractions) + " |",
           "| --- |" + " --- |" * len(fractions)]
    for n in sizes:
        cells = []
        for f in fractions:
            row = [r for r in tp if int(r["N"]) == n and round(float(r["area_fraction"]), 2) == f]
            cells.append(_millions(row[0][rate]) if row else "")
        out.append(f"| {_n(n)} | " + " | ".join(cells) + " |")
    out.append("")
    dense = [r for r in tp if round(float(r["area_fraction"]), 2)
             == round(_closest(tp, "area_fraction", paper_fraction)["area_fraction"], 2)]
    same = [r for r in rows if r.get("table") == "same_state"]
    # The sizes the same-state rows compare (the paper's N and the largest), if measured.
    pair = [int(r["N"]) for r in same] or [min(int(r["N"]) for r in dense)]
    small = min((r for r in dense if int(r["N"]) in pair), key=lambda r: r["N"],
                default=min(dense, key=lambda r: r["N"]))
    large = max(dense, key=lambda r: r["N"])
    facts = []
    ratio = small[rate] / large[rate]
    text = (f"Per collision N = {_n(large['N'])} is {ratio:.1f} times slower than "
            f"N = {_n(small['N'])} in this table")
    if same:
        big = max(same, key=lambda r: r["N"])  # one run, so collisions / N per disk
        text += (f" and {float(same[0]['slowdown_large_vs_small']):.1f} times at the same "
                 f"dynamical state ({float(big['collisions']) / float(big['N']):.2g} "
                 "collisions per disk from the lattice start for both, rows `same_state`); "
                 "the table compares a cooled small system with a young large one")
    facts.append(text + ".")
    brute = [r for r in rows if r.get("table") == "brute_force" and r.get("speedup")]
    if brute:
        facts.append(f"The engine runs {float(brute[0]['speedup']):,.0f} times as fast as the "
                     f"brute-force reference engine (N = {_n(brute[0]['N'])}).")
    queue = [r for r in rows if r.get("table") == "queue"]
    ratio_keys = [k for k in (queue[0] if queue else {}) if k.startswith("relative_to_")]
    if queue and ratio_keys:
        base = ratio_keys[0].removeprefix("relative_to_")
        others = [r for r in queue if r["queue"] != base and r.get(ratio_keys[0]) not in ("", None)]
        if others:
            parts = ", ".join(f"{float(r[ratio_keys[0]]):.2f} (N = {_n(r['N'])})"
                              for r in sorted(others, key=lambda r: r["N"]))
            facts.append(f"Event queues on identical runs: the {others[0]['queue']} runs at "
                         f"{parts} times the rate of the {base}.")
    return out + [" ".join(facts)]


def stress_line(summary: dict) -> str:
    """One stress run: size, cost, and whether every check held."""
    checks = all(bool(summary.get(k, False)) for k in ("no_overlap", "inside_walls",
                                                       "log_E_consistent"))
    return (f"{_count(summary['collisions'])} collisions at N = {_n(summary['n_disks'])} "
            f"(area fraction {float(summary['area_fraction']):.2f}) took "
            f"{float(summary['run_cpu_s']):.3g} CPU s "
            f"({_millions(float(summary['collisions_per_cpu_s']))} million per CPU s, peak "
            f"memory {float(summary['peak_rss_mb']):.0f} MB of a {float(summary['budget_mb']):.0f} MB "
            f"budget): {'no overlap, no disk through a wall, ' if checks else 'CHECKS FAILED, '}"
            f"log E equal to the re-summed energy within "
            f"{_power(summary['max_abs_log_E_difference'])}.")


def accuracy_line(row: dict) -> str:
    """Per reading: how long trajectories follow a long-double re-run, and what survives chaos."""
    agree = row.get("eps_second_half_agree") and row.get("rate_second_half_agree")
    return (f"{row['reading']} box (phi = {float(row['phi']):g}): trajectories agree with a "
            f"{row['reference_dtype']} re-run to {_power(row['threshold'])} for "
            f"{float(row['horizon_median']):,.0f} collisions (median of {int(row['seeds'])} runs; "
            f"{float(row['horizon_min']):,.0f}-{float(row['horizon_max']):,.0f}), after which "
            f"chaos (Lyapunov rate {float(row['lyapunov']):.2g} per collision) takes over; eps "
            f"and the collision rate of the diverged second half "
            f"{'agree' if agree else 'do NOT agree'} within error bars.")


def estimator_line(rows, paper_length: int, paper_runs: int) -> list[str]:
    """The paper's protocol: its CPU cost and the error bars it buys, per reading."""
    out = []
    for r in rows:
        if int(r["length"]) != paper_length or int(r["runs"]) != paper_runs:
            continue
        out.append(f"{r['reading']} box: {paper_runs} runs of {paper_length:,} collisions "
                   f"cost {float(r['cpu_s']):.2g} CPU s and pin eps to "
                   f"{float(r['eps_err']) / float(r['eps']):.0%}, the spectral slope to "
                   f"+-{float(r['slope_err']):.2f} and the excess kurtosis to "
                   f"+-{float(r['kurtosis_err']):.2f}.")
    return out


def neighbour_lines(rows) -> list[str]:
    """Old code against new by state (rows of neighbour_search.csv)."""
    if not rows:
        return []
    out = [f"Old code ({rows[0]['baseline']}) against new, by state (neighbour_search.csv; "
           f"best of {int(rows[0]['rounds'])} alternating rounds, M collisions per CPU second):", ""]
    for r in rows:
        out.append(f"- N = {_n(r['N'])}, area fraction {r['area_fraction']}, {r['state']}: "
                   f"{r['new_neighbour_search']}, {_millions(r['old_best'])} -> "
                   f"{_millions(r['new_best'])} ({float(r['ratio_best']):.2f}x; medians "
                   f"{float(r['ratio_median']):.2f}x)")
    return out + [""]


def summary_markdown(engine, accuracy, estimators, stress, paper_length: int,
                     paper_runs: int, machine: str = "", neighbours=()) -> str:
    """The whole summary page. engine, accuracy, estimators: rows of engine.csv,
    accuracy.csv, estimators.csv; stress: {kind: the one row of stress_<kind>_summary.csv};
    neighbours: rows of neighbour_search.csv."""
    out = ["# Benchmarks: how fast, how accurate", "",
           "Generated by the `bench_summary` rule from the CSVs in this folder "
           "(`snakemake --cores 1 benchmarks`); do not edit."]
    if machine:
        out.append(f"Machine: {machine}.")
    out += [""] + engine_lines(engine) + [""]
    out += neighbour_lines(list(neighbours))
    out += ["Stress runs:", ""] + [f"- {kind}: {stress_line(s)}" for kind, s in stress.items()]
    out += ["", "Accuracy against an extended-precision re-run:", ""]
    out += [f"- {accuracy_line(r)}" for r in accuracy]
    out += ["", "Run time against error (the paper's protocol):", ""]
    out += [f"- {line}" for line in estimator_line(estimators, paper_length, paper_runs)]
    return "\n".join(out) + "\n"
