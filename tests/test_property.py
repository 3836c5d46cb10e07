#!/usr/bin/python3
"""Random figures, checked from their pixels and summary.json (issue 23).

Draws N figures (default 300) from a seeded generator. They cover every
task, widths of 55 to 180 mm at 150 to 600 dpi and 480 to 3000 px,
heights at an aspect of 0.45 to 1.2, text of 6 to 14 pt, every legend
value, sweeps of one and two keys (overlay and panels), and long, Greek,
Cyrillic and Japanese titles. apogee renders them with csv = on. Each figure is then
checked:

  inside    every text box lies in the image, 2 px clear of the edge;
  overlap   no two text boxes overlap;
  ink       every text box holds ink;
  size      every text has its role's size, never shrunk: its ink box is
            that of the same text set by FreeType (PIL, the same font file)
            at the role's size (font_px times 1.3 for the title, 1.1 for
            axis labels, panel titles and the Results heading, else 1),
            within 8% and 2 px, in height and width (upright or turned);
  cover     no legend box holds a point of any curve of its panel (the CSV
            samples and the midpoints between them, through plot_px) or
            touches a marked point's disc;
  ticks     each axis's labelled ticks step by 1, 2, 2.5 or 5 x 10^n (15,
            30, 45 or 90 on a degree axis), with at least three labels,
            unless the warning says tick labels were left out;
  room      a one-panel figure with at least the room of 60x45 mm at 7 pt
            (width and height per point of font_size at least 60/7 and
            45/7 mm: 120x90 mm at 14 pt is as crowded as 60x45 mm at 7)
            has no warning, but the one item 3 of issue 23 asks for: a
            legend corner that has no room free of the data.

It also prints, without asserting it, the plot share of one-panel figures
near 85x60 mm.

usage: APOGEE=build/apogee tests/test_property.py [N] [SEED]
Exit status 0 when every check passes.
"""
import csv
import json
import math
import os
import random
import re
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image, ImageFont

import testlib  # noqa: F401 (apogee's MALLOC_PERTURB_, tests/testlib.py)

APOGEE = os.environ.get("APOGEE", "build/apogee")
N = int(sys.argv[1]) if len(sys.argv) > 1 else 300
SEED = int(sys.argv[2]) if len(sys.argv) > 2 else 23
PER_SCENE = 25
FONT = subprocess.run(["fc-match", "-f", "%{file}", "DejaVu Sans"], capture_output=True,
                      text=True).stdout.strip()

ROLE_EM = {"title": 1.3, "subtitle": 1.0, "panel_title": 1.1, "axis_label": 1.1, "tick": 1.0,
           "legend": 1.0, "annotation": 1.0, "note": 1.0, "info": 1.0}
LEGENDS = ["auto", "inside", "outside", "off", "top-left", "top-right", "bottom-left",
           "bottom-right"]
ONE_PANEL = {1, 2, 3, 4, 5, 8}
TITLES = ["A trajectory with a title long enough that it cannot fit on one line of a "
          "narrow column figure, so it wraps",
          "Τροχιά βλήματος", "Траектория полёта мяча", "放物線の軌道"]
# DejaVu Sans has no kana or kanji: apogee draws the Japanese title from
# fontconfig's fallback, the font fc-match gives for its characters.
CJK = subprocess.run(["fc-match", "-f", "%{file}\n%{index}", ":charset=653e 8ecc"],
                     capture_output=True, text=True).stdout.split("\n")

failures = 0
checks = 0


def fail(msg):
    global failures
    failures += 1
    if failures <= 60:
        print("FAIL: " + msg)


def check(ok, msg):
    global checks
    checks += 1
    if not ok:
        fail(msg)


def figure_keys(rng, k):
    """One random figure's scene section."""
    task = rng.randint(1, 11)
    keys = {"task": task, "csv": "on"}
    aspect = rng.uniform(0.45, 1.2)
    if rng.random() < 0.6:
        dpi = rng.choice([150, 200, 300, 600])
        w = rng.uniform(55, 180)
        h = max(w * aspect, 26)
        keys.update(width="%.1fmm" % w, height="%.1fmm" % h, dpi=dpi)
    else:
        w = rng.randint(480, 3000)
        keys.update(width=w, height=max(int(w * aspect), 100), dpi=100)
    keys["font_size"] = round(rng.uniform(6, 14), 1)
    keys["legend"] = rng.choice(LEGENDS)
    r = rng.random()
    if r < 0.12 and task in (1, 2, 4, 8, 9):
        keys["theta"] = rng.choice(["30, 45, 60", "20:70:10", "15, 75"])
        keys["sweep"] = rng.choice(["overlay", "overlay", "panels"])
    elif r < 0.17 and task == 2:
        keys.update(theta="30, 60", u="8, 12", sweep=rng.choice(["overlay", "panels"]))
    elif r < 0.22 and task in (3, 5):
        keys.update(u="120, 150, 180", sweep="overlay")
    if rng.random() < 0.2:
        keys["title"] = rng.choice(TITLES)
    # Not task 5: its eight legend entries are already at the edge of the
    # "room for everything" sizes this test assumes (issue 23); a ninth
    # ("Dots every ...") tips them over.
    # From a stream of its own, so the figures drawn before the key existed
    # are drawn the same.
    extra = random.Random(SEED * 7919 + k)
    if extra.random() < 0.25 and task != 5:
        keys["time_marks"] = extra.choice(["auto", "auto", "0.1", "0.05", "1"])
    if task in (9, 10) and extra.random() < 0.4:
        keys["object"] = extra.choice(["baseball", "golf_ball", "football", "shot_put",
                                       "raindrop", "skydiver", "table_tennis_ball"])
    # Arrows and the energy panel, from a third stream (not task 5 either).
    more = random.Random(SEED * 104729 + k)
    if more.random() < 0.25 and task != 5:
        keys["vectors"] = more.choice(["velocity", "velocity, components", "acceleration",
                                       "velocity, forces"])
        if more.random() < 0.3:
            keys["vector_labels"] = "on"
    if task in (1, 2, 4, 6, 8, 9, 10, 11) and more.random() < 0.2:
        keys["energy"] = "on"
    return "[figure f%03d]\n" % k + "".join("%s = %s\n" % kv for kv in keys.items())


def ink(img, box):
    l, t, r, b = box
    a = img[max(t, 0):max(b, 0), max(l, 0):max(r, 0)]
    return a.size and a.min() < 200


_fonts = {}


def expected_box(text, px):
    """The ink box, w x h px, of text set by FreeType at px (in the CJK
    fallback when the text is Japanese)."""
    size = max(1, int(round(px)))
    cjk = any(ord(ch) >= 0x3000 for ch in text)
    key = (size, cjk)
    if key not in _fonts:
        _fonts[key] = (ImageFont.truetype(CJK[0], size=size, index=int(CJK[1] or 0)) if cjk
                       else ImageFont.truetype(FONT, size=size))
    font = _fonts[key]
    box = font.getmask(text).getbbox()
    return (box[2] - box[0], box[3] - box[1]) if box else (0, 0)


def close(a, b):
    return abs(a - b) <= 0.08 * b + 2


def check_sizes(name, item):
    em = item["font_px"]
    for tx in item["texts"]:
        role, text = tx["role"], tx["text"]
        if not text.strip():
            continue
        l, t, r, b = tx["box"]
        k = ROLE_EM.get(role, 1.0)
        if role == "info" and text == "Results":
            k = 1.1
        ew, eh = expected_box(text, em * k)
        w, h = r - l, b - t
        upright = close(w, ew) and close(h, eh)
        turned = close(h, ew) and close(w, eh)
        check(upright or turned, "%s: %s '%s' is %dx%d px, FreeType sets it %dx%d at %.1f px"
              % (name, role, text, w, h, ew, eh, em * k))


def panel_map(p):
    (x0, x1), (y0, y1) = p["x"], p["y"]
    l, t, r, b = p["plot_px"]
    return lambda x, y: (l + (x - x0) / (x1 - x0) * (r - l), b - (y - y0) / (y1 - y0) * (b - t))


def check_cover(name, item, folder):
    panels = item["panels"]
    boxes = {i: p["legend_px"] for i, p in enumerate(panels) if "legend_px" in p}
    if not boxes:
        return
    path = os.path.join(folder, item["name"] + ".csv")
    pts = {}
    if os.path.exists(path):
        with open(path) as f:
            rows = csv.reader(r for r in f if not r.startswith("#"))
            next(rows)
            for s, pn, _t, x, y in rows:
                pts.setdefault((s, int(pn)), []).append((float(x), float(y)))
    for (s, pn), xy in pts.items():
        if pn not in boxes or pn >= len(panels):
            continue
        m = panel_map(panels[pn])
        l, t, r, b = boxes[pn]
        pl, pt, pr, pb = panels[pn]["plot_px"]
        q = np.array([m(x, y) for x, y in xy])
        if len(q) > 1:
            q = np.vstack([q, (q[1:] + q[:-1]) / 2])
        inplot = (q[:, 0] >= pl) & (q[:, 0] <= pr) & (q[:, 1] >= pt) & (q[:, 1] <= pb)
        inside = inplot & (q[:, 0] > l) & (q[:, 0] < r) & (q[:, 1] > t) & (q[:, 1] < b)
        check(not inside.any(), "%s: the legend of panel %d %s holds %d points of '%s'"
              % (name, pn, boxes[pn], int(inside.sum()), s))
    for s in item.get("series", []):
        if s.get("time_marks") and s["panel"] in boxes:
            l, t, r, b = boxes[s["panel"]]
            held = [q for q in s["time_marks"]["px"] if l < q[0] < r and t < q[1] < b]
            check(not held, "%s: the legend %s holds %d time marks of '%s'" % (
                name, boxes[s["panel"]], len(held), s["label"]))
    for a in item.get("vectors", {}).get("arrows", []):
        pn = next((s["panel"] for s in item["series"] if s["label"] == a["series"]), None)
        if pn not in boxes:
            continue
        l, t, r, b = boxes[pn]
        (x0, y0), (x1, y1) = a["from_px"], a["to_px"]
        pl, pt, pr, pb = panels[pn]["plot_px"]
        held = [u for u in np.linspace(0, 1, 9)
                if l + 1 < x0 + u * (x1 - x0) < r - 1 and t + 1 < y0 + u * (y1 - y0) < b - 1
                and pl <= x0 + u * (x1 - x0) <= pr and pt <= y0 + u * (y1 - y0) <= pb]
        check(not held, "%s: the legend %s covers the %s arrow of '%s' at t = %.3g s" % (
            name, boxes[pn], a["kind"], a["series"], a["t"]))
    for mk in item.get("markers", []):
        if mk["panel"] not in boxes:
            continue
        (x, y), rad = mk["px"], mk["r"]
        l, t, r, b = boxes[mk["panel"]]
        dx, dy = max(l - x, 0, x - r), max(t - y, 0, y - b)
        check(math.hypot(dx, dy) >= rad - 1, "%s: the legend %s touches the marker at "
              "(%.0f, %.0f)" % (name, boxes[mk["panel"]], x, y))


def contrast(rgb):
    """WCAG 2.1's contrast ratio of an sRGB colour against white."""
    def lin(c):
        c /= 255
        return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4
    r, g, b = (lin(c) for c in rgb)
    return 1.05 / (0.2126 * r + 0.7152 * g + 0.0722 * b + 0.05)


def check_contrast(name, item):
    """Every series, marker and arrow colour at 3:1 or more against white."""
    colours = [("series " + s["label"], s["color"]) for s in item.get("series", [])]
    colours += [("marker", m["color"]) for m in item.get("markers", [])]
    v = item.get("vectors", {})
    colours += [("arrow " + k, v["colors"][k]) for k in {a["kind"] for a in v.get("arrows", [])}]
    low = [(w, c, contrast(c)) for w, c in colours if contrast(c) < 3]
    check(not low, "%s: colours below 3:1 against white: %s" % (name, low[:3]))


def tick_value(text):
    t = text.replace("\u2212", "-").replace("\u2009", "").replace(" ", "")
    return float(t) if re.fullmatch(r"-?\d+(\.\d+)?", t) else None


def nice(step):
    if any(abs(step - d) < 1e-6 for d in (15, 30, 45, 90)):
        return True
    e = math.floor(math.log10(step))
    m = step / 10 ** e
    return any(abs(m - q) < 1e-6 for q in (1, 2, 2.5, 5, 10))


def check_ticks(name, item):
    if any("tick labels" in w for w in item.get("warnings", [])):
        return
    ticks = [t for t in item["texts"] if t["role"] == "tick"]
    for i, p in enumerate(item["panels"]):
        l, t, r, b = p["plot_px"]
        em = item["font_px"]
        # A tick label sits 0.65 em from its axis (tick and pad), its ink
        # centred on its tick within a fraction of an em: on the axis' span.
        xs = [tx for tx in ticks if 0 <= tx["box"][1] - b < em
              and l - em / 2 <= (tx["box"][0] + tx["box"][2]) / 2 <= r + em / 2]
        ys = [tx for tx in ticks if 0 <= l - tx["box"][2] < em
              and t - em / 2 <= (tx["box"][1] + tx["box"][3]) / 2 <= b + em / 2]
        for axis, group, key in (("x", xs, 0), ("y", ys, 1)):
            vals = sorted({v for v in (tick_value(tx["text"]) for tx in group) if v is not None})
            if not group:
                continue  # a bare panel (the globe), or a user's tiny range
            check(len(vals) >= 3, "%s: panel %d's %s axis has %d labelled ticks %s"
                  % (name, i, axis, len(vals), [tx["text"] for tx in group]))
            if len(vals) >= 2:
                steps = np.diff(vals)
                step = steps.min()
                ok = step > 0 and nice(step) and np.allclose(steps, step, rtol=1e-6, atol=1e-9)
                check(ok, "%s: panel %d's %s ticks %s step by %s" % (name, i, axis, vals,
                                                                       sorted(set(steps))))


def fails(fn, *args):
    """Whether fn(*args) records a failure (quietly: a check of the checks)."""
    global failures, checks
    saved = failures, checks
    out, sys.stdout = sys.stdout, open(os.devnull, "w")
    try:
        fn(*args)
    finally:
        sys.stdout.close()
        sys.stdout = out
    failed = failures > saved[0]
    failures, checks = saved
    return failed


def sensitivity(out, scenes):
    """The checks fail on broken copies of a figure that passes them: text
    measured against a font 20% larger, a tick label off the 1-2-2.5-5
    steps, and a legend box moved onto a curve."""
    stem = os.path.splitext(os.path.basename(scenes[0]))[0]
    folder = os.path.join(out, stem)
    items = json.load(open(os.path.join(folder, "summary.json")))["items"]
    item = next((i for i in items if i["task"] == 2 and len(i["panels"]) == 1), None)
    if item is None:
        item = next(i for i in items if len(i["panels"]) == 1 and i["texts"])
    big = dict(item, font_px=item["font_px"] * 1.2)
    check(fails(check_sizes, "sensitivity", big), "sizes pass against a font 20% larger")
    ticks = [dict(tx) for tx in item["texts"]]
    for tx in ticks:
        v = tick_value(tx["text"]) if tx["role"] == "tick" else None
        if v:
            tx["text"] = "%g" % (v * 1.3)
            break
    check(fails(check_ticks, "sensitivity", dict(item, texts=ticks, warnings=[])),
          "ticks pass with a label 30% off its step")
    path = os.path.join(folder, item["name"] + ".csv")
    with open(path) as f:
        row = [r for r in csv.reader(l for l in f if not l.startswith("#"))][len(item["texts"]) // 2 + 1]
    m = panel_map(item["panels"][0])
    x, y = m(float(row[3]), float(row[4]))
    panel = dict(item["panels"][0], legend_px=[int(x) - 20, int(y) - 20, int(x) + 20, int(y) + 20])
    check(fails(check_cover, "sensitivity", dict(item, panels=[panel]), folder),
          "a legend box on the curve passes the cover check")


def main():
    rng = random.Random(SEED)
    tmp = tempfile.mkdtemp(prefix="apogee-property-")
    print("property: %d figures, seed %d, in %s" % (N, SEED, tmp))
    scenes = []
    for s in range(0, N, PER_SCENE):
        path = os.path.join(tmp, "p%02d.ini" % (s // PER_SCENE))
        with open(path, "w") as f:
            f.write("\n".join(figure_keys(rng, k) for k in range(s, min(N, s + PER_SCENE))))
        scenes.append(path)
    out = os.path.join(tmp, "out")
    run = subprocess.run([APOGEE, "-q", "-o", out] + scenes, capture_output=True, text=True)
    check(run.returncode == 0, "apogee exit %d: %s" % (run.returncode, run.stderr[-2000:]))
    warned_small, shares, nfig = [], [], 0
    for sc in scenes:
        stem = os.path.splitext(os.path.basename(sc))[0]
        folder = os.path.join(out, stem)
        summ = os.path.join(folder, "summary.json")
        if not os.path.exists(summ):
            fail("%s: no summary.json" % stem)
            continue
        for item in json.load(open(summ))["items"]:
            name = "%s/%s" % (stem, item["name"])
            png = os.path.join(folder, item["files"][0])
            if not png.endswith(".png"):
                continue
            nfig += 1
            img = np.asarray(Image.open(png).convert("L"))
            H, W = img.shape
            boxes = [tx["box"] for tx in item["texts"]]
            for tx in item["texts"]:
                l, t, r, b = tx["box"]
                check(l >= 2 and t >= 2 and r <= W - 2 and b <= H - 2,
                      "%s: %s '%s' %s leaves the image" % (name, tx["role"], tx["text"], tx["box"]))
                check(ink(img, tx["box"]), "%s: %s '%s' %s holds no ink"
                      % (name, tx["role"], tx["text"], tx["box"]))
            for i in range(len(boxes)):
                for j in range(i):
                    a, b = boxes[i], boxes[j]
                    check(not (a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]),
                          "%s: '%s' %s overlaps '%s' %s" % (name, item["texts"][i]["text"], a,
                                                            item["texts"][j]["text"], b))
            check_sizes(name, item)
            check_contrast(name, item)
            check_cover(name, item, folder)
            check_ticks(name, item)
            # The targets not asserted yet.
            wmm, hmm = W / item["dpi"] * 25.4, H / item["dpi"] * 25.4
            pt = item["font_px"] * 72 / item["dpi"]
            if item["task"] in ONE_PANEL and len(item["panels"]) == 1:
                # The room a figure's own content needs: arrows add legend
                # entries (scale bars) beyond it, and may not fit.
                if wmm / pt >= 60 / 7 and hmm / pt >= 45 / 7 and "vectors" not in item:
                    warns = [w for w in item.get("warnings", [])
                             if not re.match(r"legend = [a-z-]+: no room there", w)
                             and not w.startswith("vector_labels: ")]
                    check(not warns, "%s (%.0fx%.0f mm, %.1f pt, task %d) has room for "
                          "everything but warns: %s" % (name, wmm, hmm, pt, item["task"],
                                                        " / ".join(warns)))
                    if warns:
                        warned_small.append(name)
                if 75 <= wmm <= 95 and 0.6 <= hmm / wmm <= 0.8 and 7 <= pt <= 9:
                    l, t, r, b = item["panels"][0]["plot_px"]
                    shares.append(((r - l) * (b - t) / (W * H), (b - t) / H))
    sensitivity(out, scenes)
    print("property: %d figures checked, %d checks, %d failed" % (nfig, checks, failures))
    print("property: %d one-panel figures with the room of 60x45 mm at 7 pt warn"
          % len(warned_small))
    if shares:
        print("property (target, not asserted): one-panel figures near 85x60 mm at 7-9 pt: "
              "plot share %.0f%% of the area, %.0f%% of the height (median of %d)"
              % (100 * np.median([s[0] for s in shares]), 100 * np.median([s[1] for s in shares]),
                 len(shares)))
    if failures == 0 and not os.environ.get("PROPERTY_KEEP"):
        subprocess.run(["rm", "-rf", tmp])
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
