"""edmd.benchmarks.summary: the README's performance numbers come from the benchmark CSVs.

Synthetic rows with the benchmark scripts' columns go through a CSV file and back; every
number of the page is the one in the rows (or a ratio of them), none is typed in the code."""

from edmd.benchmarks.summary import summary_markdown
from edmd.pipeline.files import read_table, write_csv


def engine_rows(rate_small=3.34e6, rate_large=1.12e6):
    rows = []
    for n, rate in ((256, rate_small), (1_000_000, rate_large)):
        rows.append(dict(table="throughput", N=n, area_fraction=0.72, queue="tree",
                         collisions_per_cpu_second=rate, repeats=2))
        rows.append(dict(table="throughput", N=n, area_fraction=0.3876, queue="tree",
                         collisions_per_cpu_second=0.5 * rate, repeats=2))
    rows += [dict(table="queue", N=n, area_fraction=0.72, queue=q,
                  collisions_per_cpu_second=r, relative_to_tree=rel, repeats=2)
             for n, q, r, rel in ((256, "tree", 3e6, 1.0), (256, "heap", 2.7e6, 0.9),
                                  (1_000_000, "tree", 1e6, 1.0),
                                  (1_000_000, "heap", 0.5e6, 0.5))]
    rows += [dict(table="same_state", N=256, collisions=204800, repeats=400,
                  slowdown_large_vs_small=2.6),
             dict(table="same_state", N=1_000_000, collisions=2_000_000, repeats=2,
                  slowdown_large_vs_small=2.6)]
    rows.append(dict(table="brute_force", N=256, speedup=8712.4))
    return rows


ACCURACY = [dict(reading="tight", geometry="tight", phi=1.1, seeds=8, threshold=1e-6,
                 reference_dtype="longdouble", horizon_median=7512.0, horizon_min=6000.0,
                 horizon_max=9000.0, lyapunov=2.4e-3, eps_second_half_agree=True,
                 rate_second_half_agree=True)]
ESTIMATORS = [dict(reading="literal", length=10240, runs=10, cpu_s=0.104, eps=1.0e-3,
                   eps_err=4.0e-5, slope=-2.1, slope_err=0.05, kurtosis=0.4,
                   kurtosis_err=0.1),
              dict(reading="literal", length=5120, runs=10, cpu_s=0.05, eps=1.0e-3,
                   eps_err=9.0e-5, slope=-2.0, slope_err=0.09, kurtosis=0.4,
                   kurtosis_err=0.2)]
STRESS = dict(collisions=1e8, n_disks=256, area_fraction=0.72, run_cpu_s=31.7,
              collisions_per_cpu_s=3.15e6, peak_rss_mb=120.0, budget_mb=1000,
              no_overlap=True, inside_walls=True, log_E_consistent=True,
              max_abs_log_E_difference=4e-15)


def page(tmp_path, engine=None, stress=None):
    tables = {"engine": engine or engine_rows(), "accuracy": ACCURACY,
              "estimators": ESTIMATORS, "stress": [stress or STRESS]}
    rows = {}
    for name, table in tables.items():
        write_csv(tmp_path / f"{name}.csv", table)
        rows[name] = read_table(tmp_path / f"{name}.csv")
    return summary_markdown(rows["engine"], rows["accuracy"], rows["estimators"],
                            {"long": rows["stress"][0]}, paper_length=10240, paper_runs=10)


def test_csv_values_come_back_typed(tmp_path):
    write_csv(tmp_path / "x.csv", [dict(a=1.5, b=True, c="tree")])
    assert read_table(tmp_path / "x.csv") == [dict(a=1.5, b=True, c="tree")]


def test_throughput_table_and_ratios_are_the_rows(tmp_path):
    text = page(tmp_path)
    assert "| 256 | 1.67 | 3.34 |" in text  # area fraction 0.39 column first
    assert "| 10^6 | 0.56 | 1.12 |" in text
    assert "3.0 times slower" in text  # 3.34 / 1.12
    assert "2.6 times at the same dynamical state (2 collisions per disk" in text
    assert "8,712 times as fast" in text
    assert "0.90 (N = 256), 0.50 (N = 10^6) times" in text
    assert "best of 2 runs" in text


def test_other_rows_give_other_numbers(tmp_path):
    text = page(tmp_path, engine=engine_rows(rate_small=5.0e6, rate_large=0.5e6))
    assert "| 256 | 2.50 | 5.00 |" in text and "10.0 times slower" in text


def test_stress_accuracy_and_estimator_lines(tmp_path):
    text = page(tmp_path)
    assert "10^8 collisions at N = 256" in text and "31.7 CPU s" in text
    assert "no overlap, no disk through a wall" in text and "within 4e-15" in text
    assert "to 1e-6 for 7,512 collisions" in text and "2.4e-03" not in text
    assert "Lyapunov rate 0.0024 per collision" in text and "agree within" in text
    assert "10 runs of 10,240 collisions cost 0.1 CPU s and pin eps to 4%" in text
    assert "+-0.05" in text and "5,120" not in text


def test_a_failed_stress_check_is_said(tmp_path):
    text = page(tmp_path, stress={**STRESS, "no_overlap": False})
    assert "CHECKS FAILED" in text
