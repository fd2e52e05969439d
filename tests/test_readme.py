"""The README's promises about files: every path it names under results/ is made by the
workflow (an output, log or benchmark file of some job of its targets), so the names a user
reads cannot drift from the files the pipeline writes. And the repository speaks of itself
only: its links resolve inside it, and no file points outside it or to an issue number."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
# Every target the README's table names (the report is written by `snakemake --report`,
# not by a rule, and is not among them).
TARGETS = ["all", "notebooks", "paper", "benchmarks", "sweeps", "movies"]


def expand_braces(pattern: str) -> list[str]:
    """Shell brace expansion: a{1..3}b -> a1b a2b a3b, a{x,y}b -> axb ayb."""
    match = re.search(r"\{([^{}]*)\}", pattern)
    if not match:
        return [pattern]
    body = match.group(1)
    if re.fullmatch(r"-?\d+\.\.-?\d+", body):
        lo, hi = map(int, body.split(".."))
        options = [str(k) for k in range(lo, hi + 1)]
    else:
        options = body.split(",")
    head, tail = pattern[: match.start()], pattern[match.end():]
    return [p for option in options for p in expand_braces(head + option + tail)]


def to_regex(pattern: str) -> re.Pattern:
    """A README path as a regex: * and <placeholder> stand for one path component's text; a
    trailing / (a folder) for anything inside it."""
    parts = re.split(r"(\*|<[^<>/]+>)", pattern)
    body = "".join("[^/]*" if p == "*" else "[^/]+" if p.startswith("<") else re.escape(p)
                   for p in parts)
    return re.compile(body + (".+" if pattern.endswith("/") else ""))


def readme_paths() -> list[str]:
    """Backticked paths under results/, each brace pattern expanded."""
    tokens = re.findall(r"`(results/[^`\s]*)`", README)
    return sorted({p for token in tokens for p in expand_braces(token)})


def pipeline_table_outputs() -> list[str]:
    """The backticked paths of the output column of "What the pipeline makes"."""
    table = README.split("## What the pipeline makes", 1)[1].split("\n\n", 2)[1]
    rows = [line for line in table.splitlines() if line.startswith("|")][2:]
    return [token for row in rows for token in re.findall(r"`([^`]+)`", row.split("|")[3])]


@pytest.fixture(scope="module")
def made_files() -> set[str]:
    result = subprocess.run(
        [sys.executable, "-m", "snakemake", *TARGETS, "-n", "--forceall", "--configfile",
         "config/ci.yaml"], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
    files = set()
    for line in result.stdout.splitlines():
        key, _, value = line.strip().partition(": ")
        if key in ("output", "log", "benchmark"):
            files.update(p.strip() for p in value.split(","))
    return files


def test_brace_expansion_and_patterns():
    assert expand_braces("f{1..3}.{a,b}") == ["f1.a", "f1.b", "f2.a", "f2.b", "f3.a", "f3.b"]
    assert to_regex("results/<scene>/*.npz").fullmatch("results/x_y/energy.npz")
    assert not to_regex("results/<scene>/*.npz").fullmatch("results/x/y/energy.npz")
    assert to_regex("results/logs/").fullmatch("results/logs/a/b.log")


def test_the_readme_names_results_paths():
    paths = readme_paths()
    assert "results/paper/ms.pdf" in paths and "results/tables/claims.csv" in paths
    assert "results/figures/fig7_*.png" in paths


def test_every_output_in_the_pipeline_table_lives_under_results():
    outputs = pipeline_table_outputs()
    assert outputs, "no outputs found in the README's pipeline table"
    paths = [t for t in outputs if "/" in t]  # bare names (figS1_lorentzian) qualify a path
    assert paths and all(t.startswith("results/") for t in paths), paths


def test_every_results_path_in_the_readme_is_made_by_the_workflow(made_files):
    missing = []
    for path in readme_paths():
        regex = to_regex(path)
        if any(regex.fullmatch(f) for f in made_files):
            continue
        # A file inside a directory() output (the seed files of a batch): the folder is made.
        folder = path.rsplit("/", 1)[0]
        if "/" in folder and any(to_regex(folder).fullmatch(f) for f in made_files):
            continue
        missing.append(path)
    assert not missing, f"README.md names paths no rule makes: {missing}"


# ------------------------------------------------------ the repository speaks of itself only
SKIP = {".git", ".venv", ".venv-ci", "results", ".snakemake", ".pytest_cache", ".hypothesis",
        "__pycache__"}
TEXT = {".py", ".smk", ".md", ".yaml", ".yml", ".tex", ".rst", ".ipynb", ".sh", ".toml",
        ".txt", ".cfg", ""}


def repository_files():
    for path in sorted(ROOT.rglob("*")):
        parts = set(path.relative_to(ROOT).parts)
        if path.is_file() and not parts & SKIP and not any(p.endswith(".egg-info")
                                                           for p in parts):
            if path.suffix in TEXT:
                yield path


def test_markdown_links_point_to_files_in_the_repository():
    for doc in [ROOT / "README.md", ROOT / "config/README.md", *sorted(ROOT.glob("docs/*.md"))]:
        for target in re.findall(r"\]\(([^)#\s]+)", doc.read_text()):
            if "://" in target:
                continue
            resolved = (doc.parent / target).resolve()
            assert resolved.is_relative_to(ROOT) and resolved.exists(), f"{doc.name}: {target}"


def test_no_file_refers_outside_the_repository_or_to_issue_numbers():
    # The model description is docs/model.md; a reader of a clone cannot open an issue.
    outside = re.compile(r"\.\./shared|(?<!docs/)(?<![\w/])MODEL\.md|\b[Ii]ssues? #?\d")
    hits = []
    for path in repository_files():
        if path == Path(__file__).resolve():
            continue
        for k, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            if outside.search(line):
                hits.append(f"{path.relative_to(ROOT)}:{k}: {line.strip()}")
    assert not hits, "\n".join(hits)
