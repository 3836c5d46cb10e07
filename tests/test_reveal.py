#!/usr/bin/python3
"""Animations reveal results when they happen, not before (issue 25, item
7), checked frame by frame on every shipped animation from the PNGs and
summary.json.

Each shipped scene is rendered twice, at half its pixels and the same in
points (at_half_size: the same results marked and revealed, a quarter of
the pixels to decode): as shipped (reveal = on, the default) and with
reveal = off, which draws everything from the first frame. The two runs
draw the same motion, so frame i of one differs from frame i of
the other only where something is not yet revealed. summary.json gives
each revealed marker and text its time "t", and each animation its t_end
and frame_dt (frame i shows the motion at min(i frame_dt, t_end)).

  1. Before its time, a revealed item's box differs between the two runs
     (it is not drawn yet); from its time on the box is the same.
  2. Outside the boxes of items not yet revealed, the frames are the same:
     nothing else is hidden, nothing else appears early.
  3. Every result an animation marks (a marker or an annotation other than
     an input's) has a time, within the flight: the results of every
     panel are revealed, not only those of the main one.

KEEP=1 keeps the folder.
"""
import functools
import json
import os
import re
import subprocess
import sys

import numpy as np
from PIL import Image

import testlib
from testlib import APOGEE, run_main

ROOT = os.environ.get("SOURCE_ROOT", os.path.join(os.path.dirname(__file__), ".."))
check = functools.partial(testlib.check, quiet=True)


def render(out, scenes):
    r = subprocess.run([APOGEE, "--force", "-q", "-o", out] + scenes, capture_output=True,
                       text=True)
    if r.returncode != 0:
        sys.exit("apogee failed: %s" % r.stderr)


def at_half_size(text):
    """The scene at half its pixels, the same in points: every pixel size
    and dpi halved, [scene]'s defaults (1600 x 1000 px at 100 dpi) too.
    The layout is the one in points, so the same results are marked and
    revealed, in a quarter of the pixels to decode."""
    def halve(m):
        return "%s%s" % (m.group(1), max(1, round(float(m.group(2)) / 2)))
    text = re.sub(r"^((?:width|height|dpi)[ \t]*=[ \t]*)([0-9.]+)[ \t]*(?=$|;)", halve, text,
                  flags=re.M)
    scene = re.search(r"^\[scene\][ \t]*$", text, flags=re.M)
    if not scene:
        return "[scene]\nwidth = 800\nheight = 500\ndpi = 50\n\n" + text
    head = text[scene.end():]
    nxt = re.search(r"^\[", head, flags=re.M)
    body = head[:nxt.start()] if nxt else head
    add = "".join("\n%s = %s" % (k, v) for k, v in (("width", 800), ("height", 500), ("dpi", 50))
                  if not re.search(r"^%s[ \t]*=" % k, body, flags=re.M))
    return text[:scene.end()] + add + head


def with_reveal_off(text):
    return re.sub(r"^(\[animation [^\]]+\])[ \t]*$", r"\1\nreveal = off", text, flags=re.M)


def frame(folder, name, i):
    return testlib.read_rgb(os.path.join(folder, name, "frame_%05d.png" % i))


def changed(a, b):
    """Where a channel of the two uint8 frames differs by more than 8: the
    same as np.abs(int16(a) - int16(b)).max(axis=2) > 8, in uint8 (no
    copies to int16), on the rows that differ at all."""
    out = np.zeros(a.shape[:2], dtype=bool)
    if a.shape != b.shape:
        out[:] = True
        return out
    H = a.shape[0]
    rows = np.flatnonzero((a.reshape(H, -1) != b.reshape(H, -1)).any(axis=1))
    if rows.size:
        sa, sb = a[rows], b[rows]
        d = np.maximum(sa, sb)
        d -= np.minimum(sa, sb)
        out[rows] = (d > 8).any(axis=2)
    return out


def box_of(entry, W, H, pad=2):
    if "box" in entry:
        l, t, r, b = entry["box"]
    else:
        (x, y), rr = entry["px"], entry["r"]
        l, t, r, b = x - rr, y - rr, x + rr, y + rr
    return (max(0, int(l) - pad), max(0, int(t) - pad), min(W, int(r) + pad + 1),
            min(H, int(b) + pad + 1))


def check_animation(stem, on_dir, off_dir, it):
    name, frames = it["name"], it["frames"]
    t_end, dt = it["t_end"], it["frame_dt"]
    items = [m for m in it["markers"] if "t" in m] + [t for t in it["texts"] if "t" in t]
    # Time marks: dot i of a path at i x step from its launch (t = 0).
    for s in it["series"]:
        tm = s.get("time_marks")
        if tm:
            items += [{"px": q, "r": tm["r_px"], "t": i * tm["step"]}
                      for i, q in enumerate(tm["px"])]
    what = "%s %s" % (stem, name)
    # 3: every annotation (a result's label) and every marker off the
    # launch has its time within the flight.
    for t in it["texts"]:
        if t["role"] == "annotation":
            check("t" in t, "%s: annotation '%s' is drawn from the first frame" % (what,
                                                                               t["text"]))
    for m in items:
        check(0 <= m["t"] <= t_end * (1 + 1e-9),
              "%s: reveal time %.6g s outside the flight (t_end %.6g)" % (what, m["t"], t_end))
    # Frames (index, time) where each item's box differed, before its time.
    differed = [[] for _ in items]
    before = [[] for _ in items]
    checked = 0
    for i in range(frames):
        tau = t_end if i == frames - 1 else min(i * dt, t_end)
        a, b = frame(on_dir, name, i), frame(off_dir, name, i)
        if i in (0, frames - 1):
            # The fast decoder (testlib.read_rgb) against PIL's.
            with Image.open(os.path.join(on_dir, name, "frame_%05d.png" % i)) as im:
                check(np.array_equal(a, np.asarray(im.convert("RGB"))),
                      "%s frame %d: testlib.read_rgb decodes it unlike PIL" % (what, i))
        H, W = a.shape[:2]
        diff = changed(a, b)
        hidden = np.zeros_like(diff)
        # An annotation's leader runs between its text and its marker: the
        # items of one time hide the box around them all.
        groups = {}
        for k, m in enumerate(items):
            l, t, r, bt = box_of(m, W, H)
            if tau < m["t"] * (1 - 1e-9):
                g = groups.setdefault(m["t"], [l, t, r, bt])
                groups[m["t"]] = [min(g[0], l), min(g[1], t), max(g[2], r), max(g[3], bt)]
                before[k].append(i)
                if diff[t:bt, l:r].any():
                    differed[k].append(i)
        for l, t, r, bt in groups.values():
            hidden[t:bt, l:r] = True
        # After its time an item is drawn as with reveal = off, but where a
        # box of one still hidden overlaps it.
        for m in items:
            if tau >= m["t"] * (1 - 1e-9):
                l, t, r, bt = box_of(m, W, H)
                label = m.get("text", "marker at (%.0f, %.0f)" % tuple(m.get("px", (0, 0))))
                check(not (diff[t:bt, l:r] & ~hidden[t:bt, l:r]).any(),
                      "%s frame %d (t = %.4g s): '%s' (t = %.4g s) is missing after its time"
                      % (what, i, tau, label, m["t"]))
        outside = diff & ~hidden
        if outside.any():
            ys, xs = np.nonzero(outside)
            check(False, "%s frame %d (t = %.4g s): %d pixels differ outside every hidden "
                  "item, e.g. at (%s, %s)" % (what, i, tau, len(xs), xs[:1], ys[:1]))
        checked += 1
    # Before its time an item is not drawn: its box differs in every frame,
    # but in the quarter of the flight just before it, where the moving
    # ball (or a dot revealed then) may cover it in both runs.
    for k, m in enumerate(items):
        label = m.get("text", "marker at (%.0f, %.0f)" % tuple(m.get("px", (0, 0))))
        d, b = differed[k], before[k]
        covered = [i for i in b if i not in d]
        early = [i for i in covered if min(i * dt, t_end) < m["t"] - 0.25 * t_end]
        check(not b or (d and not early),
              "%s: '%s' (t = %.4g s) is drawn before its time: its box is the same as with "
              "reveal = off in frames %s of the %d before it" % (what, label, m["t"],
                                                                covered[:8], len(b)))
    return checked, len(items)


def body(tmp):
    scenes = sorted(os.path.join(ROOT, "scenes", f)
                    for f in os.listdir(os.path.join(ROOT, "scenes")) if f.endswith(".ini"))
    # Both runs at half the pixels (at_half_size): a quarter of the frames'
    # pixels to decode.
    runs = {}
    for kind in ("on", "off"):
        os.makedirs(os.path.join(tmp, kind + "-scenes"))
        runs[kind] = []
        for s in scenes:
            text = at_half_size(open(s).read())
            dst = os.path.join(tmp, kind + "-scenes", os.path.basename(s))
            open(dst, "w").write(with_reveal_off(text) if kind == "off" else text)
            runs[kind].append(dst)
    on, off = os.path.join(tmp, "on"), os.path.join(tmp, "off")
    render(on, runs["on"])
    render(off, runs["off"])
    animations = frames = revealed = 0
    for s in scenes:
        stem = os.path.basename(s)[:-4]
        items = json.load(open(os.path.join(on, stem, "summary.json")))["items"]
        for it in items:
            if it["kind"] != "animation":
                continue
            if "t_end" not in it:
                continue  # a sweep's frames are its combinations
            n, k = check_animation(stem, os.path.join(on, stem), os.path.join(off, stem),
                                   it)
            animations += 1
            frames += n
            revealed += k
    print("%d animations, %d frames, %d revealed items checked" % (animations, frames,
                                                                  revealed))
    check(animations >= 7 and revealed >= 10,
          "shipped animations with reveal: %d, items %d" % (animations, revealed))


run_main("apogee-reveal-", body)
