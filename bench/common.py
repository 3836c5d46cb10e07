"""Shared by the matplotlib and gnuplot halves of the benchmark: the task
defaults (docs/tasks.md), the bench scene files (read with configparser, the same
files apogee renders) and the bouncing-ball path of task 8 in closed form.

Nothing here is timed except what the matplotlib scripts call while they run.
"""
import configparser
import math

import numpy as np

# Task keys and defaults, as in docs/tasks.md / `apogee --help`.
DEFAULTS = {
    "simple": dict(u=20, theta=45, h=2, g=9.81, dt=0.02),
    "analytic": dict(u=10, theta=42, h=1, g=9.81, points=2000),
    "target": dict(X=1000, Y=300, u=150, g=9.81, h=0),
    "maxrange": dict(u=10, theta=60, h=2, g=9.81),
    "envelope": dict(X=1000, Y=300, u=150, h=0, g=9.81),
    "arclength": dict(u=10, theta=60, h=2, g=9.81),
    "rangetime": dict(u=10, g=10, h=0, angles="30,45,60,70.5,78,85", t_end=2.5),
    "bounce": dict(u=5, theta=45, h=10, g=9.81, e=0.7, bounces=6, dt=0.01),
    "drag": dict(u=20, theta=30, h=2, g=9.81, cd=1, rho=1, A=0.007854, m=0.1, dt=0.01,
                 method="verlet"),
}
TASK_NAMES = list(DEFAULTS)          # index + 1 = task number
ITEM_KEYS = ("width", "height", "dpi", "tolerance", "font", "title")

# apogee's palette (Okabe-Ito), used by both tools so the figures look alike.
BLUE, VERMILLION, GREEN, ORANGE = "#0072B2", "#D55E00", "#009E73", "#E69F00"
SKY, PURPLE, BLACK, GREY = "#56B4E9", "#CC79A7", "#000000", "#999999"
CYCLE = [BLUE, VERMILLION, GREEN, ORANGE, SKY, PURPLE]


def load_items(path):
    """The [figure]/[animation] items of a scene file, in order, each a dict
    with 'kind', 'name', 'task' (its name), the task keys with defaults filled
    in, and width/height/dpi (from the item, [scene] or the default)."""
    cp = configparser.ConfigParser(inline_comment_prefixes=(";", "#"),
                                   comment_prefixes=(";", "#"), interpolation=None)
    cp.optionxform = str          # keys are case sensitive (X, Y, A)
    cp.read(path)
    scene = dict(width=1600, height=1000, dpi=100)
    if cp.has_section("scene"):
        scene.update({k: float(v) for k, v in cp["scene"].items()
                      if k in ("width", "height", "dpi")})
    items = []
    for sec in cp.sections():
        if sec == "scene":
            continue
        kind, name = sec.split(None, 1)
        raw = dict(cp[sec])
        task = raw.pop("task")
        task = TASK_NAMES[int(task) - 1] if task.isdigit() else task
        it = dict(DEFAULTS[task])
        it.update(kind=kind, name=name, task=task)
        it.update({k: scene[k] for k in ("width", "height", "dpi")})
        for k, v in raw.items():
            if k in ("angles", "method", "title", "font"):
                it[k] = v
            else:
                it[k] = float(v)
        it["width"], it["height"] = int(it["width"]), int(it["height"])
        if "bounces" in it:
            it["bounces"] = int(it["bounces"])
        items.append(it)
    return items


def bounce_path(u, theta, h, g, e, bounces, dt):
    """Task 8 in closed form (constant acceleration: Verlet is exact), sampled
    like the model: every dt from each leg's start, plus each exact contact.
    Returns (t, x, y, contact_t, contact_x)."""
    th = math.radians(theta)
    vx, vy, x0, y0, t0 = u * math.cos(th), u * math.sin(th), 0.0, h, 0.0
    want = bounces + 1 if e > 0 else 1
    ts, xs, ys, ct, cx = [], [], [], [], []
    for k in range(want):
        tau = (vy + math.sqrt(vy * vy + 2 * g * y0)) / g       # flight time of this leg
        n = int(math.floor(tau / dt))
        if n * dt >= tau:
            n -= 1
        s = np.arange(0 if k == 0 else 1, n + 1) * dt
        ts.append(t0 + s)
        xs.append(x0 + vx * s)
        ys.append(y0 + vy * s - 0.5 * g * s * s)
        t0 += tau
        x0 += vx * tau
        ct.append(t0)
        cx.append(x0)
        ts.append([t0]), xs.append([x0]), ys.append([0.0])
        vy = e * (g * tau - vy)          # -e times the arrival v_y
        y0 = 0.0
    return (np.concatenate(ts), np.concatenate(xs), np.concatenate(ys),
            np.array(ct), np.array(cx))


def bounce_ball(t, p, ct):
    """Ball position at time t, given the item's parameters p and the contact
    times ct: the leg's closed form."""
    th = math.radians(p["theta"])
    g, e = p["g"], p["e"]
    vx, vy, y0, t0 = p["u"] * math.cos(th), p["u"] * math.sin(th), p["h"], 0.0
    for c in ct:
        if t <= c:
            break
        tau = c - t0
        vy = e * (g * tau - vy)
        y0, t0 = 0.0, c
    s = t - t0
    return vx * t, max(0.0, y0 + vy * s - 0.5 * g * s * s)
