#!/usr/bin/env bash
# The LaTeX example (docs/latex): its figures render as PDF, pdflatex
# builds the two-column article from them, the figures go in at their
# natural size (85 mm: 241.848 TeX points), and their text is text in the
# article (pdftotext finds it) set in embedded DejaVu Sans subsets.
# Skips (77) when pdflatex is missing: Debian texlive-latex-base, which
# tools/install-deps.sh installs.
set -euo pipefail
root="${SOURCE_ROOT:?}"
if ! command -v pdflatex >/dev/null; then
    echo "SKIP: pdflatex is not installed (apt-get install texlive-latex-base)"
    exit 77
fi
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
fail=0
check() { # description, then a command that must succeed
    local what="$1"; shift
    if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fail=1; fi
}

APOGEE="${APOGEE:?}" "$root/docs/latex/build.sh" "$out" >/dev/null
pdf="$out/paper.pdf"
check "paper.pdf is built" test -s "$pdf"
check "both figures are PDFs of their scene" test -s "$out/figures/trajectory.pdf" -a -s "$out/figures/drag.pdf"
log="$out/paper.log"
# pdfTeX logs each included PDF with its size in TeX points (72.27 per in).
for name in trajectory drag; do
    size=$(grep -o "<figures//$name.pdf, id=[0-9]*, [0-9.]*pt" "$log" | grep -o '[0-9.]*pt$' | tr -d pt)
    check "$name.pdf goes in at 85 mm (241.848 TeX pt), found '$size'" \
        awk -v s="$size" 'BEGIN { exit !(s != "" && s > 241.748 && s < 241.948) }'
done
text="$(pdftotext "$pdf" - | tr -s ' \n' ' ')"
for s in "Exact trajectory and apogee" "Horizontal distance x (m)" "Apogee (5.069, 3.282) m" \
         "Range R = 11.15 m (T = 1.5 s)" "Quadratic drag against no drag" "With drag"; do
    check "the article's text holds '$s'" grep -qF -- "$s" <<<"$text"
done
fonts="$(pdffonts "$pdf")"
check "DejaVu Sans is embedded as subsets" \
    awk '/DejaVuSans/ { n++; if ($(NF-4) != "yes" || $(NF-3) != "yes") bad = 1 }
         END { exit !(n > 0 && !bad) }' <<<"$fonts"
check "the article is one page" grep -q '^Pages: *1$' <<<"$(pdfinfo "$pdf")"
# The figures go in at their natural size, so their PDFs' text is the
# article's: 8 pt, never smaller. pdftotext's word box is the font's
# ascent to descent, 1.164 em for DejaVu Sans: 9.31 pt at 8 pt. No word
# lower than that (2% for rounding), and the most common height that one
# (ticks, legend, annotations at 8 pt; labels 8.8, the title 10.4).
for name in trajectory drag; do
    # A y axis label (8.8 pt: 10.24 pt thick) reads upwards: its words
    # share their x extent, and their width is the text's height.
    heights="$(pdftotext -bbox "$out/figures/$name.pdf" - |
        sed -n 's/.*xMin="\([0-9.]*\)" yMin="\([0-9.]*\)" xMax="\([0-9.]*\)" yMax="\([0-9.]*\)".*/\1 \2 \3 \4/p' |
        awk '{ x0[NR] = $1; y0[NR] = $2; x1[NR] = $3; y1[NR] = $4; k = $1 " " $3; n[k]++ }
             END { for (i = 1; i <= NR; i++)
                       printf "%.2f\n", (n[x0[i] " " x1[i]] > 1 && x1[i] - x0[i] > 10.0 &&
                                          x1[i] - x0[i] < 10.5 ? x1[i] - x0[i] : y1[i] - y0[i]) }')"
    check "$name.pdf: no text under 8 pt (word heights from $(sort -n <<<"$heights" | head -1) pt)" \
        awk '$1 < 9.31 * 0.98 { bad = 1 } END { exit bad }' <<<"$heights"
    common=$(sort <<<"$heights" | uniq -c | sort -rn | awk 'NR == 1 { print $2 }')
    check "$name.pdf: the most common text is 8 pt (word height $common pt, 9.31 expected)" \
        awk -v h="$common" 'BEGIN { exit !(h > 9.31 * 0.99 && h < 9.31 * 1.01) }'
done
exit $fail
