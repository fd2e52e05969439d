"""The HTML report (`snakemake --report`) of the reduced pipeline, opened in a real browser
(headless Chromium, driven by Playwright): the landing page tells what was found, with the
verdict counts of claims.csv, and the claims table, every figure and every movie are in it. Read from the
rendered page, not the HTML source. Needs /usr/bin/chromium (Debian's package chromium;
.ci/run installs it)."""

import shutil
from pathlib import Path

import pytest

from conftest import run_snakemake
from edmd.pipeline.claims import INCONCLUSIVE, NOT_REPRODUCED, REPRODUCED
from edmd.pipeline.files import read_table

pytestmark = pytest.mark.pipeline
CHROMIUM = "/usr/bin/chromium"
# Chromium as root in a container, on a machine without network: no sandbox, no background
# connections.
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]
FIGURES = ["fig1_box", "fig2_energy", "fig3_scaled_energy", "fig4_spectrum", "fig5_pdf",
           "fig6_displacement", "fig7_billiard", "figS1_lorentzian", "figS2_rotation"]


@pytest.fixture(scope="module")
def page(ci_results):
    from playwright.sync_api import sync_playwright

    assert shutil.which(CHROMIUM), f"{CHROMIUM} missing: apt-get install chromium"
    report = ci_results / "report.html"
    result = run_snakemake(ci_results, "--report", str(report), "all", "movies")
    assert result.returncode == 0, result.stderr[-3000:]
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        page = browser.new_page()
        page.goto(report.as_uri())
        page.wait_for_selector("text=What was found")
        yield page
        browser.close()


def show(page, category):
    """The report as opened, then one category of its results (the menu lists them)."""
    page.goto(page.url.split("#")[0])
    page.get_by_text(category, exact=True).first.click()


def test_the_report_opens_on_what_was_found(page, ci_results):
    text = page.inner_text("body")
    assert "Taguchi & Takayasu (1995), reproduced" in text
    own = [r for r in read_table(ci_results / "results/tables/claims.csv")
           if r["scenes"].split(", ")[0] in ("paper_tight", "paper_literal")]
    counts = ", ".join(f"{sum(r['verdict'] == v for r in own)} {v}"
                       for v in (REPRODUCED, NOT_REPRODUCED, INCONCLUSIVE))
    assert f"Of the {len(own)} checks of the paper's claims on its own protocol: {counts}" in text
    assert "Reproduced" in text and "Where to look" in text


def test_the_claims_table_and_every_figure_are_in_the_report(page, tmp_path):
    show(page, "Claims")
    page.wait_for_selector("text=claims.csv")
    show(page, "Figures")
    page.wait_for_selector(f"text={FIGURES[-1]}")
    text = page.inner_text("body")
    missing = [name for name in FIGURES if name not in text]
    assert not missing, missing
    page.screenshot(path=str(tmp_path / "figures.png"))
    assert Path(tmp_path / "figures.png").stat().st_size > 10_000


def test_every_movie_plays_in_the_report(page, ci_results):
    scenes = sorted(p.stem for p in (ci_results / "results/movies").glob("*.mp4"))
    assert len(scenes) == 6  # paper scene, control and a rotating scene of both readings
    show(page, "Movies")
    page.wait_for_selector(f"text={scenes[-1]}")
    text = page.inner_text("body")
    assert all(scene in text for scene in scenes), text[:2000]
    # The eye beside a movie shows its page in place: a video element with the MP4 in it.
    page.locator("tr", has_text=scenes[0]).first.locator("a[iconname=eye]").click()
    frame = page.wait_for_selector("iframe")
    video = frame.content_frame().wait_for_selector("video")
    assert video.evaluate("v => v.querySelector('source').src.startsWith('data:video/mp4')")
