"""Every label from the data: edit the config as the README suggests (the tight paper scene at
e = 0.8, phi = 1.3, over config/ci.yaml), run the pipeline, and no output of the tight
reading names the old values; its elastic control runs at the new phi.

Outputs read: the claims table (csv and md), the titles and legends of every figure (the
figure jobs write them to their logs, edmd.plots.figure_text), the manuscript's numbers file
and the captions of `snakemake --report`.
"""

import html
import json
import re
import shutil
from pathlib import Path

import h5py
import pytest

from conftest import run_snakemake
from edmd.pipeline.files import read_table

pytestmark = pytest.mark.pipeline

ROOT = Path(__file__).resolve().parents[1]
EDIT = "scenes:\n  paper_tight: {tangential_restitution: 0.8, phi: 1.3}\n"
OLD_E = re.compile(r"\be ?= ?0\.5\b")
OLD_PHI = re.compile(r"(phi\$? ?= ?|\\phi=)1\.1\b")


def snakemake(work, *args):
    return run_snakemake(work, *args, "--cores", "2", configs=("config/ci.yaml", "edit.yaml"))


@pytest.fixture(scope="module")
def edited(ci_results, tmp_path_factory):
    """The finished CI pipeline (and the manuscript's numbers) with the tight paper scene
    edited, rebuilt: Snakemake reruns what the edit touches."""
    work = tmp_path_factory.mktemp("edited") / "work"
    shutil.copytree(ci_results, work, symlinks=True)
    (work / "edit.yaml").write_text(EDIT)
    result = snakemake(work, "all", "results/paper/numbers.tex")
    assert result.returncode == 0, result.stderr[-3000:]
    result = snakemake(work, "--report", "report.html")
    assert result.returncode == 0, result.stderr[-3000:]
    return work


def old_values(text):
    return OLD_E.findall(text) + OLD_PHI.findall(text)


def test_the_tight_control_runs_at_the_new_phi(edited):
    with h5py.File(edited / "results/runs/elastic_tight/seed1.h5") as f:
        spec = json.loads(f.attrs["spec"])
    assert spec["phi"] == 1.3 and spec["tangential_restitution"] == 1.0
    with h5py.File(edited / "results/runs/paper_tight/seed1.h5") as f:
        assert json.loads(f.attrs["spec"])["tangential_restitution"] == 0.8


def test_the_claims_of_the_tight_reading_name_the_new_values(edited):
    rows = read_table(edited / "results/tables/claims.csv")
    tight = [r for r in rows if r["reading"] == "tight"]
    assert tight
    for row in tight:
        text = " ".join(row[k] for k in ("claim", "measured", "reference"))
        assert not old_values(text), text
    assert any("e = 0.8" in r["claim"] for r in tight)
    # The other reading was not edited: it still says so.
    assert any("e = 0.5" in r["claim"] for r in rows if r["reading"] == "literal")
    md = (edited / "results/tables/claims.md").read_text()
    for line in md.splitlines():
        if "| tight |" in line:
            assert not old_values(line), line
    assert "| elastic_tight | tight | 1.3 | 1 |" in md


def test_no_figure_title_or_legend_of_the_tight_reading_names_the_old_values(edited):
    lines = [line for log in (edited / "results/logs/figures").glob("*.log")
             for line in log.read_text().splitlines()]
    tight = [line for line in lines if "tight reading" in line]
    assert len(tight) >= 9  # Figs. 2, 3 (1 each), 4 (2), 5 (2), 6 (2), S1 (1)
    for line in tight:
        assert not old_values(line), line
        assert "1.3" in line, line
    assert any("Gaussian fit (e = 0.8)" in line for line in tight)


def test_the_manuscript_numbers_state_each_reading(edited):
    numbers = (edited / "results/paper/numbers.tex").read_text()

    def value(key):
        m = re.search(r"\\csname rn@" + re.escape(key) + r"\\endcsname\{(.*)\}$", numbers, re.M)
        assert m, key
        return m.group(1)

    assert value("text@paper@e") == "$e=0.8$ (tight), $e=0.5$ (literal)"
    assert value("text@paper@phi") == "$\\phi=1.3$ (tight), $\\phi=1.1$ (literal)"
    assert value("text@control@e") == "$e=1$"
    assert value("scene@paper_tight@e") == "\\ensuremath{0.8}"
    assert value("scene@elastic_tight@phi") == "\\ensuremath{1.3}"
    # At phi = 1.3 the tight box is far below the hexatic/solid boundary of hard disks.
    assert "hexatic/solid boundary" not in value("text@tight@phase")
    tex = (ROOT / "paper/ms.tex").read_text()
    assert "hexatic/solid boundary" not in tex and "\\val{scene}{\\PT}{phi}$, near" not in tex


def test_the_report_captions_of_the_tight_reading_name_the_new_values(edited):
    text = html.unescape((edited / "report.html").read_text())
    captions = re.findall(r"tight</strong> reading, [^\\]*?collisions observed", text)
    assert len(captions) >= 10, len(captions)
    for caption in captions:
        assert "phi = 1.3" in caption and not old_values(caption), caption
