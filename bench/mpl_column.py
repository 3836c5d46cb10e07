#!/usr/bin/python3
"""Tasks 2, 3, 5, 8 and 9 drawn with matplotlib the way a careful author would for
an 85 mm journal column: figsize 85 mm wide (85x60 mm for tasks 2 and 5,
85x110 mm for the five panels of task 9), 300 dpi, 8 pt DejaVu Sans,
constrained_layout, matplotlib's default line widths and marker sizes. The
content is that of apogee's figures (docs/tasks.md "Figure:" lines); the physics
is computed here with numpy from docs/tasks.md, independently of apogee. Used to
compare how apogee's small-format layout looks against matplotlib's.

usage: /usr/bin/python3 bench/mpl_column.py OUTDIR [HEIGHT_MM]
       -> OUTDIR/task2.png, task3.png, task5.png, task8.png, task9.png
       (HEIGHT_MM: every figure that tall, e.g. 60 for bench/column_share.py)
"""
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common as C  # noqa: E402  (task defaults, apogee's Okabe-Ito palette)

MM = 1 / 25.4
WIDTH = 85 * MM
DPI = 300
plt.rcParams.update({"font.size": 8, "font.family": "DejaVu Sans",
                     "figure.constrained_layout.use": True,
                     "axes.grid": True, "grid.alpha": 0.3,
                     "axes.titlesize": "medium",    # panel titles no larger than the figure's
                     "savefig.dpi": DPI})
XL, YL = "Horizontal distance $x$ (m)", "Height $y$ (m)"


HEIGHT = None   # mm: every figure this tall (the command line's HEIGHT_MM)


def new_fig(height_mm):
    return plt.figure(figsize=(WIDTH, (HEIGHT or height_mm) * MM), dpi=DPI)


def title(fig, head, *params, ax=None):
    """The figure's title, then its inputs on lines of their own: one line of
    both does not fit 85 mm at 8 pt, and constrained_layout never wraps or
    shrinks a title (a line too long is cut off at the figure's edge). With
    ax, the inputs are that axes' title in smaller type."""
    if ax is None:
        fig.suptitle("\n".join((head,) + params), fontsize="medium", linespacing=1.3)
    else:
        fig.suptitle(head, fontsize="medium")
        ax.set_title("\n".join(params), fontsize="small")


def parabola(u, th, h, g, n=400):
    """y(x) of a drag-free launch from (0, h), from 0 to its landing."""
    s, c = math.sin(th), math.cos(th)
    R = u * u / g * (s * c + c * math.sqrt(s * s + 2 * g * h / (u * u)))
    x = np.linspace(0, R, n)
    return x, h + x * math.tan(th) - g * x * x / (2 * u * u * c * c)


# ------------------------------------------------------------------ task 2
def task2():
    p = C.DEFAULTS["analytic"]
    u, th, h, g = p["u"], math.radians(p["theta"]), p["h"], p["g"]
    s, c = math.sin(th), math.cos(th)
    R = u * u / g * (s * c + c * math.sqrt(s * s + 2 * g * h / (u * u)))
    T = R / (u * c)
    xa, ya = u * u * s * c / g, h + u * u * s * s / (2 * g)
    x = np.linspace(0, R, int(p["points"]))          # equally spaced x array
    y = h + x * math.tan(th) - g * x * x / (2 * u * u * c * c)

    fig = new_fig(60)
    ax = fig.add_subplot()
    ax.plot(x, y, color=C.BLUE, label="Trajectory")
    ax.plot([xa], [ya], "o", color=C.VERMILLION, label=f"Apogee ({xa:.2f}, {ya:.2f}) m")
    ax.plot([R], [0], "D", color=C.GREEN, clip_on=False,
            label=f"Range $R$ = {R:.2f} m ($T$ = {T:.2f} s)")
    # under the apogee: 'best' ignores text, and puts the legend above the curve
    ax.annotate(f"({xa:.2f}, {ya:.2f}) m", (xa, ya), textcoords="offset points",
                xytext=(0, -6), ha="center", va="top")
    ax.annotate(f"$R$ = {R:.2f} m", (R, 0), textcoords="offset points",
                xytext=(-5, 4), ha="right", va="bottom")
    ax.set(xlabel=XL, ylabel=YL, xlim=(0, None), ylim=(0, ya * 1.65))   # headroom for the legend
    title(fig, "Task 2: exact trajectory and apogee",
          f"$u$ = {u:g} m/s, $\\theta$ = {p['theta']:g}°, $h$ = {h:g} m, $g$ = {g:g} m/s²", ax=ax)
    ax.legend(loc="best")
    return fig


def through(X, Y, u, h, g):
    """Launches from (0, h) through (X, Y): the least speed and its angle,
    and at speed u the low and high angles (None, None when out of reach);
    tan(theta) = (u^2 -/+ sqrt(disc)) / (g X), the low root without
    cancellation."""
    Yp = Y - h
    umin = math.sqrt(g * (Yp + math.sqrt(X * X + Yp * Yp)))
    tmin = math.atan(umin * umin / (g * X))
    disc = u ** 4 - g * (g * X * X + 2 * Yp * u * u)
    if disc < 0:
        return umin, tmin, None, None
    lo = math.atan((g * X * X + 2 * Yp * u * u) / (X * (u * u + math.sqrt(disc))))
    hi = math.atan((u * u + math.sqrt(disc)) / (g * X))
    return umin, tmin, lo, hi


# ------------------------------------------------------------------ task 3
def task3():
    p = C.DEFAULTS["target"]
    X, Y, u, h, g = p["X"], p["Y"], p["u"], p["h"], p["g"]
    umin, tmin, lo, hi = through(X, Y, u, h, g)
    fig = new_fig(60)
    ax = fig.add_subplot()
    if lo is not None:
        for th, col, name in ((lo, C.BLUE, "Low ball"), (hi, C.VERMILLION, "High ball")):
            T = X / (u * math.cos(th))
            ax.plot(*parabola(u, th, h, g), color=col,
                    label=f"{name}: $\\theta$ = {math.degrees(th):.2f}°, $T$ = {T:.2f} s")
    Tm = X / (umin * math.cos(tmin))
    ax.plot(*parabola(umin, tmin, h, g), "--", color=C.GREEN,
            label=f"Min speed: {math.degrees(tmin):.2f}°, {umin:.1f} m/s, $T$ = {Tm:.2f} s")
    ax.plot([X], [Y], "*", color=C.BLACK, ms=9, label=f"Target ({X:g}, {Y:g}) m")
    ax.set(xlabel=XL, ylabel=YL, xlim=(0, None), ylim=(0, None))
    title(fig, "Task 3: through a fixed point (X, Y)",
          f"$X$ = {X:g} m, $Y$ = {Y:g} m, $u$ = {u:g} m/s, $h$ = {h:g} m", ax=ax)
    ax.legend(loc="best")
    return fig


# ------------------------------------------------------------------ task 8
def task8():
    p = C.DEFAULTS["bounce"]
    t, x, y, ct, cx = C.bounce_path(p["u"], p["theta"], p["h"], p["g"], p["e"],
                                    int(p["bounces"]), p["dt"])
    fig = new_fig(60)
    ax = fig.add_subplot()
    ax.plot(x, y, color=C.BLUE, label=f"Path: $e$ = {p['e']:g}, {int(p['bounces'])} rebounds")
    ax.plot(cx, np.zeros_like(cx), "o", color=C.VERMILLION, clip_on=False,
            label=f"Contacts: {len(ct)}, the last at $t$ = {ct[-1]:.3f} s")
    ax.set(xlabel=XL, ylabel=YL, xlim=(0, None), ylim=(0, None))
    title(fig, "Task 8: bouncing ball",
          f"$u$ = {p['u']:g} m/s, $\\theta$ = {p['theta']:g}°, $h$ = {p['h']:g} m, "
          f"$e$ = {p['e']:g}", ax=ax)
    ax.legend(loc="best")
    return fig


# ------------------------------------------------------------------ task 5
def task5():
    p = C.DEFAULTS["envelope"]
    X, Y, u, h, g = p["X"], p["Y"], p["u"], p["h"], p["g"]
    umin, tmin, lo, hi = through(X, Y, u, h, g)
    tmax = math.asin(1 / math.sqrt(2 + 2 * g * h / (u * u)))
    Rmax = u / g * math.sqrt(u * u + 2 * g * h)
    xb = np.linspace(0, Rmax, 600)
    yb = h + u * u / (2 * g) - g * xb * xb / (2 * u * u)

    fig = new_fig(60)
    ax = fig.add_subplot()
    ax.fill_between(xb, 0, yb, color=C.SKY, alpha=0.17, lw=0, label=f"Reachable at {u:g} m/s")
    ax.plot(xb, yb, "--", color=C.BLACK, label="Bounding parabola")
    ax.plot(*parabola(u, tmax, h, g), color=C.GREEN,
            label=f"Max range: {math.degrees(tmax):.4g}°, {Rmax:.0f} m")
    if lo is not None:
        ax.plot(*parabola(u, hi, h, g), color=C.VERMILLION, label=f"High ball: {math.degrees(hi):.2f}°")
        ax.plot(*parabola(u, lo, h, g), color=C.BLUE, label=f"Low ball: {math.degrees(lo):.2f}°")
    ax.plot(*parabola(umin, tmin, h, g), color=C.ORANGE,
            label=f"Min speed: {math.degrees(tmin):.2f}°, {umin:.1f} m/s")
    ax.plot([0], [h], "o", color=C.BLACK, clip_on=False, label=f"Launch (0, {h:g}) m")
    ax.plot([X], [Y], "*", color=C.BLACK, ms=9, label=f"Target ({X:g}, {Y:g}) m")
    ax.set(xlabel=XL, ylabel=YL, xlim=(0, Rmax * 1.02), ylim=(0, yb[0] * 1.05))
    title(fig, "Task 5: the bounding parabola",
          f"target $X$ = {X:g} m, $Y$ = {Y:g} m",
          f"$u$ = {u:g} m/s, $h$ = {h:g} m, $g$ = {g:g} m/s²", ax=ax)
    # Seven entries have no free corner in a 60 mm plot, so 'best' lays them
    # over curves; a legend outside the axes (bbox_to_anchor) is not fitted by
    # matplotlib 3.6's constrained_layout and gets cut off at the bottom.
    ax.legend(loc="best")
    return fig


# ------------------------------------------------------------------ task 9
def verlet_drag(u, th, h, g, k, dt):
    """Velocity Verlet with quadratic drag (a = -k|v|v - g ŷ) and the usual
    predictor for the velocity-dependent force (each step starts from the
    acceleration at its corrected velocity); the landing is placed on the
    step's own quadratic in position (linear in velocity).
    Returns arrays t, x, y, vx, vy."""
    def acc(vx, vy):
        v = math.hypot(vx, vy)
        return -k * v * vx, -g - k * v * vy

    t, x, y, vx, vy = 0.0, 0.0, h, u * math.cos(th), u * math.sin(th)
    ax_, ay_ = acc(vx, vy)
    out = [(t, x, y, vx, vy)]
    while True:
        xn = x + vx * dt + 0.5 * ax_ * dt * dt
        yn = y + vy * dt + 0.5 * ay_ * dt * dt
        bx, by = acc(vx + ax_ * dt, vy + ay_ * dt)
        vxn = vx + 0.5 * (ax_ + bx) * dt
        vyn = vy + 0.5 * (ay_ + by) * dt
        if yn <= 0:
            # smallest tau in (0, dt] with y + vy tau + ay tau^2 / 2 = 0
            qa, qb, qc = 0.5 * ay_, vy, y
            if qa == 0:
                tau = -qc / qb
            else:
                d = math.sqrt(max(0.0, qb * qb - 4 * qa * qc))
                q = -0.5 * (qb + math.copysign(d, qb))
                roots = [r for r in (q / qa, qc / q if q else -1.0) if 0 <= r <= dt * (1 + 1e-12)]
                tau = min(roots) if roots else dt
            f = tau / dt
            out.append((t + tau, x + vx * tau + 0.5 * ax_ * tau * tau, 0.0,
                        vx + f * (vxn - vx), vy + f * (vyn - vy)))
            break
        t, x, y, vx, vy = t + dt, xn, yn, vxn, vyn
        ax_, ay_ = acc(vx, vy)       # at the corrected velocity, not the predicted one
        out.append((t, x, y, vx, vy))
    return np.array(out).T


def task9():
    p = C.DEFAULTS["drag"]
    u, th, h, g, dt = p["u"], math.radians(p["theta"]), p["h"], p["g"], p["dt"]
    k = p["cd"] * p["rho"] * p["A"] / (2 * p["m"])
    D = verlet_drag(u, th, h, g, k, dt)
    F = verlet_drag(u, th, h, g, 0.0, dt)
    # apogee: where v_y falls through zero inside its step (v_y linear there,
    # position on the step's quadratic)
    j = int(np.argmax(D[4] <= 0)) - 1
    tau = dt * D[4][j] / (D[4][j] - D[4][j + 1])
    v = math.hypot(D[3][j], D[4][j])
    xap = D[1][j] + D[3][j] * tau - 0.5 * k * v * D[3][j] * tau * tau
    yap = D[2][j] + D[4][j] * tau - 0.5 * (g + k * v * D[4][j]) * tau * tau

    fig = new_fig(110)
    # y(x) across the top, where its long x axis has room; the four time
    # series in a 2x2 grid under it
    axs = fig.subplot_mosaic([["yx", "yx"], ["yt", "v"], ["vx", "vy"]],
                             gridspec_kw={"height_ratios": [1.3, 1, 1]})
    TL = "Time $t$ (s)"
    panels = [("yx", "Trajectory", XL, YL, 1, lambda A: A[2]),
              ("yt", "Height", TL, YL, 0, lambda A: A[2]),
              ("v", "Speed", TL, "$|v|$ (m/s)", 0, lambda A: np.hypot(A[3], A[4])),
              ("vx", "Horizontal velocity", TL, "$v_x$ (m/s)", 0, lambda A: A[3]),
              ("vy", "Vertical velocity", TL, "$v_y$ (m/s)", 0, lambda A: A[4])]
    for key, name, xl, yl, i, col in panels:
        ax = axs[key]
        ax.plot(F[i], col(F), "--", color=C.ORANGE, label="Without drag")
        ax.plot(D[i], col(D), color=C.BLUE, label="With drag")
        ax.set(title=name, xlabel=xl, ylabel=yl, xlim=(0, None))
        if key in ("yt", "v", "vx"):
            ax.set_ylim(0, None)
    # the numbers go in the titles: legend entries carrying them are as wide
    # as the panel, and 'best' then has nowhere to put the legend
    axs["yx"].set_title(f"Trajectory: $R$ = {D[1][-1]:.2f} m with drag, {F[1][-1]:.2f} m without")
    axs["yt"].set_title(f"Height: $T$ = {D[0][-1]:.2f} s, {F[0][-1]:.2f} s")
    axs["yx"].plot([xap], [yap], "o", color=C.BLUE, ms=4, label="Apogee")
    axs["yx"].annotate(f"({xap:.2f}, {yap:.2f}) m", (xap, yap),
                       textcoords="offset points", xytext=(0, -5), ha="center", va="top",
                       fontsize="small")
    # one row: a three-row legend is over half the height of a panel this
    # short, and 'best' then finds no free corner
    axs["yx"].set_ylim(0, 1.45 * F[2].max())     # headroom for the legend
    axs["yx"].legend(loc="best", ncols=3, handlelength=1.6, columnspacing=1.0)
    title(fig, "Task 9: quadratic air resistance",
          f"$u$ = {u:g} m/s, $\\theta$ = {p['theta']:g}°, $h$ = {h:g} m, $g$ = {g:g} m/s²",
          f"$k = c_d \\rho A / 2m$ = {k:.4g} m$^{{-1}}$, Verlet, $\\Delta t$ = {dt:g} s")
    return fig


def main():
    global HEIGHT
    if len(sys.argv) not in (2, 3):
        sys.exit("usage: mpl_column.py OUTDIR [HEIGHT_MM]")
    out = sys.argv[1]
    HEIGHT = float(sys.argv[2]) if len(sys.argv) == 3 else None
    os.makedirs(out, exist_ok=True)
    for name, make in (("task2", task2), ("task3", task3), ("task5", task5),
                       ("task8", task8), ("task9", task9)):
        fig = make()
        fig.savefig(os.path.join(out, name + ".png"))
        plt.close(fig)


if __name__ == "__main__":
    main()
