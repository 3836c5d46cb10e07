#!/usr/bin/env bash
# Re-render the README's figures into docs/figures/ with the current build:
# each task's shipped figure, the 85 mm column versions (scenes/column.ini),
# the same three drawn by matplotlib (bench/mpl_column.py, for the
# comparison in the README), four frames of the task 8 animation and of the
# lesson's baseball (scenes/lesson.ini) with its figure, task
# 10's Paris gun, the globe of four frames of task 11's Atlantic flight, the
# sweeps of scenes/sweeps.ini, and the first page of the LaTeX example.
#
#   tools/docs-figures.sh        # after the README quick start
#
# Needs /usr/bin/python3 with matplotlib, numpy and PIL (bench/install-deps.sh
# installs them).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
APOGEE=${APOGEE:-build/apogee}
PY=/usr/bin/python3
TMP=$(mktemp -d /tmp/apogee-docs.XXXXXX)
trap 'rm -rf "$TMP"' EXIT

"$APOGEE" -q -o "$TMP" scenes/*.ini
names=(trajectory trajectory target maxrange envelope arclength rangetime bounce drag
       atmosphere planet)
for t in "${!names[@]}"; do
    t=$((t + 1))
    cp "$TMP/task$t/${names[t-1]}.png" "docs/figures/task$t.png"
done
cp "$TMP/task10/paris-gun.png" docs/figures/task10_paris_gun.png
cp "$TMP/task11/orbit.png" docs/figures/task11_orbit.png
cp "$TMP/sweeps/angles.png" docs/figures/sweep_angles.png
cp "$TMP/sweeps/fan.png" docs/figures/sweep_fan.png
cp "$TMP/sweeps/masses.png" docs/figures/sweep_masses.png
cp "$TMP/sweeps/planets-panels.png" docs/figures/sweep_planets.png
for t in 2 5 9; do
    cp "$TMP/column/task$t.png" "docs/figures/column_task$t.png"
done
"$PY" bench/mpl_column.py "$TMP/mpl"
for t in 2 5 9; do
    cp "$TMP/mpl/task$t.png" "docs/figures/mpl_column_task$t.png"
done
# Four frames of an animation (folder $1), two by two at half size, into $2.
four_frames() {
    "$PY" - "$1" "$2" <<'PY'
import sys, glob
from PIL import Image
frames = sorted(glob.glob(sys.argv[1] + "/frame_*.png"))
pick = [frames[round(i * (len(frames) - 1) / 3)] for i in range(4)]
ims = [Image.open(f).convert("RGB") for f in pick]
w, h = ims[0].size[0] // 2, ims[0].size[1] // 2
out = Image.new("RGB", (2 * w + 8, 2 * h + 8), (128, 128, 128))
for i, im in enumerate(ims):
    out.paste(im.resize((w, h), Image.LANCZOS), ((i % 2) * (w + 8), (i // 2) * (h + 8)))
out.save(sys.argv[2], optimize=True)
PY
}
four_frames "$TMP/task8/bouncing" docs/figures/task8_frames.png
# The lesson: the baseball figure and four frames of its video.
cp "$TMP/lesson/baseball.png" docs/figures/lesson_baseball.png
four_frames "$TMP/lesson/baseball-flight" docs/figures/lesson_frames.png
# A sweep and its greyscale print (luminance), side by side.
"$PY" - "$TMP/sweeps" docs/figures/sweep_greyscale.png <<'PY'
import sys
from PIL import Image
src = sys.argv[1] + "/angles.png"
a = Image.open(src).convert("RGB")
a = a.resize((a.width // 2, a.height // 2), Image.LANCZOS)
g = a.convert("L").convert("RGB")
out = Image.new("RGB", (a.width * 2 + 8, a.height), "white")
out.paste(a, (0, 0))
out.paste(g, (a.width + 8, 0))
out.save(sys.argv[2], optimize=True)
PY
# Arrows and energy: task 2 with every arrow and task 8's energy panel.
cat > "$TMP/energy.ini" <<'INI'
[figure energy]
task = 8
energy = on
width = 1200
height = 600

[figure arrows]
task = 2
vectors = velocity, components, acceleration
vector_labels = on
width = 1200
height = 600
INI
"$APOGEE" -q -o "$TMP" "$TMP/energy.ini"
"$PY" - "$TMP/energy" docs/figures/lesson_energy.png <<'PY'
import sys
from PIL import Image
a, b = (Image.open(sys.argv[1] + "/" + n + ".png") for n in ("arrows", "energy"))
out = Image.new("RGB", (a.width, a.height + b.height), "white")
out.paste(a, (0, 0))
out.paste(b, (0, a.height))
out.save(sys.argv[2], optimize=True)
PY
# The globe panel of four frames of task 11's flight across the Atlantic.
"$PY" - "$TMP/task11" docs/figures/task11_frames.png <<'PY'
import sys, glob, json
from PIL import Image
d = json.load(open(sys.argv[1] + "/summary.json"))
item = [i for i in d["items"] if i["name"] == "atlantic"][0]
x0, y0, x1, y1 = item["panels"][0]["plot_px"]
frames = sorted(glob.glob(sys.argv[1] + "/atlantic/frame_*.png"))
pick = [frames[round(i * (len(frames) - 1) / 3)] for i in range(4)]
m = 6
ims = [Image.open(f).convert("RGB").crop((x0 - m, y0 - m, x1 + m, y1 + m)) for f in pick]
w, h = ims[0].size
out = Image.new("RGB", (4 * w + 24, h), (128, 128, 128))
for i, im in enumerate(ims):
    out.paste(im, (i * (w + 8), 0))
out.save(sys.argv[2], optimize=True)
PY
# The first page of the LaTeX example (docs/latex), when pdflatex is there.
if command -v pdflatex >/dev/null; then
    APOGEE="$APOGEE" docs/latex/build.sh "$TMP/latex" >/dev/null
    pdftoppm -r 90 -png -f 1 -singlefile "$TMP/latex/paper.pdf" docs/figures/latex_page
else
    echo "docs-figures: pdflatex missing (texlive-latex-base): docs/figures/latex_page.png kept" >&2
fi
echo "docs-figures: docs/figures/ updated"
