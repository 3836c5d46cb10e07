#!/usr/bin/python3
"""Plot share at 85x60 mm, 8 pt: apogee against matplotlib (issue 23).

Renders bench/scenes/column_share.ini with apogee and the same five tasks
(2, 3, 5, 8, 9) with bench/mpl_column.py at 60 mm, and measures for each
the share of the figure that is plot (the data rectangles, all panels) and,
for one-panel figures, the share of its height: apogee's from
summary.json's plot_px, matplotlib's from ax.get_position() after the
constrained layout has run. Prints a Markdown table and writes each pair
side by side as OUTDIR/column_TASK.png (apogee left).

usage: /usr/bin/python3 bench/column_share.py APOGEE OUTDIR
"""
import json
import os
import subprocess
import sys

import matplotlib
matplotlib.use("Agg")
from PIL import Image  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import mpl_column as M  # noqa: E402

TASKS = ["task2", "task3", "task5", "task8", "task9"]


def apogee_shares(apogee, out):
    scene = os.path.join(HERE, "scenes", "column_share.ini")
    run = subprocess.run([apogee, "--force", "-o", out, scene], capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(run.stderr)
    items = json.load(open(os.path.join(out, "column_share", "summary.json")))["items"]
    res = {}
    for it in items:
        W, H = it["size_px"]
        boxes = [p["plot_px"] for p in it["panels"]]
        area = sum((r - l) * (b - t) for l, t, r, b in boxes) / (W * H)
        height = (boxes[0][3] - boxes[0][1]) / H if len(boxes) == 1 else None
        res[it["name"]] = (area, height, len(boxes), len(it.get("warnings", [])))
    return res


def mpl_shares(out):
    M.HEIGHT = 60
    res = {}
    for name in TASKS:
        fig = getattr(M, name)()
        fig.savefig(os.path.join(out, name + ".png"))   # runs the layout
        axes = [a for a in fig.axes if a.get_visible()]
        pos = [a.get_position() for a in axes]
        area = sum(p.width * p.height for p in pos)
        height = pos[0].height if len(pos) == 1 else None
        res[name] = (area, height, len(pos))
        M.plt.close(fig)
    return res


def side_by_side(left, right, path):
    a, b = Image.open(left).convert("RGB"), Image.open(right).convert("RGB")
    gap = 24
    sheet = Image.new("RGB", (a.width + gap + b.width, max(a.height, b.height)), (255, 255, 255))
    sheet.paste(a, (0, 0))
    sheet.paste(b, (a.width + gap, 0))
    sheet.save(path)


def pct(v):
    return "-" if v is None else "%.0f%%" % (100 * v)


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: column_share.py APOGEE OUTDIR")
    apogee, out = sys.argv[1], sys.argv[2]
    os.makedirs(os.path.join(out, "mpl"), exist_ok=True)
    ap = apogee_shares(apogee, out)
    mp = mpl_shares(os.path.join(out, "mpl"))
    print("| task | apogee: plot area | apogee: plot height | apogee warnings "
          "| matplotlib: plot area | matplotlib: plot height |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for name in TASKS:
        a, m = ap[name], mp[name]
        print("| %s | %s | %s | %d | %s | %s |" % (name, pct(a[0]), pct(a[1]), a[3],
                                                   pct(m[0]), pct(m[1])))
        side_by_side(os.path.join(out, "column_share", name + ".png"),
                     os.path.join(out, "mpl", name + ".png"),
                     os.path.join(out, "column_%s.png" % name))


if __name__ == "__main__":
    main()
