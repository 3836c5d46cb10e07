#!/usr/bin/python3
"""Energy (`energy = on`): the Energy panel's kinetic, potential and total
energy, the work done by drag and the bounces' losses, checked from the
CSV (csv = on) and summary.json against energies computed here from the
equations:

  1. Drag-free flights (tasks 1, 2, 4 and 6; u from 0.5 to 3000 m/s, m
     from 0.01 to 100 kg, a downward launch): the total constant to 1e-9
     of itself over the flight; kinetic 1/2 m |v|^2 and potential m g y at
     each row's t from the closed form (to 1e-9 of the launch energy).
  2. Drag (task 9 at its defaults and in strong drag, task 10 isothermal
     with uniform and inverse-square gravity, rk45 at rtol 1e-9): kinetic +
     potential + drag_work constant to 1e-8 of the launch energy, and
     drag_work, kinetic and potential within 1e-8 of SciPy's DOP853 at rtol
     1e-12 of the same flight carrying the drag's work m k(y) |v|^3 as a
     fifth equation. verlet at dt = 0.01 and 0.005: the drift shrinks 3.3
     to 4.8 times (second order).
  3. Task 8: each contact loses (1 - e^2) of 1/2 m v_y^2, v_y,n = -sqrt(u^2
     sin^2 theta + 2 g h) e^n, at t_n of the closed form: the total's jumps
     in the CSV, summary.json's bounce_losses; total + bounce_loss
     constant.
  4. Task 11: v^2/2 - G M / r (total / m - G M / R) constant to 1e-9 of
     itself; kinetic 1/2 m |v|^2 in the inertial frame and potential
     G M m (1/R - 1/r) against the flight integrated here, to 1e-8.
  5. Every item's records: at launch 1/2 m |v0|^2 and m g h (or task 11's
     G M m (1/R - 1/(R + h))) to 1e-12; at apogee and landing the time and
     energies the equations give there, to 1e-9 of the launch energy
     without drag (the closed form) and 1e-6 with it (test_numerics.py's
     standard for integrated quantities); energy_drift is the CSV's own
     largest departure.

KEEP=1 keeps the folder.
"""
import csv
import math
import os

import numpy as np
from scipy.integrate import solve_ivp

from testlib import check, render, run_main

ENERGY = ["kinetic", "potential", "total", "drag_work", "bounce_loss"]


def read_csv(folder, name):
    """{series: array of (t, y)} of the Energy panel, and the panel's header."""
    lines = open(os.path.join(folder, name + ".csv")).read().splitlines()
    panel, header = None, None
    for l in lines:
        if l.startswith("# panel") and "Energy (J)" in l:
            panel, header = l.split(":")[0].split()[-1], l
    out = {}
    for r in csv.reader(l for l in lines if not l.startswith("#")):
        if r[0] != "series" and r[1] == panel:
            out.setdefault(r[0], []).append((float(r[2]), float(r[4])))
    return {k: np.array(v) for k, v in out.items()}, header


def scene(items):
    text = ""
    for name, keys in items.items():
        text += "[figure %s]\n" % name
        text += "".join("%s = %s\n" % kv for kv in keys.items())
        text += "energy = on\ncsv = on\n\n"
    return text


def run(tmp, name, items):
    _, got = render(tmp, name, scene(items))
    return got, os.path.join(tmp, "out", name)


def rel(a, b, scale):
    return abs(a - b) / scale


def check_panel(what, e, header, want):
    check(header is not None and "Time t (s)" in header and sorted(e) == sorted(want),
          "%s: an Energy panel (%s) with %s" % (what, header, sorted(e)))


def check_records(what, q, m, v0, pe0, e):
    """The launch record, each energy to 1e-12 of itself; energy_drift the
    CSV's. Returns the launch energy."""
    rec = q["energy"]
    E0 = 0.5 * m * v0 ** 2 + pe0
    r0 = rec[0]
    check(len(rec) == 3 and r0["t"] == 0 and
          rel(r0["kinetic"], 0.5 * m * v0 ** 2, 0.5 * m * v0 ** 2) <= 1e-12 and
          rel(r0["potential"], pe0, max(pe0, 1e-300)) <= 1e-12 and
          rel(r0["total"], E0, E0) <= 1e-12,
          "%s: at launch kinetic %.17g J (1/2 m v0^2 = %.17g), potential %.17g J (%.17g)" % (
              what, r0["kinetic"], 0.5 * m * v0 ** 2, r0["potential"], pe0))
    lost = e.get("drag_work", e.get("bounce_loss"))
    s = e["total"][:, 1] + (lost[:, 1] if lost is not None else 0)
    drift = np.abs(s - s[0]).max()
    check(abs(q["energy_drift"] - drift) <= 1e-12 * E0 + 1e-300,
          "%s: energy_drift %.3g J, the CSV's %.3g J" % (what, q["energy_drift"], drift))
    return E0


# ---- 1. drag-free ---------------------------------------------------------

def check_free(tmp):
    cases = {
        "t2": (2, {}), "t2_slow": (2, {"u": 0.5, "theta": 45, "h": 0, "m": 0.01}),
        "t2_fast": (2, {"u": 3000, "theta": 30, "h": 100, "m": 100}),
        "t2_down": (2, {"u": 12, "theta": -30, "h": 50, "m": 2}),
        "t1": (1, {}), "t1_slow": (1, {"u": 0.5, "h": 0.2, "m": 0.01}),
        "t1_fast": (1, {"u": 3000, "theta": 60, "h": 0, "m": 100}),
        "t4": (4, {}), "t4_fast": (4, {"u": 3000, "h": 1e4, "m": 0.01}),
        "t6": (6, {}), "t6_slow": (6, {"u": 0.5, "theta": 80, "h": 1000, "m": 100}),
    }
    got, folder = run(tmp, "free", {n: dict(task=t, **k) for n, (t, k) in cases.items()})
    for name in cases:
        it = got[name]
        p = it["params"]
        u, th, h, g, m = p["u"], math.radians(p["theta"]), p["h"], p["g"], p["m"]
        e, header = read_csv(folder, name)
        what = "task %d %s" % (it["task"], name)
        check_panel(what, e, header, ["kinetic", "potential", "total"])
        E0 = check_records(what, it["quantities"], m, u, m * g * h, e)
        tot = e["total"][:, 1]
        check(np.abs(tot - tot[0]).max() <= 1e-9 * tot[0],
              "%s: total %.10g J constant to %.1e of itself over %d rows" % (
                  what, tot[0], np.abs(tot - tot[0]).max() / tot[0], len(tot)))
        t = e["kinetic"][:, 0]
        vy = u * math.sin(th) - g * t
        ke = 0.5 * m * ((u * math.cos(th)) ** 2 + vy ** 2)
        pe = m * g * (h + u * math.sin(th) * t - g * t * t / 2)
        dk = np.abs(e["kinetic"][:, 1] - ke).max() / E0
        dp = np.abs(e["potential"][:, 1] - pe).max() / E0
        ds = np.abs(e["kinetic"][:, 1] + e["potential"][:, 1] - tot).max() / E0
        check(dk <= 1e-9 and dp <= 1e-9 and ds <= 1e-12 and
              np.array_equal(t, e["potential"][:, 0]),
              "%s: kinetic within %.1e, potential %.1e of the closed form at each t; "
              "total = their sum to %.1e" % (what, dk, dp, ds))
        # Apogee and landing where the closed form puts them.
        T = (u * math.sin(th) + math.sqrt((u * math.sin(th)) ** 2 + 2 * g * h)) / g
        ta = max(u * math.sin(th) / g, 0.0)
        ya = h + u * math.sin(th) * ta - g * ta * ta / 2
        a, l = it["quantities"]["energy"][1], it["quantities"]["energy"][2]
        check(abs(a["t"] - ta) <= 1e-9 * T and rel(a["potential"], m * g * ya, E0) <= 1e-9 and
              abs(l["t"] - T) <= 1e-9 * T and rel(l["potential"], 0, E0) <= 1e-9 and
              rel(l["kinetic"], E0, E0) <= 1e-9,
              "%s: apogee at %.9g s (%.9g), m g y_max %.9g J (%.9g); landing at %.9g s (%.9g) "
              "with %.9g J kinetic" % (what, a["t"], ta, a["potential"], m * g * ya, l["t"], T,
                                       l["kinetic"]))


# ---- 2. drag -----------------------------------------------------------------

def drag_reference(p, task):
    """The drag flight by DOP853 at rtol 1e-12 with its drag work per unit
    mass as a fifth equation: (solution, k(y), g(y), potential(y) / m)."""
    g0, m = p["g"], p["m"]
    if task == 9:
        k_of = lambda y: p["cd"] * p["rho"] * p["A"] / (2 * m)
    else:
        H = 8.314462618 * p["T0"] / (0.0289644 * g0)
        k_of = lambda y: p["cd"] * p["A"] * p["rho0"] * math.exp(-max(y, 0) / H) / (2 * m)
    if task == 10 and p["gravity"] == "inverse_square":
        R = p["R_planet"]
        g_of = lambda y: g0 * (R / (R + y)) ** 2
        pot = lambda y: g0 * R * y / (R + y)
    else:
        g_of = lambda y: g0
        pot = lambda y: g0 * y
    th = math.radians(p["theta"])

    def f(t, s):
        x, y, vx, vy, w = s
        v = math.hypot(vx, vy)
        k = k_of(y)
        return [vx, vy, -k * v * vx, -g_of(y) - k * v * vy, k * v ** 3]

    land = lambda t, s: s[1]
    land.terminal, land.direction = True, -1
    top = lambda t, s: s[3]
    top.direction = -1
    L = max(p["u"] ** 2 / g0, p["h"], 1.0)
    sol = solve_ivp(f, [0, 1e7], [0, p["h"], p["u"] * math.cos(th), p["u"] * math.sin(th), 0],
                    method="DOP853", rtol=1e-12, atol=1e-12 * L, events=[land, top],
                    dense_output=True)
    return sol, pot


def drag_rows(e, sol, pot, m):
    """The CSV's energies against the reference at each row's t: the largest
    kinetic, potential and drag_work differences (J)."""
    t = e["kinetic"][:, 0]
    T = sol.t_events[0][0]
    s = sol.sol(np.minimum(t, T))
    ke = 0.5 * m * (s[2] ** 2 + s[3] ** 2)
    pe = m * np.array([pot(y) for y in s[1]])
    w = m * s[4]
    return (np.abs(e["kinetic"][:, 1] - ke).max(), np.abs(e["potential"][:, 1] - pe).max(),
            np.abs(e["drag_work"][:, 1] - w).max(), w[-1], T)


def check_drag(tmp):
    cases = {
        "t9": (9, {}),
        "t9_strong": (9, {"cd": 1, "rho": 1.2, "A": 0.05, "m": 0.1, "u": 60, "theta": 50}),
        "t9_fast": (9, {"u": 300, "theta": 70, "h": 0, "m": 1}),
        "t10": (10, {}),
        "t10_inv": (10, {"gravity": "inverse_square", "u": 3000, "theta": 60}),
        "t10_light": (10, {"u": 0.5, "theta": 45, "h": 3, "m": 0.001}),
    }
    got, folder = run(tmp, "drag", {n: dict(task=t, **k) for n, (t, k) in cases.items()})
    for name, (task, _) in cases.items():
        it = got[name]
        p = it["params"]
        m = p["m"]
        what = "task %d %s" % (task, name)
        e, header = read_csv(folder, name)
        check_panel(what, e, header, ["kinetic", "potential", "total", "drag_work"])
        sol, pot = drag_reference(p, task)
        E0 = check_records(what, it["quantities"], m, p["u"], m * pot(p["h"]), e)
        tot, w = e["total"][:, 1], e["drag_work"][:, 1]
        bal = np.abs(tot + w - E0).max()
        ds = np.abs(e["kinetic"][:, 1] + e["potential"][:, 1] - tot).max()
        check(bal <= 1e-8 * E0 and ds <= 1e-12 * E0 and w[0] == 0 and np.all(np.diff(w) >= 0),
              "%s: kinetic + potential + drag_work within %.1e of the launch's %.9g J (%d "
              "rows); drag_work from 0, never falling" % (what, bal / E0, E0, len(w)))
        dk, dp, dw, w_ref, T = drag_rows(e, sol, pot, m)
        check(dw <= 1e-8 * w_ref and dk <= 1e-8 * E0 and dp <= 1e-8 * E0,
              "%s: drag_work within %.1e of the integral of m k |v|^3 (%.9g J over %.6g s); "
              "kinetic %.1e, potential %.1e of the reference's" % (
                  what, dw / w_ref, w_ref, T, dk / E0, dp / E0))
        a, l = it["quantities"]["energy"][1], it["quantities"]["energy"][2]
        ta = sol.t_events[1][0] if len(sol.t_events[1]) and p["theta"] > 0 else 0.0
        sa = sol.sol(ta)
        check(abs(a["t"] - ta) <= 1e-6 * T and rel(a["potential"], m * pot(sa[1]), E0) <= 1e-6
              and rel(a["drag_work"], m * sa[4], E0) <= 1e-6,
              "%s: apogee record at %.9g s (%.9g), potential %.9g J (%.9g), drag_work %.9g J "
              "(%.9g)" % (what, a["t"], ta, a["potential"], m * pot(sa[1]), a["drag_work"],
                          m * sa[4]))
        check(abs(l["t"] - T) <= 1e-8 * T and rel(l["drag_work"], w_ref, w_ref) <= 1e-8,
              "%s: landing record at %.9g s (%.9g) with drag_work %.9g J" % (
                  what, l["t"], T, l["drag_work"]))
    # verlet: second order.
    items = {}
    for task, keys in ((9, {}), (10, {})):
        for dt in (0.01, 0.005):
            items["v%d_%d" % (task, dt * 1000)] = dict(task=task, method="verlet", dt=dt, **keys)
    got, folder = run(tmp, "verlet", items)
    for task in (9, 10):
        drift = []
        for dt in (0.01, 0.005):
            name = "v%d_%d" % (task, dt * 1000)
            e, _ = read_csv(folder, name)
            s = e["total"][:, 1] + e["drag_work"][:, 1]
            drift.append(np.abs(s - s[0]).max())
            check(abs(got[name]["quantities"]["energy_drift"] - drift[-1]) <= 1e-12 * s[0],
                  "task %d verlet dt %g: energy_drift %.4g J, the CSV's %.4g J" % (
                      task, dt, got[name]["quantities"]["energy_drift"], drift[-1]))
        ratio = drift[0] / drift[1]
        check(3.3 <= ratio <= 4.8,
              "task %d verlet: drift %.4g J at dt 0.01, %.4g J at 0.005: %.2f times smaller" % (
                  task, drift[0], drift[1], ratio))


# ---- 3. bounces -----------------------------------------------------------------

def check_bounce(tmp):
    cases = {"t8": {}, "t8_b": {"u": 7, "theta": 60, "h": 3, "e": 0.4, "bounces": 8, "m": 2.5},
             "t8_c": {"u": 2, "theta": 20, "h": 0.5, "e": 0.95, "bounces": 40, "m": 0.05}}
    got, folder = run(tmp, "bounce", {n: dict(task=8, **k) for n, k in cases.items()})
    for name in cases:
        it = got[name]
        p = it["params"]
        u, th, h, g, ee, m, n = (p["u"], math.radians(p["theta"]), p["h"], p["g"], p["e"],
                                 p["m"], p["bounces"])
        what = "task 8 %s" % name
        e, header = read_csv(folder, name)
        check_panel(what, e, header, ["kinetic", "potential", "total", "bounce_loss"])
        E0 = check_records(what, it["quantities"], m, u, m * g * h, e)
        V = math.sqrt((u * math.sin(th)) ** 2 + 2 * g * h)
        # Rebound j (j = 0 .. n - 1) arrives at V e^j; the run ends on the
        # arrival after the last.
        loss = [(1 - ee ** 2) * 0.5 * m * (V * ee ** j) ** 2 for j in range(n)]
        times = [(u * math.sin(th) + V) / g]
        for j in range(1, n + 1):
            times.append(times[-1] + 2 * V * ee ** j / g)
        bl = it["quantities"].get("bounce_losses", [])
        worst = max((rel(a, b, E0) for a, b in zip(bl, loss)), default=0)
        check(len(bl) == n and worst <= 1e-12,
              "%s: %d bounce_losses, each (1 - e^2) 1/2 m v_y^2 to %.1e of the launch energy" % (
                  what, len(bl), worst))
        t, tot = e["total"][:, 0], e["total"][:, 1]
        jumps = [(t[i], tot[i - 1] - tot[i]) for i in range(1, len(t)) if t[i] == t[i - 1]]
        wj = max((rel(a[1], b, E0) for a, b in zip(jumps, loss)), default=0)
        wt = max((abs(a[0] - b) / times[-1] for a, b in zip(jumps, times)), default=0)
        rest = [j[1] for j in jumps[len(loss):]]
        check(len(jumps) >= n and wj <= 1e-9 and wt <= 1e-9 and
              all(abs(r) <= 1e-9 * E0 for r in rest),
              "%s: the total drops %d times (%d contacts), each by the loss to %.1e, at t_n to "
              "%.1e of the run" % (what, len(jumps[:n]), len(jumps), wj, wt))
        s = tot + e["bounce_loss"][:, 1]
        check(np.abs(s - E0).max() <= 1e-9 * E0 and
              rel(it["quantities"]["energy"][2]["bounce_loss"], sum(loss), E0) <= 1e-9,
              "%s: total + bounce_loss within %.1e of %.9g J; %.9g J lost in all (%.9g)" % (
                  what, np.abs(s - E0).max() / E0, E0,
                  it["quantities"]["energy"][2]["bounce_loss"], sum(loss)))


# ---- 4. planet -----------------------------------------------------------------

def planet_reference(p):
    """Task 11's flight in the inertial frame: r'' = -G M r / |r|^3 from the
    launch site's velocity relative to the ground plus the planet's turning."""
    R, GM = p["R_planet"], p["GM"]
    w = np.array([0, 0, 2 * math.pi / p["period"]])
    phi, lam = math.radians(p["lat"]), math.radians(p["lon"])
    up = np.array([math.cos(phi) * math.cos(lam), math.cos(phi) * math.sin(lam), math.sin(phi)])
    east = np.array([-math.sin(lam), math.cos(lam), 0.0])
    north = np.cross(up, east)
    az, th = math.radians(p["azimuth"]), math.radians(p["theta"])
    r0 = (R + p["h"]) * up
    v0 = p["u"] * (math.cos(th) * (math.cos(az) * north + math.sin(az) * east) +
                   math.sin(th) * up) + np.cross(w, r0)

    def f(t, s):
        n = np.linalg.norm(s[:3])
        return np.concatenate([s[3:], -GM * s[:3] / n ** 3])

    land = lambda t, s: np.linalg.norm(s[:3]) - R
    land.terminal, land.direction = True, -1
    sol = solve_ivp(f, [0, 1e7], np.concatenate([r0, v0]), method="DOP853", rtol=1e-12,
                    atol=1e-6, events=land, dense_output=True)
    return sol, v0


def check_planet(tmp):
    cases = {"t11": {}, "t11_b": {"u": 7000, "theta": 30, "azimuth": 45, "lat": 10,
                                  "h": 1000, "m": 1000}}
    got, folder = run(tmp, "planet", {n: dict(task=11, **k) for n, k in cases.items()})
    for name in cases:
        it = got[name]
        p = it["params"]
        R, GM, m = p["R_planet"], p["GM"], p["m"]
        what = "task 11 %s" % name
        e, header = read_csv(folder, name)
        check_panel(what, e, header, ["kinetic", "potential", "total"])
        sol, v0 = planet_reference(p)
        pe0 = GM * m * p["h"] / (R * (R + p["h"]))  # G M m (1/R - 1/(R + h))
        check_records(what, it["quantities"], m, np.linalg.norm(v0), pe0, e)
        spec = e["total"][:, 1] / m - GM / R
        d = np.abs(spec - spec[0]).max() / abs(spec[0])
        check(d <= 1e-9, "%s: v^2/2 - G M / r = %.12g J/kg constant to %.1e over %d rows" % (
            what, spec[0], d, len(spec)))
        t = e["kinetic"][:, 0]
        T = sol.t_events[0][0]
        s = sol.sol(np.minimum(t, T))
        r = np.linalg.norm(s[:3], axis=0)
        ke = 0.5 * m * (s[3] ** 2 + s[4] ** 2 + s[5] ** 2)
        pe = GM * m * (1 / R - 1 / r)
        E = 0.5 * m * np.linalg.norm(v0) ** 2 + pe0
        dk = np.abs(e["kinetic"][:, 1] - ke).max() / E
        dp = np.abs(e["potential"][:, 1] - pe).max() / E
        check(dk <= 1e-8 and dp <= 1e-8 and abs(t[-1] - T) <= 1e-8 * T,
              "%s: kinetic within %.1e, potential %.1e of the inertial flight integrated here "
              "(landing %.9g s, %.9g)" % (what, dk, dp, t[-1], T))


def body(tmp):
    check_free(tmp)
    check_drag(tmp)
    check_bounce(tmp)
    check_planet(tmp)


run_main("apogee-energy-", body)
