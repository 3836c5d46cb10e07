#!/usr/bin/env bash
# Build the example article: render docs/latex/figures.ini into
# OUT/figures/ (PDF and PNG) and run pdflatex on paper.tex in OUT.
#
#   docs/latex/build.sh [OUT]      (default OUT: out/latex)
#
# Needs a built apogee (./build/apogee, or $APOGEE) and pdflatex
# (Debian: texlive-latex-base). Writes OUT/paper.pdf.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:-$root/out/latex}"
apogee="${APOGEE:-$root/build/apogee}"
if ! command -v pdflatex >/dev/null; then
    echo "docs/latex/build.sh: pdflatex is not installed (apt-get install texlive-latex-base)" >&2
    exit 3
fi
mkdir -p "$out"
"$apogee" -q -o "$out" "$here/figures.ini"
cp "$here/paper.tex" "$out/paper.tex"
cd "$out"
# Twice: the second run resolves the figure references.
for pass in 1 2; do
    pdflatex -interaction=nonstopmode -halt-on-error paper.tex >paper.build.log 2>&1 || {
        tail -20 paper.build.log >&2
        exit 1
    }
done
echo "$out/paper.pdf"
