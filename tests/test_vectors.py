#!/usr/bin/python3
"""Vectors (`vectors = velocity, components, acceleration, forces`): arrows on
every path with velocities, checked from summary.json and the PNG pixels
against states computed here from the equations (task 2's closed form, task
9 by SciPy's DOP853 at rtol 1e-12, task 11 integrated here in the inertial
frame, with the ground distance as the arc length of the planet-fixed
ground track, and corroborated by finite differences of apogee's CSV):

  1. Tasks 2, 9 and 11 at 85 mm / 8 pt / 300 dpi (85 x 60 mm; tasks 9 and 11
     180 and 195 mm tall, where their texts fit) and at 1600x1000 px, each kind
     alone and all together, at five times (j + 0.5) T / 5 and at time marks
     (k x step): every arrow there (none missing, none extra), at its time, its
     base within 0.5 px of the position, its direction within 1 degree and its
     length within 1 px of px_per_unit x |vector| mapped through the panel's
     axes, its magnitude the vector's to 1e-4 (its label shows four digits);
     weight m g, drag m k |v| v, task 11's gravity G M / r^2.
  2. The same arrows in the PNG, from the pixels that blend the arrow's colour
     with white, the grid or a curve: the far side of the farthest one within
     1.2 px of the axis within 1.5 px of the expected length; the direction
     within 1 degree (a 12 px or longer shaft's slices' centres, else the
     head's centre off the axis); a solid colour. An arrow is skipped (and
     counted) where another arrow drawn over it or of a colour that passes for
     it, any arrow at its tip, a marker, a ball, a text, an annotation's
     leader, an axis line, a legend or a curve of a colour that passes for it
     hides it, or where the plot's edge cuts it; at least half of the arrows
     the edge does not cut must be measured, for each size and task, in the
     figures that draw one kind and in the frames.
  3. Animation frames (the same sizes; frames 1 to 14 of 16): each ball's
     arrows at the state of frame k's time k x frame_dt, base and tip from
     the equations, measured in the frame's pixels as in 2.
  4. Scales: each scale's value 1, 1.5, 2, 2.5, 3, 4, 5, 6 or 8 x 10^n,
     its longest arrow over the paths' samples at most 1.05 and at least a
     third of sqrt(w h) / 6 of the main panel, at the defaults and at
     extremes (task 2 at u = 0.5 and 3000 m/s and m = 100 kg, task 9 in
     strong drag); the legend's sample of each kind as long as value x
     px_per_unit to 1 px, from the legend's pixels; with vector_labels,
     each label an arrow's magnitude. Task 11's reference against apogee's
     CSV: its altitude path to 1e-6, its velocity by finite differences.
  5. `vectors = bogus` is an error naming its line and key; `vectors =
     forces` on task 3 (no mass) renders with a warning that says so.

KEEP=1 keeps the folder.
"""
import csv
import math
import os
import re

import numpy as np
from PIL import Image
from scipy.integrate import solve_ivp

from testlib import check, render as run, run_main

ORDER = ["velocity", "vx", "vy", "acceleration", "weight", "drag"]
COLOUR = {"velocity": (0, 0, 0), "vx": (100, 100, 100), "vy": (100, 100, 100),
          "acceleration": (136, 34, 85), "weight": (17, 119, 51), "drag": (51, 34, 136)}
SCALE = {"velocity": "velocity", "vx": "velocity", "vy": "velocity",
         "acceleration": "acceleration", "weight": "force", "drag": "force"}
WORDS = {"velocity": ["velocity"], "components": ["vx", "vy"],
         "acceleration": ["acceleration"], "forces": ["weight", "drag"]}
NICE = (1, 1.5, 2, 2.5, 3, 4, 5, 6, 8)
MAIN = {2: 0, 9: 0, 11: 2}
MAG_TOL = 1e-4  # a magnitude's relative error: its label shows 4 digits
WHITE, GRID = (255, 255, 255), (227, 227, 227)


# ---- the equations -------------------------------------------------------

class Flight:
    """A path's state at t from the equations: (x, y, vx, vy, gx, gy, dx, dy)
    in its panel's units (gravity g and drag d per unit mass apart), its
    duration T, its mass m and whether it has drag."""
    drag = False

    def vector(self, kind, st):
        x, y, vx, vy, gx, gy, dx, dy = st
        m = self.m
        return {"velocity": (vx, vy), "vx": (vx, 0.0), "vy": (0.0, vy),
                "acceleration": (gx + dx, gy + dy), "weight": (m * gx, m * gy),
                "drag": (m * dx, m * dy)}[kind]

    def kinds(self, kinds):
        return [k for k in ORDER if k in kinds and (k != "drag" or self.drag)]


class Vacuum(Flight):
    """x = u cos(theta) t, y = h + u sin(theta) t - g t^2 / 2."""

    def __init__(self, u, theta, h, g, m):
        th = math.radians(theta)
        self.ux, self.uy, self.h, self.g, self.m = u * math.cos(th), u * math.sin(th), h, g, m
        self.T = (self.uy + math.sqrt(self.uy ** 2 + 2 * g * h)) / g

    def state(self, t):
        g = self.g
        return (self.ux * t, self.h + self.uy * t - g * t * t / 2, self.ux, self.uy - g * t,
                0.0, -g, 0.0, 0.0)


class Drag(Flight):
    """a = -g y^ - k |v| v, by DOP853 at rtol 1e-12 to the ground."""
    drag = True

    def __init__(self, u, theta, h, g, k, m):
        th = math.radians(theta)
        self.g, self.k, self.m = g, k, m

        def f(t, s):
            v = math.hypot(s[2], s[3])
            return [s[2], s[3], -k * v * s[2], -g - k * v * s[3]]

        land = lambda t, s: s[1]
        land.terminal, land.direction = True, -1
        L = max(u * u / g, h, 1e-3)
        self.sol = solve_ivp(f, [0, 1e7], [0, h, u * math.cos(th), u * math.sin(th)],
                             method="DOP853", rtol=1e-12, atol=1e-12 * L, events=land,
                             dense_output=True)
        self.T = self.sol.t_events[0][0]

    def state(self, t):
        x, y, vx, vy = self.sol.sol(min(t, self.T))
        kv = self.k * math.hypot(vx, vy)
        return (x, y, vx, vy, 0.0, -self.g, -kv * vx, -kv * vy)


class Planet(Flight):
    """Task 11's altitude panel: the flight integrated in the inertial frame
    (r'' = -G M r / |r|^3) from the launch site's velocity plus the planet's
    turning; x the arc length of the planet-fixed ground track on the
    surface, y = |r| - R; their rates, and gravity G M / r^2 down."""

    def __init__(self, p):
        R, GM, m = p["R_planet"], p["GM"], p["m"]
        w = 2 * math.pi / p["period"]
        phi, lam = math.radians(p["lat"]), math.radians(p["lon"])
        up = np.array([math.cos(phi) * math.cos(lam), math.cos(phi) * math.sin(lam),
                       math.sin(phi)])
        east = np.array([-math.sin(lam), math.cos(lam), 0.0])
        north = np.cross(up, east)
        az, th = math.radians(p["azimuth"]), math.radians(p["theta"])
        hor = math.cos(az) * north + math.sin(az) * east
        r0 = (R + p["h"]) * up
        self.w, self.R, self.GM, self.m = np.array([0, 0, w]), R, GM, m
        v0 = p["u"] * (math.cos(th) * hor + math.sin(th) * up) + np.cross(self.w, r0)
        self.v0 = v0

        def f(t, s):
            r, v = s[:3], s[3:6]
            n = np.linalg.norm(r)
            return np.concatenate([v, -GM * r / n ** 3, [self._ground_rate(r, v)]])

        land = lambda t, s: np.linalg.norm(s[:3]) - R
        land.terminal, land.direction = True, -1
        self.sol = solve_ivp(f, [0, 1e7], np.concatenate([r0, v0, [0.0]]), method="DOP853",
                             rtol=1e-12, atol=1e-6, events=land, dense_output=True)
        self.T = self.sol.t_events[0][0]

    def _ground_rate(self, r, v):
        n = np.linalg.norm(r)
        vf = v - np.cross(self.w, r)  # planet-fixed velocity
        vt = vf - (vf @ r) / n / n * r
        return self.R * np.linalg.norm(vt) / n

    def state(self, t):
        s = self.sol.sol(min(t, self.T))
        r, v = s[:3], s[3:6]
        n = np.linalg.norm(r)
        return (s[6], n - self.R, self._ground_rate(r, v), (r @ v) / n, 0.0,
                -self.GM / n ** 2, 0.0, 0.0)


def models_of(it):
    """{series label: Flight} of the item's arrowed paths, in draw order."""
    p, task = it["params"], it["task"]
    if task == 2:
        return {"trajectory": Vacuum(p["u"], p["theta"], p["h"], p["g"], p["m"])}
    if task == 9:
        k = p["cd"] * p["rho"] * p["A"] / (2 * p["m"])
        return {"free_0": Vacuum(p["u"], p["theta"], p["h"], p["g"], p["m"]),
                "drag_0": Drag(p["u"], p["theta"], p["h"], p["g"], k, p["m"])}
    g0 = p["GM"] / p["R_planet"] ** 2
    return {"altitude": Planet(p), "flat": Vacuum(p["u"], p["theta"], p["h"], g0, p["m"])}


# ---- the mapping and the expected arrows ----------------------------------

def to_px(panel, x, y):
    (x0, x1), (y0, y1) = panel["x"], panel["y"]
    l, t, r, b = panel["plot_px"]
    return l + (x - x0) / (x1 - x0) * (r - l), b - (y - y0) / (y1 - y0) * (b - t)


def axis_scales(panel):
    (x0, x1), (y0, y1) = panel["x"], panel["y"]
    l, t, r, b = panel["plot_px"]
    return (r - l) / (x1 - x0), (b - t) / (y1 - y0)


def arrows_at(models, kinds, panel, scales, t_of):
    """The arrows the equations put on each path at times t_of(flight), in
    draw order (series, time, kind): series, kind, t, base, d (px), the
    magnitude and the length in px. An arrow under 1 px is not drawn."""
    sx, sy = axis_scales(panel)
    out = []
    for name, f in models.items():
        for t in t_of(f):
            st = f.state(t)
            base = to_px(panel, st[0], st[1])
            for kind in f.kinds(kinds):
                V = f.vector(kind, st)
                mag = math.hypot(*V)
                ex, ey = V[0] * sx, -V[1] * sy
                e = math.hypot(ex, ey)
                L = mag * scales[SCALE[kind]]["px_per_unit"]
                if not (e > 0) or L < 1:
                    continue
                out.append(dict(series=name, kind=kind, t=t, base=base,
                                d=(ex / e * L, ey / e * L), mag=mag, L=L,
                                colour=COLOUR[kind]))
    return out


def five_times(f):
    return [(j + 0.5) * f.T / 5 for j in range(5)]


def mark_times(step):
    return lambda f: [k * step for k in range(int(math.floor(f.T / step * (1 + 1e-12))) + 1)]


# ---- pixels ----------------------------------------------------------------

def membership(win, colour, backs, under=()):
    """How much of each pixel is `colour`: the pixel as white, less alpha
    towards the colour and some amount towards one of `backs` (a pixel at
    an arrow's edge over a curve's edge is the three of them), or the
    colour over one of `under` alone; 0 where it is no such blend."""
    best = np.zeros(win.shape[:2])
    C = np.array(colour, float)
    for B in under:
        B = np.array(B, float)
        D = C - B
        if D @ D < 60 ** 2:
            continue
        a = ((win - B) @ D) / (D @ D)
        res = np.linalg.norm(win - B - a[..., None] * D, axis=-1)
        best = np.maximum(best, np.where((res <= 10) & (a >= -0.05) & (a <= 1.1), a, 0))
    W = np.array(WHITE, float)
    e1 = np.array(colour, float) - W
    P = win - W
    for B in backs:
        e2 = np.array(B, float) - W
        G = np.array([[e1 @ e1, e1 @ e2], [e1 @ e2, e2 @ e2]])
        if e2 @ e2 < 1 or np.linalg.det(G) < 1e-3 * G[0, 0] * G[1, 1] + 1e-9:
            a = (P @ e1) / (e1 @ e1)  # one direction: white to the colour
            g = np.zeros_like(a)
        else:
            rhs = np.stack([P @ e1, P @ e2], axis=-1)
            sol = rhs @ np.linalg.inv(G).T
            a, g = sol[..., 0], sol[..., 1]
        res = np.linalg.norm(P - a[..., None] * e1 - g[..., None] * e2, axis=-1)
        ok = (res <= 10) & (a >= -0.05) & (a <= 1.1) & (g >= -0.05) & (a + g <= 1.1)
        best = np.maximum(best, np.where(ok, a, 0))
    return best


def confusable(other, colour):
    """Whether blends of `other` over white pass for `colour`."""
    W = np.array(WHITE, float)
    blends = np.array([[W + b * (np.array(other, float) - W) for b in (0.3, 0.6, 1.0)]])
    return membership(blends, colour, [WHITE, GRID]).max() >= 0.25


def geometry(L, width, sp):
    hl = min(6 * sp, 0.6 * L)
    return hl, max(0.42 * hl, width)


def seg_dist(X, Y, ax, ay, bx, by):
    dx, dy = bx - ax, by - ay
    n2 = dx * dx + dy * dy
    u = np.clip(((X - ax) * dx + (Y - ay) * dy) / n2, 0, 1) if n2 > 0 else 0
    return np.hypot(X - ax - u * dx, Y - ay - u * dy)


def poly_dist(x, y, pts):
    """Distance from the point (x, y) to the polyline pts."""
    a, b = pts[:-1], pts[1:]
    d = b - a
    n2 = np.maximum((d * d).sum(1), 1e-300)
    u = np.clip(((x - a[:, 0]) * d[:, 0] + (y - a[:, 1]) * d[:, 1]) / n2, 0, 1)
    return np.hypot(x - a[:, 0] - u * d[:, 0], y - a[:, 1] - u * d[:, 1]).min()


def shape_dist(X, Y, a, width, sp):
    """Distance from (X, Y) to the arrow's shaft and head (0 inside)."""
    (bx, by), (dx, dy), L = a["base"], a["d"], a["L"]
    ux, uy = dx / L, dy / L
    hl, hw = geometry(L, width, sp)
    tx, ty = bx + dx, by + dy
    s = (X - bx) * ux + (Y - by) * uy
    q = -(X - bx) * uy + (Y - by) * ux
    neck = L - 0.85 * hl
    d = np.full(X.shape, np.inf)
    if neck > 0.5:
        d = seg_dist(X, Y, bx, by, bx + ux * neck, by + uy * neck) - width / 2
    c1 = (tx - ux * hl - uy * hw, ty - uy * hl + ux * hw)
    c2 = (tx - ux * hl + uy * hw, ty - uy * hl - ux * hw)
    tri = np.minimum(np.minimum(seg_dist(X, Y, tx, ty, *c1), seg_dist(X, Y, tx, ty, *c2)),
                     seg_dist(X, Y, *c1, *c2))
    inside = (s >= L - hl) & (s <= L) & (np.abs(q) <= hw * (L - s) / hl)
    tri[inside] = 0
    return np.minimum(np.maximum(d, 0), tri)


def width_of(kind, sp):
    return 1.1 * sp * (0.75 if kind in ("vx", "vy") else 1)


class Picture:
    """One PNG and what may lie near an arrow in it: the other arrows (in
    draw order), boxes (legends, texts, the clock), discs (markers, balls
    with their colour or None) and curves (px polylines with their colour,
    None for a leader of any colour, and half width)."""

    def __init__(self, path, sp, rect, series_colours):
        self.img = np.asarray(Image.open(path).convert("RGB"), dtype=float)
        self.sp, self.rect = sp, rect
        self.arrows, self.boxes, self.discs, self.curves = [], [], [], []
        self.tip_on_curves = False
        self.backs = [WHITE, GRID] + sorted({tuple(c) for c in series_colours})
        self.under = sorted(set(COLOUR.values()))


def measure(pic, i):
    """Arrow i of the picture from its pixels: (status, tip error px, shaft
    angle deg or None, largest coverage); status ok, clipped or crowded.

    The tip: the far side (centre + 0.5 px) of the farthest pixel within 1.2 px
    of the axis that is at least a quarter the arrow's colour (over white, the
    grid, a curve or another arrow), less the expected length. The direction:
    the shaft cut in 1 px slices across its axis, each slice's centre of
    coverage where the whole slice is the colour over white or the grid alone;
    the line through the centres, over at least 12 px of shaft; a shorter
    arrow's head's centre of coverage off the axis."""
    a = pic.arrows[i]
    sp, img = pic.sp, pic.img
    (bx, by), (dx, dy), L = a["base"], a["d"], a["L"]
    w = width_of(a["kind"], sp)
    hl, hw = geometry(L, w, sp)
    ux, uy = dx / L, dy / L
    m = hw + 8
    x0 = max(int(math.floor(min(bx, bx + dx) - m)), 0)
    x1 = min(int(math.ceil(max(bx, bx + dx) + m)), img.shape[1])
    y0 = max(int(math.floor(min(by, by + dy) - m)), 0)
    y1 = min(int(math.ceil(max(by, by + dy) + m)), img.shape[0])
    X, Y = np.meshgrid(np.arange(x0, x1) + 0.5, np.arange(y0, y1) + 0.5)
    s = (X - bx) * ux + (Y - by) * uy
    q = -(X - bx) * uy + (Y - by) * ux
    dist = shape_dist(X, Y, a, w, sp)
    region = (dist <= 3) | ((s >= L - 1) & (s <= L + 4) & (np.abs(q) <= 2))
    # The axis lines lie inside the plot's rectangle, 0.8 pt wide.
    l, t, r, b = pic.rect
    e = 0.8 * sp + 1
    inside = (X > l + e) & (X < r - e) & (Y > t + e) & (Y < b - e)
    if ((dist <= 1) & ~inside).any():
        return "clipped", None, None, None
    # Arrows drawn over this one or that could pass for it hide its
    # pixels; any other arrow's ink at its tip would blend with it.
    M = np.zeros(X.shape, bool)
    other = np.zeros(X.shape, bool)
    for j, o in enumerate(pic.arrows):
        (ox, oy), (odx, ody) = o["base"], o["d"]
        if j == i or (min(ox, ox + odx) > x1 + 20 or max(ox, ox + odx) < x0 - 20 or
                      min(oy, oy + ody) > y1 + 20 or max(oy, oy + ody) < y0 - 20):
            continue
        near = shape_dist(X, Y, o, width_of(o["kind"], sp), sp) <= 2
        other |= near
        if j > i or confusable(o["colour"], a["colour"]):
            M |= near
    for bl, bt, br, bb in pic.boxes:
        M |= (X >= bl - 2) & (X <= br + 2) & (Y >= bt - 2) & (Y <= bb + 2)
    for (cx, cy), rad, col in pic.discs:
        if col is None or confusable(col, a["colour"]):
            M |= np.hypot(X - cx, Y - cy) <= rad + 2
    M |= ~((X > l + e + 2) & (X < r - e - 2) & (Y > t + e + 2) & (Y < b - e - 2))  # axes
    for pts, half, col in pic.curves:
        if col is None or confusable(col, a["colour"]):
            near = (pts[:, 0] > x0 - 30) & (pts[:, 0] < x1 + 30) & \
                (pts[:, 1] > y0 - 30) & (pts[:, 1] < y1 + 30)
            for k in np.nonzero(near)[0]:
                if k + 1 < len(pts):
                    M |= seg_dist(X, Y, *pts[k], *pts[k + 1]) <= half + 2
    if (region & (s >= L - 4) & (M | other)).any() or (region & M).sum() > 0.5 * region.sum():
        return "crowded", None, None, None
    if pic.tip_on_curves:  # a frame's paths ahead of the ball are a paler ink
        for pts, half, col in pic.curves:
            if col is not None and poly_dist(bx + dx, by + dy, pts) <= half + 1.5:
                return "crowded", None, None, None
    win = img[y0:y1, x0:x1]
    alpha = membership(win, a["colour"], pic.backs, pic.under)
    alpha[M | ~region] = 0
    near = (alpha >= 0.25) & (np.abs(q) <= 1.2)
    if not near.any():
        return "ok", math.inf, None, 0.0
    tip = s[near].max() + 0.5 - L  # the farthest pixel's far side
    angle = None
    neck = L - hl
    if neck - 3 >= 15:
        plain = membership(win, a["colour"], [WHITE, GRID])
        white = (np.abs(win - 255).max(axis=-1) <= 2) | (np.abs(win - 227).max(axis=-1) <= 2)
        band = (np.abs(q) <= w / 2 + 2) & (s >= 3) & (s <= neck)
        clean = ((plain >= 0.02) | white) & ~M
        sl = np.floor(s).astype(int)
        cs, cq = [], []
        for k in range(3, int(neck)):
            cut = band & (sl == k)
            if not cut.any() or not clean[cut].all():
                continue
            wt = np.where(white[cut], 0, plain[cut])
            if wt.sum() < 0.5 * w:
                continue
            cs.append((s[cut] * wt).sum() / wt.sum())
            cq.append((q[cut] * wt).sum() / wt.sum())
        if len(cs) >= 10 and max(cs) - min(cs) >= 12:
            slope = np.polyfit(cs, cq, 1)[0]
            angle = abs(math.degrees(math.atan(slope)))
    if angle is None and L - 2 * hl / 3 >= 10:
        # Short: the head's centre of coverage off the axis, seen from the
        # base, where the whole head is the colour over white or the grid.
        plain = membership(win, a["colour"], [WHITE, GRID])
        white = (np.abs(win - 255).max(axis=-1) <= 2) | (np.abs(win - 227).max(axis=-1) <= 2)
        head = (s >= L - hl) & (s <= L + 1.5) & (np.abs(q) <= hw + 1.5)
        if (((plain >= 0.02) | white) & ~M)[head].all():
            wt = np.where(white, 0, plain)[head]
            if wt.sum() > 0:
                off = (q[head] * wt).sum() / wt.sum()
                at = (s[head] * wt).sum() / wt.sum()
                angle = abs(math.degrees(math.atan2(off, at)))
    return "ok", tip, angle, float(alpha.max())


def measure_all(pic, what, counts):
    """Measure every arrow of pic; fold the results into counts."""
    for i, a in enumerate(pic.arrows):
        status, tip, angle, solid = measure(pic, i)
        counts["all"] += 1
        if status != "ok":
            counts[status] += 1
            continue
        counts["ok"] += 1
        bad = abs(tip) > 1.5 or (angle is not None and angle > 1) or solid < 0.6
        counts["worst_tip"] = max(counts["worst_tip"], abs(tip))
        if angle is not None:
            counts["angles"] += 1
            counts["worst_angle"] = max(counts["worst_angle"], angle)
        if bad:
            counts["bad"].append("%s %s %s t=%.4g: tip %+.2f px, shaft %s deg, colour %.2f" % (
                what, a["series"], a["kind"], a["t"], tip,
                "-" if angle is None else "%.2f" % angle, solid))


def new_counts():
    return dict(all=0, ok=0, clipped=0, crowded=0, angles=0, worst_tip=0.0, worst_angle=0.0,
                bad=[])


def report_counts(what, c, need):
    for line in c["bad"][:6]:
        print("     " + line)
    check(not c["bad"] and c["ok"] >= need * (c["all"] - c["clipped"]),
          "%s pixels: %d of %d arrows measured (%d crowded, %d clipped), tip within %.2f px "
          "of the length, direction (%d) within %.2f deg%s" % (
              what, c["ok"], c["all"], c["crowded"], c["clipped"], c["worst_tip"], c["angles"],
              c["worst_angle"], "" if not c["bad"] else ", %d off" % len(c["bad"])))


def picture_of(it, path, sp):
    panel = it["panels"][MAIN[it["task"]]]
    pic = Picture(path, sp, panel["plot_px"], [s["color"] for s in it["series"]])
    for p in it["panels"]:
        if "legend_px" in p:
            pic.boxes.append(p["legend_px"])
    pic.boxes += [t["box"] for t in it["texts"]]
    if it.get("clock"):
        pic.boxes.append(it["clock"]["box_px"])
    pic.discs += [(m["px"], m["r"], None) for m in it["markers"]]
    # An annotation's leader: from its box to the nearest marker.
    for t in it["texts"]:
        if t["role"] != "annotation" or not it["markers"]:
            continue
        bl, bt, br, bb = t["box"]
        mk = min(it["markers"], key=lambda m: math.hypot(
            m["px"][0] - min(max(m["px"][0], bl), br), m["px"][1] - min(max(m["px"][1], bt), bb)))
        mx, my = mk["px"]
        pic.curves.append((np.array([[min(max(mx, bl), br), min(max(my, bt), bb)], [mx, my]]),
                           1.5, None))
    return pic


def add_curves(pic, it, models):
    """The arrowed paths' curves (from the equations), in their colours."""
    panel = it["panels"][MAIN[it["task"]]]
    colour = {s["label"]: (s["color"], s["width_px"]) for s in it["series"]}
    for name, f in models.items():
        pts = np.array([to_px(panel, *f.state(t)[:2]) for t in np.linspace(0, f.T, 600)])
        pic.curves.append((pts, colour[name][1] / 2, colour[name][0]))


# ---- 1, 2: figures ---------------------------------------------------------

def size_keys(size, task):
    if size == "85mm":
        # Tall enough for tasks 9 and 11 to fit every text (no warning).
        return "width = 85mm\nheight = %s\nfont_size = 8\ndpi = 300\n" % {
            2: "60mm", 9: "180mm", 11: "195mm"}[task]
    return "width = 1600\nheight = 1000\n"


FONT_PT = {"85mm": 8, "1600px": 11.5}
SETS = {"all": "velocity, components, acceleration, forces", "velocity": "velocity",
        "components": "components", "acceleration": "acceleration", "forces": "forces"}
MARKS = {"t2_marks": (2, "velocity, components", 0.2), "t9_marks": (9, "velocity, forces", 0.25)}


def check_numbers(what, it, models, kinds, t_of, tol_mag):
    """Summary arrows against the equations' (1.); returns the expected."""
    panel = it["panels"][MAIN[it["task"]]]
    scales = it["vectors"]["scales"]
    exp = arrows_at(models, kinds, panel, scales, t_of)
    got = {}
    for a in it["vectors"]["arrows"]:
        got.setdefault((a["series"], a["kind"]), []).append(a)
    want = {}
    for a in exp:
        want.setdefault((a["series"], a["kind"]), []).append(a)
    check(sorted(got) == sorted(want) and
          all(len(got[k]) == len(want[k]) for k in want),
          "%s: arrows %s as the equations' %s" % (
              what, {"%s/%s" % k: len(v) for k, v in sorted(got.items())},
              {"%s/%s" % k: len(v) for k, v in sorted(want.items())}))
    worst = dict(t=0.0, base=0.0, angle=0.0, length=0.0, mag=0.0)
    for key in want:
        for e, g in zip(want[key], sorted(got.get(key, []), key=lambda a: a["t"])):
            T = models[e["series"]].T
            worst["t"] = max(worst["t"], abs(g["t"] - e["t"]) / T)
            worst["base"] = max(worst["base"], math.hypot(g["from_px"][0] - e["base"][0],
                                                          g["from_px"][1] - e["base"][1]))
            gx, gy = g["to_px"][0] - g["from_px"][0], g["to_px"][1] - g["from_px"][1]
            ang = math.degrees(abs(math.atan2(gx * e["d"][1] - gy * e["d"][0],
                                              gx * e["d"][0] + gy * e["d"][1])))
            worst["angle"] = max(worst["angle"], ang)
            worst["length"] = max(worst["length"], abs(math.hypot(gx, gy) - e["L"]))
            worst["mag"] = max(worst["mag"], abs(g["magnitude"] - e["mag"]) / e["mag"])
    check(worst["t"] <= 1e-7 and worst["base"] <= 0.5 and worst["angle"] <= 1 and
          worst["length"] <= 1 and worst["mag"] <= tol_mag,
          "%s: %d arrows, t within %.1e T, base %.3f px, direction %.4f deg, length %.4f px, "
          "magnitude %.1e relative" % (what, len(exp), worst["t"], worst["base"],
                                       worst["angle"], worst["length"], worst["mag"]))
    return exp


def check_scales(what, it, models, kinds):
    """Each scale's value and longest arrow over the paths (4.)."""
    panel = it["panels"][MAIN[it["task"]]]
    l, t, r, b = panel["plot_px"]
    want = math.sqrt((r - l) * (b - t)) / 6
    most = {}
    for f in models.values():
        for tt in np.linspace(0, f.T, 2001):
            st = f.state(tt)
            for kind in f.kinds(kinds):
                sc = SCALE[kind]
                most[sc] = max(most.get(sc, 0), math.hypot(*f.vector(kind, st)))
    scales = it["vectors"]["scales"]
    check(sorted(scales) == sorted(most), "%s: scales %s for the kinds drawn" % (
        what, sorted(scales)))
    for sc, mx in sorted(most.items()):
        s = scales.get(sc)
        if not s:
            continue
        mant = s["value"] / 10 ** math.floor(math.log10(s["value"]) + 1e-12)
        longest = s["px_per_unit"] * mx
        check(min(abs(mant - n) for n in NICE) < 1e-9 and want / 3 <= longest <= 1.05 * want,
              "%s %s scale: %g %s, longest arrow %.1f px = %.2f of sqrt(w h)/6 = %.1f px" % (
                  what, sc, s["value"], s["unit"], longest, longest / want, want))


def sample_length(alpha, kind, L, sp):
    """A horizontal arrow's length in a window of its coverage: from the
    shaft's first column (less its uncovered part) to the tip, the last
    column's ink being the head's triangle over delta px: hw delta^2 / hl."""
    cols = np.nonzero((alpha >= 0.25).any(axis=0))[0]
    if len(cols) < 10:
        return None
    r = int(np.argmax(alpha[:, cols[0] + 2:cols[0] + 10].sum(axis=1)))
    c0 = cols[0]
    core = np.median(alpha[r, c0 + 2:c0 + 10])
    start = c0 + 1 - min(alpha[r, c0] / core, 1.0) if alpha[r, c0] > 0.02 else c0 + 1
    if alpha[r, c0 - 1] > 0.02:
        start = c0 - alpha[r, c0 - 1] / core
    ink = alpha.sum(axis=0)
    c2 = int(np.nonzero(ink >= 0.02)[0][-1])
    hl, hw = geometry(L, width_of(kind, sp), sp)
    return c2 + min(math.sqrt(ink[c2] * hl / hw), 1.0) - start


def check_legend(what, it, img, sp):
    """The legend's arrow samples: value x px_per_unit long (4.)."""
    scales = it["vectors"]["scales"]
    first = {"Velocity": "velocity", "Components": "vx", "Acceleration": "acceleration",
             "Weight": "weight", "Drag": "drag"}
    box = [p["legend_px"] for p in it["panels"] if "legend_px" in p]
    texts = [t for t in it["texts"] if t["role"] == "legend"]
    sample = {s["value"] * s["px_per_unit"] for s in scales.values()}
    L = min(sample)
    check(max(sample) - L < 1e-9, "%s: every scale bar %.2f px (value x px_per_unit)" % (
        what, L))
    measured = []
    for tx in texts:
        word = tx["text"].split(" ")[0]
        if word not in first or not box:
            continue
        kind = first[word]
        bl, bt, br, bb = [bx for bx in box if bx[0] <= tx["box"][0] <= bx[2] and
                          bx[1] <= tx["box"][1] <= bx[3]][0]
        x1 = tx["box"][0] - 1
        x0 = max(bl + 4, x1 - int(2 * L) - 10)
        y0, y1 = max(tx["box"][1], bt + 4), min(tx["box"][3] + 1, bb - 4)
        alpha = membership(img[y0:y1, x0:x1], COLOUR[kind], [WHITE])
        measured.append((word, sample_length(alpha, kind, L, sp)))
    ok = measured and all(m[1] is not None and abs(m[1] - L) <= 1 for m in measured)
    check(ok, "%s: legend samples %s px long, the scale bar %.2f px" % (
        what, ", ".join("%s %s" % (m[0], "-" if m[1] is None else "%.2f" % m[1])
                        for m in measured), L))


def check_figures(tmp):
    for size in ("85mm", "1600px"):
        text = ""
        for task in (2, 9, 11):
            for name, words in SETS.items():
                text += "[figure t%d_%s]\ntask = %d\nvectors = %s\ncsv = on\n%s\n" % (
                    task, name, task, words, size_keys(size, task))
        for name, (task, words, step) in MARKS.items():
            text += "[figure %s]\ntask = %d\nvectors = %s\ntime_marks = %g\n%s\n" % (
                name, task, words, step, size_keys(size, task))
        text += "[figure t2_labels]\ntask = 2\nvectors = %s\nvector_labels = on\n%s\n" % (
            SETS["all"], size_keys(size, 2))
        scene = "fig" + size
        _, got = run(tmp, scene, text)
        folder = os.path.join(tmp, "out", scene)
        for task in (2, 9, 11):
            single = new_counts()
            names = ["t%d_%s" % (task, s) for s in SETS] + \
                [m for m in MARKS if MARKS[m][0] == task] + (["t2_labels"] if task == 2 else [])
            for iname in names:
                name = iname.split("_", 1)[1]
                it = got[iname]
                what = "%s %s" % (size, iname)
                sp = it["font_px"] / FONT_PT[size]
                models = models_of(it)
                if iname in MARKS:
                    words, step = MARKS[iname][1], MARKS[iname][2]
                    t_of = mark_times(step)
                elif iname == "t2_labels":
                    words, t_of = SETS["all"], five_times
                else:
                    words, t_of = SETS[name], five_times
                kinds = sum((WORDS[w.strip()] for w in words.split(",")), [])
                exp = check_numbers(what, it, models, kinds, t_of, MAG_TOL)
                if name == "all":
                    check_scales(what, it, models, kinds)
                    if task == 11:
                        check_planet_csv(what, it, folder, models["altitude"])
                if iname == "t2_labels":
                    check_labels(what, it)
                    continue
                pic = picture_of(it, os.path.join(folder, iname + ".png"), sp)
                pic.arrows = exp
                add_curves(pic, it, models)
                counts = new_counts()
                measure_all(pic, what, counts)
                if name == "all" or iname in MARKS:
                    report_counts(what, counts, 0)
                else:
                    for k in ("all", "ok", "clipped", "crowded", "angles"):
                        single[k] += counts[k]
                    single["worst_tip"] = max(single["worst_tip"], counts["worst_tip"])
                    single["worst_angle"] = max(single["worst_angle"], counts["worst_angle"])
                    single["bad"] += counts["bad"]
                if name == "all":
                    check_legend(what, it, pic.img, sp)
            report_counts("%s t%d one kind a figure," % (size, task), single, 0.5)


def check_labels(what, it):
    """vector_labels: each label is some arrow's magnitude in its unit."""
    units = {"velocity": "m/s", "vx": "m/s", "vy": "m/s", "acceleration": "m/s²",
             "weight": "N", "drag": "N"}
    arrows = it["vectors"]["arrows"]
    labels = [t["text"] for t in it["texts"] if t["role"] == "vector_label"]
    bad = []
    for lab in labels:
        mt = re.match(r"^([0-9.]+) (\S+)$", lab)
        if not mt:
            bad.append(lab)
            continue
        v, unit = float(mt.group(1)), mt.group(2)
        digits = len(mt.group(1).replace(".", "").lstrip("0"))
        if not any(units[a["kind"]] == unit and
                   abs(a["magnitude"] - v) <= 0.51 * 10 ** (math.floor(math.log10(v)) -
                                                           digits + 1)
                   for a in arrows):
            bad.append(lab)
    check(labels and not bad and len(labels) <= len(arrows),
          "%s: %d labels of %d arrows, each an arrow's magnitude%s" % (
              what, len(labels), len(arrows), ": not %s" % bad if bad else ""))


def check_planet_csv(what, it, folder, planet):
    """Task 11's reference against apogee's own path: the CSV's altitude
    series within 1e-6 of the flight integrated here, and its velocity by
    finite differences (a quartic through 7 samples) at each arrow's time
    within 1e-6 of the reference's."""
    rows = [r for r in csv.reader(l for l in open(os.path.join(folder, it["name"] + ".csv"))
                                  if not l.startswith("#"))][1:]
    a = np.array([[float(v) for v in r[2:]] for r in rows if r[0] == "altitude"])
    scale = np.abs(a[:, 1:]).max()
    dev = max(max(abs(x - planet.state(t)[0]), abs(y - planet.state(t)[1]))
              for t, x, y in a[::50])
    check(dev <= 1e-6 * scale and abs(a[-1, 0] - planet.T) <= 1e-7 * planet.T,
          "%s: the CSV's altitude path within %.1e of the flight integrated here (T %.9g vs "
          "%.9g s)" % (what, dev / scale, a[-1, 0], planet.T))
    worst = 0.0
    for t in five_times(planet):
        k = int(np.searchsorted(a[:, 0], t))
        sl = slice(max(k - 3, 0), min(k + 4, len(a)))
        tt = a[sl, 0] - t
        fd = [np.polyval(np.polyder(np.polyfit(tt, a[sl, c], 4)), 0) for c in (1, 2)]
        st = planet.state(t)
        worst = max(worst, math.hypot(fd[0] - st[2], fd[1] - st[3]) / math.hypot(st[2], st[3]))
    check(worst <= 1e-6, "%s: d(ground, altitude)/dt from the CSV within %.1e of the "
          "reference" % (what, worst))


# ---- 3: frames -------------------------------------------------------------

ANIMS = {"va": "velocity, acceleration", "c": "components", "f": "forces"}


def check_frames(tmp):
    for size in ("85mm", "1600px"):
        text = ""
        for task in (2, 9, 11):
            for name, words in ANIMS.items():
                text += "[animation a%d_%s]\ntask = %d\nvectors = %s\nframes = 16\n%s\n" % (
                    task, name, task, words, size_keys(size, task))
        scene = "anim" + size
        _, got = run(tmp, scene, text)
        folder = os.path.join(tmp, "out", scene)
        for task in (2, 9, 11):
            counts = new_counts()
            for name, words in ANIMS.items():
                it = got["a%d_%s" % (task, name)]
                sp = it["font_px"] / FONT_PT[size]
                models = models_of(it)
                kinds = sum((WORDS[w.strip()] for w in words.split(",")), [])
                panel = it["panels"][MAIN[task]]
                scales = it["vectors"]["scales"]
                check(it["vectors"]["arrows"] == [] and it["frames"] == 16 and
                      abs(it["frame_dt"] * 15 - it["t_end"]) <= 1e-9 * it["t_end"] and
                      abs(it["t_end"] - max(f.T for f in models.values())) <=
                      1e-7 * it["t_end"],
                      "%s a%d_%s: no arrows listed, 16 frames %.6g s apart to t_end %.9g s "
                      "(the longest flight %.9g s)" % (
                          size, task, name, it["frame_dt"], it["t_end"],
                          max(f.T for f in models.values())))
                colour = {s["label"]: s["color"] for s in it["series"]}
                for k in range(1, 15):
                    tau = k * it["frame_dt"]
                    pic = picture_of(it, os.path.join(folder, it["name"],
                                                      "frame_%05d.png" % k), sp)
                    pic.arrows = arrows_at(models, kinds, panel, scales,
                                           lambda f: [min(tau, f.T)])
                    add_curves(pic, it, models)
                    pic.tip_on_curves = True
                    for sname, f in models.items():
                        pic.discs.append((to_px(panel, *f.state(min(tau, f.T))[:2]),
                                          6.7 * sp, colour[sname]))
                    measure_all(pic, "%s a%d_%s frame %d" % (size, task, name, k), counts)
            report_counts("%s task %d frames" % (size, task), counts, 0.5)


# ---- 4: extremes -----------------------------------------------------------

def check_extremes(tmp):
    cases = {"u05": (2, "u = 0.5\ntheta = 45\nh = 0"), "u3000": (2, "u = 3000\ntheta = 30"),
             "heavy": (2, "m = 100\nu = 40"), "strong": (9, "cd = 1\nrho = 1.2\nA = 0.05\n"
                                                             "m = 0.1\nu = 60\ntheta = 50")}
    for size in ("85mm", "1600px"):
        text = ""
        for name, (task, keys) in cases.items():
            text += "[figure %s]\ntask = %d\n%s\nvectors = %s\n%s\n" % (
                name, task, keys, SETS["all"], size_keys(size, task))
        scene = "ext" + size
        _, got = run(tmp, scene, text)
        folder = os.path.join(tmp, "out", scene)
        kinds = ORDER
        for name in cases:
            it = got[name]
            what = "%s %s" % (size, name)
            models = models_of(it)
            exp = check_numbers(what, it, models, kinds, five_times, MAG_TOL)
            check_scales(what, it, models, kinds)
            sp = it["font_px"] / FONT_PT[size]
            pic = picture_of(it, os.path.join(folder, name + ".png"), sp)
            pic.arrows = exp
            add_curves(pic, it, models)
            counts = new_counts()
            measure_all(pic, what, counts)
            report_counts(what, counts, 0)


# ---- 5: errors and warnings --------------------------------------------------

def check_errors(tmp):
    r, _ = run(tmp, "bad", "[figure f]\ntask = 2\nvectors = velocity, bogus\n", expect=2)
    check(r.returncode == 2 and "bad.ini:3" in r.stderr and "vectors" in r.stderr and
          "bogus" in r.stderr, "vectors = bogus: exit %d, %s" % (r.returncode,
                                                                 r.stderr.strip()))
    r, got = run(tmp, "nomass", "[figure f]\ntask = 3\nvectors = forces\n")
    arrows = (got["f"].get("vectors") or {}).get("arrows", [])
    check(r.returncode == 0 and "forces" in r.stderr and "warning" in r.stderr and
          not arrows, "task 3, vectors = forces: rendered, no arrows, warned: %s" %
          r.stderr.strip())
    check(re.search(r"\bmass\b|\bm\b", r.stderr) is not None,
          "task 3, vectors = forces: the warning says the task has no mass")
    r, _ = run(tmp, "nomass", "[figure f]\ntask = 3\nvectors = forces\n",
               extra=("--strict",), expect=1)
    check(r.returncode == 1, "task 3, vectors = forces, --strict: exit %d" % r.returncode)
    _, got = run(tmp, "off", "[figure f]\ntask = 2\nvectors = off\n")
    check(not (got["f"].get("vectors") or {}).get("arrows") and
          not any(l.startswith(("Velocity", "Weight")) for l in got["f"]["legend"]),
          "vectors = off: no arrows, no legend entry")


def body(tmp):
    check_figures(tmp)
    check_frames(tmp)
    check_extremes(tmp)
    check_errors(tmp)


run_main("apogee-vectors-", body)
