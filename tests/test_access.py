#!/usr/bin/python3
"""Figures everyone can read (issue 27), from the files and summary.json:

  1. Contrast: every series, marker and arrow colour of every item of the
     shipped scenes, and of figures drawn here with every arrow kind, every
     task's energy panel and sweeps of 3 to 40 values, has at least 3:1
     against the white background (WCAG 2.1's relative luminance and
     contrast ratio, computed here); task 5's curves also against its
     reachable region's colour, read from the PNG inside the region; task
     11's globe curves have a white casing (white pixels beside the curve
     on the shaded sphere).
  2. Greyscale: in every overlay sweep (scenes/sweeps.ini's and ones drawn
     here, one key and two), each kind of curve's copies, ordered by the
     first key's value, run one way in luminance; with two keys, each value
     of the second has its own line style, the same for every value of the
     first, and the legend's samples show it.
  3. Alternative text: every shipped figure, drawn as PNG, PDF and SVG with
     the gallery, and figures drawn here carry summary.json's `alt`: the
     SVG is role="img", aria-labelledby its <title> and <desc>, the desc
     the alt; the PDF's Subject (pdfinfo); the PNG's iTXt Description; the
     gallery's <img alt>. The alt names the task and its inputs, and every
     quantity of the item a text of the figure shows (to its four figures)
     is in it; task 5's minimum speed 114.8 m/s at 53.35 deg, task 2's range
     11.15 m; `alt = ...` replaces it in all.

KEEP=1 keeps the folder.
"""
import glob
import json
import os
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET
from html.parser import HTMLParser

from PIL import Image

from testlib import APOGEE, check, render, run_main, shipped_out


def luminance(rgb):
    def lin(c):
        c /= 255
        return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4
    r, g, b = (lin(c) for c in rgb)
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


def contrast(rgb, bg=(255, 255, 255)):
    a, b = luminance(rgb), luminance(bg)
    return (max(a, b) + 0.05) / (min(a, b) + 0.05)


def check_contrast(where, item, bg=(255, 255, 255)):
    worst = []
    for s in item.get("series", []):
        worst.append((contrast(s["color"], bg), "series " + s["label"], s["color"]))
    for m in item.get("markers", []):
        worst.append((contrast(m["color"], bg), "marker at %s" % m["px"], m["color"]))
    v = item.get("vectors")
    if v:
        drawn = {a["kind"] for a in v.get("arrows", [])} or set(v["colors"])
        for kind in drawn:
            worst.append((contrast(v["colors"][kind], bg), "arrow " + kind, v["colors"][kind]))
    low = [w for w in worst if w[0] < 3]
    check(not low, "%s: %d colours, the lowest %.2f:1%s" % (
        where, len(worst), min(w[0] for w in worst) if worst else 21,
        "" if not low else " (" + "; ".join("%s %s %.2f" % (w[1], w[2], w[0])
                                             for w in low[:4]) + ")"))


def shipped(tmp):
    """Every shipped scene as PNG, PDF and SVG, with the gallery. From
    tests/render_shipped.sh's run when meson gives it, hard-linked in
    (apogee replaces a file, never writes into one): the animations are up
    to date and only the figures are drawn again, in 2 s instead of 10."""
    out = os.path.join(tmp, "shipped")
    force = []
    if shipped_out():
        shutil.copytree(shipped_out(), out, copy_function=os.link)
    else:
        force = ["--force"]
    r = subprocess.run([APOGEE, "-q", *force, "--format", "png,pdf,svg", "--gallery",
                        "-o", out] +
                       sorted(glob.glob(os.path.join(os.environ.get("SOURCE_ROOT", "."),
                                                     "scenes", "*.ini"))),
                       capture_output=True, text=True)
    check(r.returncode == 0, "the shipped scenes render: %s" % r.stderr[-300:])
    items = {}
    for path in sorted(glob.glob(os.path.join(out, "*", "summary.json"))):
        scene = os.path.basename(os.path.dirname(path))
        for it in json.load(open(path))["items"]:
            items[scene + "/" + it["name"]] = it
    return items


EXTRA = """
[figure arrows2]
task = 2
vectors = velocity, components, acceleration, forces
[figure arrows9]
task = 9
vectors = velocity, components, acceleration, forces
time_marks = auto
[figure arrows11]
task = 11
vectors = velocity, acceleration
"""
for t in (1, 2, 4, 6, 8, 9, 10, 11):
    EXTRA += "[figure energy%d]\ntask = %d\nenergy = on\n" % (t, t)
for n in (3, 8, 9, 40):
    EXTRA += "[figure sweep%d]\ntask = 2\ntheta = 10:80:%s\n" % (n, repr(70 / (n - 1)))
EXTRA += "[figure two]\ntask = 2\ntheta = 30, 45, 60\nu = 8, 10, 12\n"
EXTRA += "[figure two9]\ntask = 9\ntheta = 30, 60\nu = 15, 25\n"
EXTRA += "[figure range7]\ntask = 7\nangles = 30, 45, 60, 70.5, 78, 85\n"


def sweep_groups(item):
    """Series of an overlay sweep by kind: name -> [(first key's value, color, dash)]."""
    groups = {}
    for s in item["series"]:
        m = re.fullmatch(r"(.*)\[([^\]]*)\]", s["label"])
        if not m:
            continue
        kv = dict(p.split("=", 1) for p in m.group(2).split(","))
        first = float(list(kv.values())[0])
        second = list(kv.values())[1] if len(kv) > 1 else None
        groups.setdefault(m.group(1), []).append((first, second, s["color"], s["dash_px"]))
    return groups


def check_greyscale(where, item):
    if item.get("sweep", {}).get("mode") != "overlay":
        return  # panels and separate figures: one value a panel or a file
    groups = sweep_groups(item)
    if not groups:
        return
    for kind, g in groups.items():
        by_second = {}
        for first, second, color, dash in g:
            by_second.setdefault(second, []).append((first, luminance(color), dash))
        for second, rows in by_second.items():
            rows.sort()
            lum = [r[1] for r in rows]
            values = sorted({r[0] for r in rows})
            if len(values) < 2:
                continue
            up = all(b > a for a, b in zip(lum, lum[1:]))
            down = all(b < a for a, b in zip(lum, lum[1:]))
            check(up or down, "%s: '%s'%s ordered by value in greyscale (luminance %s)" % (
                where, kind, "" if second is None else " at %s" % second,
                ", ".join("%.3f" % x for x in lum)))
        if len(by_second) > 1:
            dashes = {s: {tuple(r[2]) for r in rows} for s, rows in by_second.items()}
            one = all(len(d) == 1 for d in dashes.values())
            apart = len({next(iter(d)) for d in dashes.values()}) == len(dashes)
            check(one and apart, "%s: '%s' has one line style for each value of the second "
                  "key, each its own: %s" % (where, kind, dashes))


_alts = {}


def gallery_alts(page):
    """The alt attributes of a gallery page's images, decoded."""
    if id(page) not in _alts:
        found = set()

        class Imgs(HTMLParser):
            def handle_starttag(self, tag, attrs):
                if tag == "img":
                    found.add(dict(attrs).get("alt", ""))
        Imgs().feed(page)
        _alts[id(page)] = found
    return _alts[id(page)]


def read_back(folder, gallery, name, alt):
    """The alt of folder/name.{png,svg,pdf} and of the gallery's thumbnail."""
    png = Image.open(os.path.join(folder, name + ".png"))
    check(png.info.get("Description") == alt, "%s: the PNG's iTXt Description is the alt"
          % name, quiet=True)
    svg = ET.parse(os.path.join(folder, name + ".svg")).getroot()
    ns = "{http://www.w3.org/2000/svg}"
    ids = svg.get("aria-labelledby", "").split()
    title, desc = svg.find(ns + "title"), svg.find(ns + "desc")
    check(svg.get("role") == "img", "%s: the SVG is role=img" % name, quiet=True)
    check(title is not None and desc is not None and ids == [title.get("id"), desc.get("id")],
          "%s: aria-labelledby names its <title> and <desc>: %s" % (name, ids), quiet=True)
    check(desc is not None and desc.text == alt, "%s: the SVG's <desc> is the alt" % name,
          quiet=True)
    info = subprocess.run(["pdfinfo", "-enc", "UTF-8", os.path.join(folder, name + ".pdf")],
                          capture_output=True, text=True).stdout
    subject = re.search(r"^Subject:\s*(.*)$", info, re.M)
    check(subject is not None and subject.group(1).strip() == alt.strip(),
          "%s: the PDF's Subject is the alt: %s" % (name, subject and subject.group(1)[:80]),
          quiet=True)
    check(alt in gallery_alts(gallery), "%s: the gallery's <img> has the alt" % name,
          quiet=True)


def four(v):
    """v to four significant figures as a figure writes it (plain range)."""
    s = "%.4g" % v
    return s if "e" not in s else None


def check_shipped_alt(tmp, items):
    out = os.path.join(tmp, "shipped")
    gallery = open(os.path.join(out, "index.html"), encoding="utf-8").read()
    n = 0
    for where, it in items.items():
        if it["kind"] != "figure" or len(it["files"]) < 3 or not it["files"][0].endswith(".png"):
            continue
        scene = where.split("/")[0]
        alt = it.get("alt", "")
        check(alt.startswith(it.get("texts", [{}])[0].get("text", "")[:12]) or
              "Task %d" % it["task"] in alt, "%s: the alt names the task: %s" % (where, alt[:80]))
        read_back(os.path.join(out, scene), gallery, it["files"][0][:-4], alt)
        shown = " ".join(t["text"] for t in it.get("texts", []))
        missing = []
        for q, v in it.get("quantities", {}).items():
            if isinstance(v, (int, float)) and 1e-3 <= abs(v) < 1e4:
                s = four(v)
                if s and s in shown and s not in alt:
                    missing.append("%s %s" % (q, s))
        check(not missing, "%s: the alt has every result its texts show%s" % (
            where, "" if not missing else ": missing " + ", ".join(missing)))
        n += 1
    check(n >= 14, "%d shipped figures' alternative text read back" % n)


def check_alt(tmp):
    text = ("[figure t5]\ntask = 5\nformat = png, pdf, svg\n"
            "[figure t2]\ntask = 2\nformat = png, pdf, svg\n"
            "[figure own]\ntask = 2\nformat = png, pdf, svg\n"
            "alt = A parabola from (0, 1) m landing at 11.15 m, drawn by hand.\n")
    _, items = render(tmp, "alt", text, extra=("--gallery",))
    folder = os.path.join(tmp, "out", "alt")
    gallery = open(os.path.join(tmp, "out", "index.html"), encoding="utf-8").read() \
        if os.path.exists(os.path.join(tmp, "out", "index.html")) else \
        open(os.path.join(folder, "index.html"), encoding="utf-8").read()
    want = {"t5": ["Task 5", "u = 150 m/s", "114.8 m/s", "53.35°", "Target (1000, 300) m",
                   "Bounding parabola"],
            "t2": ["Task 2", "u = 10 m/s", "11.15 m", "(5.069, 3.282) m"],
            "own": ["A parabola from (0, 1) m landing at 11.15 m, drawn by hand."]}
    for name, it in items.items():
        alt = it.get("alt", "")
        for w in want[name]:
            check(w in alt, "%s: the alt says '%s': %s" % (name, w, alt[:160]))
        if name == "own":
            check(alt == want["own"][0], "own: alt = ... is the alt as written")
        read_back(folder, gallery, name, alt)


def body(tmp):
    items = shipped(tmp)
    check(len(items) >= 30, "%d shipped items" % len(items))
    check_shipped_alt(tmp, items)
    for where, it in items.items():
        check_contrast(where, it)
        check_greyscale(where, it)
    _, extra = render(tmp, "extra", EXTRA)
    for name, it in extra.items():
        check_contrast("extra/" + name, it)
        check_greyscale("extra/" + name, it)
    # Task 5's curves over its reachable region: its colour from the PNG,
    # just above the ground halfway to the maximum range.
    t5 = items["task5/envelope"]
    pn = t5["panels"][0]
    (x0, x1), (y0, y1), (l, t, r, b) = pn["x"], pn["y"], pn["plot_px"]
    img = Image.open(os.path.join(tmp, "shipped", "task5", "envelope.png")).convert("RGB")
    xr = t5["quantities"]["R_max"] * 0.93
    px = (round(l + (xr - x0) / (x1 - x0) * (r - l)), round(b - 0.02 * (b - t)))
    region = img.getpixel(px)
    check(region != (255, 255, 255) and contrast(region) < 1.3,
          "task 5's region is pale, %s at %s" % (region, px))
    check_contrast("task5/envelope over its region", t5, region)
    # Task 11's globe: a white casing beside the ground track on the sphere.
    t11 = items["task11/planet"]
    img = Image.open(os.path.join(tmp, "shipped", "task11", "planet.png")).convert("RGB")
    l, t, r, b = t11["panels"][0]["plot_px"]
    cased = 0
    blue = (0, 114, 178)
    for x in range(l + 5, r - 5):
        col = [img.getpixel((x, y)) for y in range(t, b)]
        ys = [y for y, c in enumerate(col) if max(abs(c[k] - blue[k]) for k in range(3)) < 12]
        if not ys:
            continue
        above = [col[y] for y in range(max(ys[0] - 4, 0), ys[0])]
        if any(min(c) > 245 for c in above):
            cased += 1
    check(cased >= 50, "task 11: the ground track has a white casing on the globe in %d "
          "columns" % cased)
    seven = extra["range7"]["series"]
    lum = [luminance(s["color"]) for s in seven if s["label"].startswith("r_")]
    check(all(b > a for a, b in zip(lum, lum[1:])), "task 7's angles in order by lightness: %s"
          % ["%.3f" % x for x in lum])
    check_alt(tmp)


run_main("apogee-access-", body)
