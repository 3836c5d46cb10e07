#!/usr/bin/python3
"""The static task figures of a scene file drawn with matplotlib (Agg), one
python process writing every PNG: what a student would script by hand.
Approximately apogee's content: the same curves, markers, legends, titles
and panels; the trajectories from the closed forms in docs/tasks.md (tasks 1, 8
and 9 stepped like the models).

usage: mpl_static.py SCENE.ini OUTDIR [EXT]   -> OUTDIR/NAME.EXT for every [figure NAME]
       (EXT png, the default, or pdf, svg, eps: savefig's vector backends)
"""
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common as C  # noqa: E402

plt.rcParams.update({"font.size": 12, "font.family": "DejaVu Sans", "axes.grid": True,
                     "grid.alpha": 0.3, "lines.linewidth": 1.9 * 100 / 72})
XL, YL = "Horizontal distance x (m)", "Height y (m)"
LW = 2.6
MS = 8.4


def rad(d):
    return d * math.pi / 180


def flight(u, th, h, g):
    """Range and flight time of a launch (closed forms)."""
    s, c = math.sin(th), math.cos(th)
    T = (u * s + math.sqrt(u * u * s * s + 2 * g * h)) / g
    return u * c * T, T


def path(u, th, h, g, n=1200):
    R, _ = flight(u, th, h, g)
    x = np.linspace(0, R, n)
    c = math.cos(th)
    return x, h + x * math.tan(th) - g * x * x / (2 * u * u * c * c)


def new_fig(p, title, ncols=1, nrows=1):
    dpi = p["dpi"]
    fig, axs = plt.subplots(nrows, ncols, figsize=(p["width"] / dpi, p["height"] / dpi),
                            dpi=dpi, squeeze=False)
    fig.suptitle(p.get("title", title), fontsize=15)
    return fig, axs


def title_of(head, p, keys):
    units = {"u": "m/s", "theta": "°", "h": "m", "g": "m/s²", "dt": "s", "X": "m", "Y": "m",
             "e": "", "cd": "", "rho": "kg/m³", "A": "m²", "m": "kg", "t_end": "s"}
    sym = {"theta": "θ", "dt": "Δt", "rho": "ρ"}
    parts = []
    for k in keys:
        u = units[k]
        parts.append(f"{sym.get(k, k)} = {p[k]:g}{'' if u in ('°', '') else ' '}{u}")
    return f"{head}  —  " + ", ".join(parts)


def fig_simple(p):
    u, th, h, g, dt = p["u"], rad(p["theta"]), p["h"], p["g"], p["dt"]
    vx, vy, x, y = u * math.cos(th), u * math.sin(th), 0.0, h
    xs, ys = [x], [y]
    while True:
        yn = y + vy * dt - 0.5 * g * dt * dt
        if yn <= 0:
            tau = (vy + math.sqrt(vy * vy + 2 * g * y)) / g
            xs.append(x + vx * tau), ys.append(0.0)
            break
        x, y, vy = x + vx * dt, yn, vy - g * dt
        xs.append(x), ys.append(y)
    steps = len(xs) - 1
    T = (steps - 1) * dt + tau
    R = xs[-1]
    fig, axs = new_fig(p, title_of("Task 1: fixed-step model", p, ["u", "theta", "h", "g", "dt"]))
    ax = axs[0, 0]
    ax.plot(xs, ys, "-o", color=C.BLUE, ms=4, lw=1.5,
            label=f"Fixed-step model: Δt = {dt:g} s, {steps} steps")
    ax.plot([0], [h], "s", color=C.GREEN, ms=MS, label=f"Launch (0, {h:g}) m", clip_on=False)
    ax.plot([R], [0], "D", color=C.VERMILLION, ms=MS, label=f"Landing: R = {R:.2f} m, T = {T:.2f} s",
            clip_on=False)
    ax.annotate(f"R = {R:.2f} m", (R, 0), textcoords="offset points", xytext=(-10, 10), ha="right")
    ax.set(xlabel=XL, ylabel=YL, xlim=(0, None), ylim=(0, None))
    ax.legend(loc="upper right")
    return fig


def fig_analytic(p):
    u, th, h, g = p["u"], rad(p["theta"]), p["h"], p["g"]
    s, c = math.sin(th), math.cos(th)
    R, T = flight(u, th, h, g)
    xa, ya = u * u * s * c / g, h + u * u * s * s / (2 * g)
    x = np.linspace(0, R, int(p["points"]))
    y = h + x * math.tan(th) - g * x * x / (2 * u * u * c * c)
    fig, axs = new_fig(p, title_of("Task 2: exact trajectory and apogee", p, ["u", "theta", "h", "g"]))
    ax = axs[0, 0]
    ax.plot(x, y, color=C.BLUE, lw=LW, label="Trajectory")
    ax.plot([xa], [ya], "o", color=C.VERMILLION, ms=MS, label=f"Apogee ({xa:.2f}, {ya:.2f}) m")
    ax.plot([R], [0], "D", color=C.GREEN, ms=MS, clip_on=False,
            label=f"Range R = {R:.2f} m (T = {T:.2f} s)")
    ax.annotate(f"({xa:.2f}, {ya:.2f}) m", (xa, ya), textcoords="offset points", xytext=(0, 10),
                ha="center")
    ax.set(xlabel=XL, ylabel=YL, xlim=(0, None), ylim=(0, None))
    ax.legend(loc="upper right")
    return fig


def target_solve(p):
    X, Y, u, g, h = p["X"], p["Y"], p["u"], p["g"], p["h"]
    Yp = Y - h
    umin = math.sqrt(g * (Yp + math.sqrt(X * X + Yp * Yp)))
    tmin = math.atan(umin * umin / (g * X))
    disc = u ** 4 - g * (g * X * X + 2 * Yp * u * u)
    if disc < 0:
        return umin, tmin, None, None
    lo = math.atan((u * u - math.sqrt(disc)) / (g * X))
    hi = math.atan((u * u + math.sqrt(disc)) / (g * X))
    return umin, tmin, lo, hi


def fig_target(p):
    X, Y, u, g, h = p["X"], p["Y"], p["u"], p["g"], p["h"]
    umin, tmin, lo, hi = target_solve(p)
    fig, axs = new_fig(p, title_of("Task 3: through a fixed point (X, Y)", p, ["X", "Y", "u", "h", "g"]))
    ax = axs[0, 0]
    if lo is not None:
        for th, col, name in ((lo, C.BLUE, "Low ball"), (hi, C.VERMILLION, "High ball")):
            ax.plot(*path(u, th, h, g), color=col, lw=LW,
                    label=f"{name}: θ = {math.degrees(th):.2f}°, T = {X / (u * math.cos(th)):.2f} s")
    else:
        ax.text(0.5, 0.5, f"out of reach at u = {u:g} m/s", transform=ax.transAxes)
    ax.plot(*path(umin, tmin, h, g), "--", color=C.GREEN, lw=LW,
            label=f"Minimum speed: θ = {math.degrees(tmin):.2f}°, u = {umin:.1f} m/s, "
                  f"T = {X / (umin * math.cos(tmin)):.2f} s")
    ax.plot([X], [Y], "*", color=C.BLACK, ms=16, label=f"Target ({X:g}, {Y:g}) m")
    ax.set(xlabel=XL, ylabel=YL, xlim=(0, None), ylim=(0, None))
    ax.legend(loc="upper right")
    return fig


def fig_maxrange(p):
    u, th, h, g = p["u"], rad(p["theta"]), p["h"], p["g"]
    R, _ = flight(u, th, h, g)
    tmax = math.asin(1 / math.sqrt(2 + 2 * g * h / (u * u)))
    Rmax = u / g * math.sqrt(u * u + 2 * g * h)
    fig, axs = new_fig(p, title_of("Task 4: a trajectory against the maximum-range one", p,
                                   ["u", "theta", "h", "g"]))
    ax = axs[0, 0]
    ax.plot(*path(u, th, h, g), color=C.BLUE, lw=LW, label=f"θ = {p['theta']:g}°: R = {R:.2f} m")
    ax.plot(*path(u, tmax, h, g), "--", color=C.VERMILLION, lw=LW,
            label=f"Maximum range: θ = {math.degrees(tmax):.2f}°, Rₘₐₓ = {Rmax:.2f} m")
    ax.plot([Rmax], [0], "D", color=C.VERMILLION, ms=MS, clip_on=False)
    ax.plot([R], [0], "o", color=C.BLUE, ms=MS, clip_on=False)
    ax.annotate(f"Rₘₐₓ = {Rmax:.2f} m", (Rmax, 0), textcoords="offset points", xytext=(-8, 10), ha="right")
    ax.annotate(f"R = {R:.2f} m", (R, 0), textcoords="offset points", xytext=(-8, 10), ha="right")
    ax.set(xlabel=XL, ylabel=YL, xlim=(0, None), ylim=(0, None))
    ax.legend(loc="upper right")
    return fig


def fig_envelope(p):
    X, Y, u, g, h = p["X"], p["Y"], p["u"], p["g"], p["h"]
    umin, tmin, lo, hi = target_solve(p)
    tmax = math.asin(1 / math.sqrt(2 + 2 * g * h / (u * u)))
    Rmax = u / g * math.sqrt(u * u + 2 * g * h)
    xb = np.linspace(0, Rmax, 800)
    yb = h + u * u / (2 * g) - g * xb * xb / (2 * u * u)
    fig, axs = new_fig(p, title_of("Task 5: the bounding parabola", p, ["X", "Y", "u", "h", "g"]))
    ax = axs[0, 0]
    ax.fill_between(xb, 0, yb, color=C.SKY, alpha=0.17, lw=0, label=f"Reachable at u = {u:g} m/s")
    ax.plot(xb, yb, "--", color=C.BLACK, lw=2, label="Bounding parabola")
    ax.plot(*path(u, tmax, h, g), color=C.GREEN, lw=LW,
            label=f"Maximum range: θ = {math.degrees(tmax):.4g}°, R = {Rmax:.0f} m")
    if lo is not None:
        ax.plot(*path(u, hi, h, g), color=C.VERMILLION, lw=LW, label=f"High ball: θ = {math.degrees(hi):.2f}°")
        ax.plot(*path(u, lo, h, g), color=C.BLUE, lw=LW, label=f"Low ball: θ = {math.degrees(lo):.2f}°")
    ax.plot(*path(umin, tmin, h, g), color=C.ORANGE, lw=1.8,
            label=f"Minimum speed: θ = {math.degrees(tmin):.2f}°, u = {umin:.1f} m/s")
    ax.plot([0], [h], "o", color=C.BLACK, ms=MS, clip_on=False, label=f"Launch (0, {h:g}) m")
    ax.plot([X], [Y], "*", color=C.BLACK, ms=16, label=f"Target ({X:g}, {Y:g}) m")
    ax.set(xlabel=XL, ylabel=YL, xlim=(0, None), ylim=(0, None))
    ax.legend(loc="upper right")
    return fig


def arclen(u, th, h, g):
    """Path length of a launch, vectorised over th (radians, 0 <= th < 90 deg)."""
    th = np.asarray(th, dtype=float)
    s, c = np.sin(th), np.cos(th)
    T = (u * s + np.sqrt(u * u * s * s + 2 * g * h)) / g
    R = u * c * T
    F = lambda z: (np.arcsinh(z) + z * np.sqrt(1 + z * z)) / 2  # noqa: E731
    z2 = np.tan(th) - g * R / (u * u * c * c)
    return u * u * c * c / g * (F(np.tan(th)) - F(z2)), R


def fig_arclength(p):
    u, th, h, g = p["u"], rad(p["theta"]), p["h"], p["g"]
    tmax = math.asin(1 / math.sqrt(2 + 2 * g * h / (u * u)))
    s1, _ = arclen(u, th, h, g)
    s2, _ = arclen(u, tmax, h, g)
    deg = np.linspace(0, 90, 901)
    sv, Rv = arclen(u, np.radians(deg[:-1]), h, g)
    sv = np.append(sv, u * u / g + h)           # straight up and down
    Rv = np.append(Rv, 0.0)
    k = int(np.argmax(sv))
    fig, axs = new_fig(p, title_of("Task 6: distance travelled along the path", p,
                                   ["u", "theta", "h", "g"]), ncols=2)
    a, b = axs[0]
    a.set_title("Trajectories and their path lengths s", fontsize=12)
    a.plot(*path(u, th, h, g), color=C.BLUE, lw=LW, label=f"θ = {p['theta']:g}°: s = {float(s1):.2f} m")
    a.plot(*path(u, tmax, h, g), "--", color=C.VERMILLION, lw=LW,
           label=f"Maximum range, θ = {math.degrees(tmax):.2f}°: s = {float(s2):.2f} m")
    a.set(xlabel=XL, ylabel=YL, xlim=(0, None), ylim=(0, None))
    a.legend(loc="lower left")
    b.set_title("Path length and range against launch angle", fontsize=12)
    b.plot(deg, sv, color=C.BLUE, lw=LW, label="Path length s(θ)")
    b.plot(deg, Rv, color=C.ORANGE, lw=LW, label="Range R(θ)")
    b.plot([deg[k]], [sv[k]], "o", color=C.VERMILLION, ms=MS,
           label=f"Longest path: θ = {deg[k]:.2f}°, s = {sv[k]:.2f} m")
    b.annotate(f"sₘₐₓ = {sv[k]:.2f} m", (deg[k], sv[k]), textcoords="offset points", xytext=(0, 10),
               ha="center")
    b.set(xlabel="Launch angle θ (°)", ylabel="Distance (m)", xlim=(0, 100), ylim=(0, None))
    b.legend(loc="lower left")
    return fig


def fig_rangetime(p):
    u, g, h, t_end = p["u"], p["g"], p["h"], p["t_end"]
    angles = [float(a) for a in str(p["angles"]).split(",")]
    t = np.linspace(0, t_end, 1000)
    fig, axs = new_fig(p, title_of("Task 7: range against time", p, ["u", "g", "h", "t_end"]), ncols=2)
    a, b = axs[0]
    a.set_title("Distance from the launch point against time", fontsize=12)
    b.set_title("Trajectories, continued below the launch height", fontsize=12)
    mx, mn = [], []
    for i, d in enumerate(angles):
        th = rad(d)
        s, c = math.sin(th), math.cos(th)
        col = C.CYCLE[i % len(C.CYCLE)]
        r = np.sqrt(np.maximum(0, u * u * t * t - g * u * s * t ** 3 + g * g * t ** 4 / 4))
        a.plot(t, r, color=col, lw=2, label=f"θ = {d:g}°")
        b.plot(u * c * t, h + u * s * t - g * t * t / 2, color=col, lw=2)
        if s * s > 8 / 9:
            for tt, lst in (((3 * u / (2 * g)) * (s - math.sqrt(s * s - 8 / 9)), mx),
                            ((3 * u / (2 * g)) * (s + math.sqrt(s * s - 8 / 9)), mn)):
                rr = math.sqrt(u * u * tt * tt - g * u * s * tt ** 3 + g * g * tt ** 4 / 4)
                lst.append((tt, rr, u * c * tt, h + u * s * tt - g * tt * tt / 2))
    for lst, mk, lab in ((mx, "^", "Local maximum of r"), (mn, "s", "Local minimum of r")):
        if lst:
            v = np.array(lst)
            a.plot(v[:, 0], v[:, 1], mk, color=C.BLACK, ms=MS, label=lab)
            b.plot(v[:, 2], v[:, 3], mk, color=C.BLACK, ms=MS)
    a.set(xlabel="Time t (s)", ylabel="Distance from launch r (m)", xlim=(0, None), ylim=(0, None))
    b.set(xlabel=XL, ylabel=YL, xlim=(0, None))
    a.legend(loc="upper left")
    return fig


def fig_bounce(p):
    t, x, y, ct, cx = C.bounce_path(p["u"], p["theta"], p["h"], p["g"], p["e"], p["bounces"], p["dt"])
    fig, axs = new_fig(p, title_of("Task 8: bouncing ball", p, ["u", "theta", "h", "e", "dt"]))
    ax = axs[0, 0]
    nreb = len(ct) - 1
    ax.plot(x, y, color=C.BLUE, lw=LW, label=f"Path: e = {p['e']:g}, {nreb} rebound{'s' if nreb != 1 else ''}")
    ax.plot(cx, np.zeros_like(cx), "o", color=C.VERMILLION, ms=MS, clip_on=False,
            label=f"Contacts: {len(ct)}, the last at t = {ct[-1]:.2f} s, x = {cx[-1]:.2f} m")
    ax.set(xlabel=XL, ylabel=YL, xlim=(0, None), ylim=(0, None))
    ax.legend(loc="upper right")
    return fig


def drag_run(u, th, h, g, k, dt):
    """Velocity Verlet with quadratic drag; the landing located by linear
    interpolation inside the final step. Returns t, x, y, vx, vy arrays."""
    x, y, vx, vy, t = 0.0, h, u * math.cos(th), u * math.sin(th), 0.0
    acc = lambda vx, vy: (-k * math.hypot(vx, vy) * vx, -g - k * math.hypot(vx, vy) * vy)  # noqa: E731
    out = [(t, x, y, vx, vy)]
    ax_, ay_ = acc(vx, vy)
    while True:
        xn = x + vx * dt + 0.5 * ax_ * dt * dt
        yn = y + vy * dt + 0.5 * ay_ * dt * dt
        bx, by = acc(vx + ax_ * dt, vy + ay_ * dt)
        vxn = vx + 0.5 * (ax_ + bx) * dt
        vyn = vy + 0.5 * (ay_ + by) * dt
        if yn <= 0:
            f = y / (y - yn)
            out.append((t + f * dt, x + f * (xn - x), 0.0, vx + f * (vxn - vx), vy + f * (vyn - vy)))
            break
        x, y, vx, vy, t = xn, yn, vxn, vyn, t + dt
        ax_, ay_ = bx, by
        out.append((t, x, y, vx, vy))
    return np.array(out).T


def fig_drag(p):
    u, th, h, g, dt = p["u"], rad(p["theta"]), p["h"], p["g"], p["dt"]
    k = p["cd"] * p["rho"] * p["A"] / (2 * p["m"])
    D = drag_run(u, th, h, g, k, dt)
    F = drag_run(u, th, h, g, 0.0, dt)
    fig, axs = new_fig(p, title_of("Task 9: quadratic air resistance", p,
                                   ["u", "theta", "h", "cd", "rho", "A", "m"]), ncols=3, nrows=2)
    panels = [("Trajectory", XL, YL, 1, 2), ("Height against time", "Time t (s)", YL, 0, 2),
              ("Horizontal velocity", "Time t (s)", "vx (m/s)", 0, 3),
              ("Vertical velocity", "Time t (s)", "vy (m/s)", 0, 4), ("Speed", "Time t (s)", "|v| (m/s)", 0, 5)]
    for (name, xl, yl, i, j), ax in zip(panels, axs.flat):
        def col(A, j=j):
            return np.hypot(A[3], A[4]) if j == 5 else A[j]
        ax.plot(F[i], col(F), "--", color=C.ORANGE, lw=2, label="Without drag")
        ax.plot(D[i], col(D), color=C.BLUE, lw=2, label="With drag")
        ax.set(title=name, xlabel=xl, ylabel=yl, xlim=(0, None))
        if j in (2, 5):
            ax.set_ylim(0, None)
        ax.legend(loc="best")
    box = axs[1, 2]
    box.axis("off")
    iap = int(np.argmax(D[2]))
    box.text(0, 1, "Results\n\n"
             f"k = cd ρ A / 2m = {k:.4g} m⁻¹\n"
             f"With drag: R = {D[1][-1]:.2f} m, T = {D[0][-1]:.2f} s\n"
             f"    apogee ({D[1][iap]:.2f}, {D[2][iap]:.2f}) m\n"
             f"Without drag: R = {F[1][-1]:.2f} m, T = {F[0][-1]:.2f} s\n"
             f"Drag shortens the range by {100 * (1 - D[1][-1] / F[1][-1]):.2f}%\n"
             f"Integrator: verlet, Δt = {dt:g} s", va="top", linespacing=1.6)
    fig.subplots_adjust(hspace=0.3)
    return fig


FIGS = {"simple": fig_simple, "analytic": fig_analytic, "target": fig_target,
        "maxrange": fig_maxrange, "envelope": fig_envelope, "arclength": fig_arclength,
        "rangetime": fig_rangetime, "bounce": fig_bounce, "drag": fig_drag}


def main():
    scene, outdir = sys.argv[1], sys.argv[2]
    ext = sys.argv[3] if len(sys.argv) > 3 else "png"
    os.makedirs(outdir, exist_ok=True)
    for p in C.load_items(scene):
        if p["kind"] != "figure":
            continue
        fig = FIGS[p["task"]](p)
        fig.savefig(os.path.join(outdir, p["name"] + "." + ext), dpi=p["dpi"])
        plt.close(fig)


if __name__ == "__main__":
    main()
