#!/usr/bin/python3
"""Small figures keep their plot (issue 23, item 2), checked from the PNGs
and summary.json:

  1. Plot share at 85x60 mm, 8 pt, 300 dpi (bench/scenes/column_share.ini):
     tasks 2, 3 and 8 keep at least 50% of the figure's area and 55% of
     its height for the plot, with no warning.
  2. The short title: at 85 mm task 3's inputs leave out g and h = 0 at
     their defaults, on one line ("X = 1000 m, Y = 300 m, u = 150 m/s");
     g written in the scene stays; at 200 mm every input is shown. The
     subtitle's box holds ink.
  3. Axes end past the data where the next tick would leave much empty:
     task 3's x axis (landing at 2020 m) ends between 2020 and 2200 m, not
     at 2500 m, and its last tick label is inside the image. An axis whose
     next tick is near keeps it (task 2: 0..12 m for 11.15 m).
  4. Sizes where the tick choice flips with the width (task 2, 80x94 mm,
     8.5 pt, 200 dpi): the grid settles, every tick label is drawn, no
     warning.
  5. A legend with no place anywhere (task 5's eight entries at 60x45 mm,
     7 pt) is given up alone: the title, the inputs and both axis labels
     stay, and the warning names only the legend.

KEEP=1 keeps the folder.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image

import testlib  # noqa: F401 (apogee's MALLOC_PERTURB_, tests/testlib.py)

APOGEE = os.environ["APOGEE"]
HERE = os.path.dirname(os.path.abspath(__file__))
failures = 0


def check(ok, what):
    global failures
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures += 1


def render(tmp, name, text):
    path = os.path.join(tmp, name + ".ini")
    with open(path, "w") as f:
        f.write(text)
    r = subprocess.run([APOGEE, "--force", "-o", os.path.join(tmp, "out"), path],
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("apogee failed on %s: %s" % (name, r.stderr))
    folder = os.path.join(tmp, "out", name)
    items = json.load(open(os.path.join(folder, "summary.json")))["items"]
    return folder, {it["name"]: it for it in items}


def texts(item, role):
    return [t for t in item["texts"] if t["role"] == role]


def inked(folder, item, box):
    img = np.asarray(Image.open(os.path.join(folder, item["name"] + ".png")).convert("L"))
    l, t, r, b = box
    return (img[t:b, l:r] < 128).sum() > 10


def share(item):
    W, H = item["size_px"]
    l, t, r, b = item["panels"][0]["plot_px"]
    return (r - l) * (b - t) / (W * H), (b - t) / H


def scene(width, height, dpi, pt, body):
    return ("[scene]\nwidth = %s\nheight = %s\ndpi = %d\nfont_size = %s\n\n%s"
            % (width, height, dpi, pt, body))


def main():
    tmp = tempfile.mkdtemp(prefix="apogee-column-fit-")
    # 1. Plot share.
    shutil.copy(os.path.join(HERE, "..", "bench", "scenes", "column_share.ini"), tmp)
    r = subprocess.run([APOGEE, "--force", "-o", os.path.join(tmp, "out"),
                        os.path.join(tmp, "column_share.ini")], capture_output=True, text=True)
    check(r.returncode == 0, "column_share.ini renders")
    folder = os.path.join(tmp, "out", "column_share")
    items = {it["name"]: it for it in
             json.load(open(os.path.join(folder, "summary.json")))["items"]}
    for name in ("task2", "task3", "task8"):
        a, h = share(items[name])
        check(a >= 0.50 and h >= 0.55 and not items[name].get("warnings"),
              "%s at 85x60 mm, 8 pt: plot %.1f%% of the area, %.1f%% of the height, %d warnings"
              % (name, 100 * a, 100 * h, len(items[name].get("warnings", []))))

    # 2. The short title.
    body = ("[figure plain]\ntask = target\n\n"
            "[figure with_g]\ntask = target\ng = 9.81\n\n")
    folder, it = render(tmp, "narrow", scene("85mm", "60mm", 300, 8, body))
    sub = texts(it["plain"], "subtitle")
    check(len(sub) == 1 and sub[0]["text"] == "X = 1000 m, Y = 300 m, u = 150 m/s",
          "85 mm: the inputs leave out g and h = 0, on one line: %s"
          % [s["text"] for s in sub])
    check(all(inked(folder, it["plain"], s["box"]) for s in sub), "85 mm: the inputs are inked")
    sub_g = " ".join(s["text"] for s in texts(it["with_g"], "subtitle"))
    check("g = 9.81" in sub_g, "85 mm: g written in the scene stays: %r" % sub_g)
    params = it["plain"]["params"]
    check(params.get("g") == 9.81 and params.get("h") == 0,
          "summary.json keeps g and h: %r" % params)
    folder, wide = render(tmp, "wide", scene("200mm", "120mm", 150, 8, "[figure plain]\ntask = target\n"))
    head = " ".join(t["text"] for t in texts(wide["plain"], "title") + texts(wide["plain"], "subtitle"))
    check("g = 9.81" in head and "h = 0 m" in head, "200 mm: every input is shown: %r" % head)

    # 3. Axis ends.
    t3 = items["task3"]
    x0, x1 = t3["panels"][0]["x"]
    check(2020 <= x1 <= 2200, "task 3: the x axis ends at %.0f m, past the landing at 2020 m" % x1)
    W, H = t3["size_px"]
    ticks = [t for t in texts(t3, "tick") if t["box"][1] > t3["panels"][0]["plot_px"][3]]
    check(ticks and ticks[-1]["text"] == "2000" and ticks[-1]["box"][2] <= W - 2,
          "task 3: the last x tick label is 2000, inside the image: %s"
          % (ticks[-1] if ticks else None))
    x0, x1 = items["task2"]["panels"][0]["x"]
    check(x1 == 12, "task 2: the x axis keeps its tick at 12 m (range 11.15 m): %g" % x1)

    # 4. The grid settles.
    folder, it = render(tmp, "flip", "[figure f]\ntask = 2\nwidth = 80.2mm\nheight = 94.4mm\n"
                        "dpi = 200\nfont_size = 8.5\nlegend = top-left\n")
    f = it["f"]
    xt = [t["text"] for t in texts(f, "tick") if t["box"][1] > f["panels"][0]["plot_px"][3]]
    check(not f.get("warnings"), "80x94 mm, 8.5 pt: no warning: %s" % f.get("warnings"))
    check(len(xt) >= 3, "80x94 mm, 8.5 pt: x tick labels %s" % xt)

    # 5. The legend alone.
    folder, it = render(tmp, "tiny", scene("60mm", "45mm", 300, 7, "[figure f]\ntask = envelope\n"))
    f = it["f"]
    warns = f.get("warnings", [])
    check(len(warns) == 1 and "left out the legend;" in warns[0],
          "60x45 mm, 7 pt, task 5: only the legend is left out: %s" % warns)
    check(texts(f, "title") and texts(f, "subtitle") and len(texts(f, "axis_label")) == 2,
          "60x45 mm, 7 pt, task 5: the title, its inputs and both axis labels stay")

    if os.environ.get("KEEP"):
        print("kept", tmp)
    else:
        shutil.rmtree(tmp)
    print("%d failed" % failures)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
