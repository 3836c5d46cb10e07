#!/usr/bin/python3
"""Turns a bench scene file into gnuplot input (not timed: run.sh calls it
before the clock starts), so gnuplot draws what apogee draws from the same file.

  gp_driver.py static SCENE.ini OUTDIR [png|pdf]   prints one gnuplot script that
      draws every [figure NAME] to OUTDIR/NAME.png (pngcairo; or NAME.pdf with
      pdfcairo, the page the figure's size at its dpi): per figure, `reset`, the item's
      keys as variables, and `load` of bench/gp/TASK.gp. One gnuplot process
      runs it, as a user batching figures would (one driver script).
  gp_driver.py anim SCENE.ini OUTDIR     prints the -e assignments for gp/anim.gp
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common as C  # noqa: E402

GP = os.path.join(os.path.dirname(os.path.abspath(__file__)), "gp")


def assigns(p, out):
    a = [f"dir = '{GP}'", f"out = '{out}'", f"W = {p['width']}", f"H = {p['height']}"]
    for k, v in C.DEFAULTS[p["task"]].items():
        v = p[k]
        if k == "angles":
            a.append("angles = \"%s\"" % " ".join(x.strip() for x in str(v).split(",")))
        elif k == "method":
            continue
        else:
            a.append(f"{k} = {float(v)!r}" if k != "bounces" else f"{k} = {int(v)}")
    return a


def main():
    mode, scene, outdir = sys.argv[1:4]
    ext = sys.argv[4] if len(sys.argv) > 4 else "png"
    items = C.load_items(scene)
    if mode == "static":
        for p in items:
            if p["kind"] != "figure":
                continue
            print("reset")
            print("; ".join(assigns(p, os.path.join(outdir, p["name"] + "." + ext)) +
                            [f"fmt = '{ext}'", f"DPI = {float(p['dpi'])!r}"]))
            print(f"load dir.'/{p['task']}.gp'")
    else:
        p = next(it for it in items if it["kind"] == "animation")
        print("; ".join(assigns(p, outdir) + [f"frames = {int(p['frames'])}"]))


if __name__ == "__main__":
    main()
