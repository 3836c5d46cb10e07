#!/usr/bin/python3
"""Task 8's bouncing-ball animation with matplotlib's Agg backend, one PNG a
frame, the way a competent user would write it: one figure, the static parts
drawn once, the trail and the ball updated per frame with set_data, savefig
per frame.

usage: mpl_anim.py SCENE.ini OUTDIR   (the scene's one [animation] item)
writes OUTDIR/frame_00000.png ... like apogee.
"""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
plt.rcParams.update({"font.size": 12, "font.family": "DejaVu Sans"})
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common as C  # noqa: E402


def main():
    scene, outdir = sys.argv[1], sys.argv[2]
    p = next(it for it in C.load_items(scene) if it["kind"] == "animation")
    frames = int(p["frames"])
    t, x, y, ct, cx = C.bounce_path(p["u"], p["theta"], p["h"], p["g"], p["e"],
                                    p["bounces"], p["dt"])
    t_end = ct[-1]
    dpi = p["dpi"]
    fig, ax = plt.subplots(figsize=(p["width"] / dpi, p["height"] / dpi), dpi=dpi)
    ax.plot(x, y, color=C.BLUE, lw=1.9, alpha=0.25)                 # faint full path
    nreb = len(ct) - 1
    trail, = ax.plot([], [], color=C.BLUE, lw=1.9,                  # trail so far
                     label=f"Path: e = {p['e']:g}, {nreb} rebound{'s' if nreb != 1 else ''}")
    ax.plot(cx, np.zeros_like(cx), "o", color=C.VERMILLION, ms=8.4, clip_on=False,
            label=f"Contacts: {len(ct)}, the last at t = {ct[-1]:.2f} s, x = {cx[-1]:.2f} m")
    ball, = ax.plot([], [], "o", color=C.BLUE, mec="white", mew=1.5, ms=14, clip_on=False)
    ax.legend(loc="upper right")
    ax.set_xlim(0, 30)
    ax.set_ylim(0, 11)
    ax.set_xlabel("Horizontal distance x (m)")
    ax.set_ylabel("Height y (m)")
    th = p["theta"]
    ax.set_title(f"Task 8: bouncing ball — u = {p['u']:g} m/s, θ = {th:g}°, h = {p['h']:g} m, "
                 f"e = {p['e']:g}, Δt = {p['dt']:g} s", fontsize=14)
    ax.grid(alpha=0.3)
    fig.subplots_adjust(left=0.05, right=0.98, top=0.94, bottom=0.07)
    os.makedirs(outdir, exist_ok=True)
    for i in range(frames):
        tn = t_end * i / (frames - 1) if frames > 1 else t_end
        bx, by = C.bounce_ball(tn, p, ct)
        k = np.searchsorted(t, tn, side="right")
        trail.set_data(np.append(x[:k], bx), np.append(y[:k], by))
        ball.set_data([bx], [by])
        fig.savefig(os.path.join(outdir, f"frame_{i:05d}.png"), dpi=dpi)


if __name__ == "__main__":
    main()
