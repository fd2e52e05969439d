#!/usr/bin/env bash
# Build the reproduction manuscript on the reduced config: installs LaTeX from Debian if
# latexmk is missing, runs the `paper` target and checks the PDF. Called from .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."
SNAKEMAKE="${SNAKEMAKE:-.venv/bin/snakemake}"
if ! command -v latexmk > /dev/null; then
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends \
        texlive-latex-recommended texlive-latex-extra latexmk > /dev/null
fi
# The target goes first: --configfile takes every following word as a config file.
"$SNAKEMAKE" paper --cores 2 --configfile config/ci.yaml
pdf=results/paper/ms.pdf
test -s "$pdf" || { echo "paper: $pdf missing or empty" >&2; exit 1; }
head -c 5 "$pdf" | grep -q '%PDF-' || { echo "paper: $pdf is not a PDF" >&2; exit 1; }
if grep -q 'paper_numbers: no number' results/logs/paper/latexmk.log; then
    echo "paper: a number the manuscript quotes is missing" >&2; exit 1
fi
echo "paper: $pdf built"
