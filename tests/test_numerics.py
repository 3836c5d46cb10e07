#!/usr/bin/python3
"""Numbers you can trust (issue 25), each against a reference written here
from the equations, not from apogee's code, on inputs at the keys' extremes:

  1. Task 6's longest path: the angle maximising s(theta), s by mpmath's
     quadrature of the speed over time (40 digits), to 1e-11 degrees.
  2. Tasks 9 and 10 at their defaults (rk45, rtol 1e-9): every integrated
     quantity within 1e-6 relative of SciPy's DOP853 at rtol 1e-13 (strong
     drag, u from 0.5 to 3000 m/s, h up to 1e4 m, the 1976 atmosphere,
     inverse-square gravity); each summary.json `error` an honest bound
     (the true error at most 3 times it); fixed steps too (verlet and rk4
     with k|v|dt > 1), whose estimates must be within 3x of the truth.
     Task 11 at rk45's defaults against Kepler's equation on a planet that
     does not turn (a 2.5 cm hop to 11 km/s), to 1e-6, errors honest.
  3. Task 7: y_max and y_min are heights above the ground, as drawn.
  4. Every default --keys prints reads back as the model's own double.
  5. Task 8's contact times against the geometric series summed in mpmath,
     e from 0.01 to 0.999, up to 10000 rebounds, to 1e-9 s.
  6. No figure text of a shipped scene shows a digit its quantity's error
     does not support.

KEEP=1 keeps the folder.
"""
import json
import math
import os
import re
import subprocess

import mpmath as mp
from scipy.integrate import solve_ivp

import testlib
from testlib import APOGEE, check, run_main

ROOT = os.environ.get("SOURCE_ROOT", os.path.join(os.path.dirname(__file__), ".."))
worst = {}  # (task, method) -> (relative error, quantity, case): the README's table


def render(tmp, name, text, extra=()):
    return testlib.render(tmp, name, text, extra)[1]


def scene(items):
    """[figure NAME] blocks from {name: {key: value}}."""
    out = []
    for name, keys in items.items():
        out.append("[figure %s]" % name)
        out += ["%s = %s" % kv for kv in keys.items()]
        out.append("")
    return "\n".join(out)


# ---- 1. task 6 ----------------------------------------------------------

def arc_length(theta, u, h, g):
    vx, w0 = u * mp.cos(theta), u * mp.sin(theta)
    T = (w0 + mp.sqrt(w0 ** 2 + 2 * g * h)) / g
    return mp.quad(lambda t: mp.sqrt(vx ** 2 + (w0 - g * t) ** 2), [0, w0 / g, T])


def check_task6(tmp):
    mp.mp.dps = 40
    cases = [(1, 1e7), (10, 1e6), (10, 2), (1e5, 0), (1e-3, 0), (0.5, 2000), (3000, 100),
             (50, 1e-3)]
    items = {"c%d" % i: {"task": "arclength", "u": u, "h": h}
             for i, (u, h) in enumerate(cases)}
    got = render(tmp, "t6", scene(items))
    g = mp.mpf("9.81")
    for i, (u, h) in enumerate(cases):
        um, hm = mp.mpf(u), mp.mpf(h)
        # ds/dtheta = 0 by a secant search on the quadrature's derivative
        # (mpmath's numerical differentiation at 40 digits).
        guess = got["c%d" % i]["quantities"]["theta_s_max"]
        ref = mp.findroot(lambda t: mp.diff(lambda x: arc_length(x, um, hm, g), t),
                          mp.radians(guess) * (1 + mp.mpf(10) ** -6), tol=mp.mpf(10) ** -30)
        ref_deg = float(mp.degrees(ref))
        check(abs(guess - ref_deg) <= 1e-11 * max(1, ref_deg),
              "task 6 u=%g h=%g: theta_s_max %.15f deg vs mpmath %.15f" % (u, h, guess,
                                                                           ref_deg))
        s_ref = float(arc_length(ref, um, hm, g))
        s = got["c%d" % i]["quantities"]["s_max"]
        check(abs(s - s_ref) <= 1e-12 * s_ref,
              "task 6 u=%g h=%g: s_max %.17g vs %.17g" % (u, h, s, s_ref))


# ---- 2. tasks 9 and 10 ---------------------------------------------------

ISA_BASE = [0, 11000, 20000, 32000, 47000, 51000, 71000]
ISA_LAPSE = [-0.0065, 0, 0.001, 0.0028, 0, -0.0028, -0.002]


def isa_density(y):
    """The 1976 standard from its defining constants, to 86 km."""
    if y > 86000:
        return 0.0
    y = max(y, 0.0)
    R, M, g0, r0 = 8.31432, 0.0289644, 9.80665, 6356766.0
    z = r0 * y / (r0 + y)
    T, p = 288.15, 101325.0
    for i in range(7):
        top = ISA_BASE[i + 1] if i < 6 else math.inf
        L, dz = ISA_LAPSE[i], min(z, top) - ISA_BASE[i]
        Tt = T + L * dz
        p = p * math.exp(-g0 * M * dz / (R * T)) if L == 0 else p * (T / Tt) ** (g0 * M / (R * L))
        T = Tt
        if z <= top:
            break
    return p * M / (R * T)


# Heights (m) where the 1976 air has a kink or, at 86 km, a jump: the
# reference stops and starts again there, so no step straddles one.
ISA_LEVELS = [6356766.0 * z / (6356766.0 - z) for z in ISA_BASE[1:]] + [86000.0]


def fly_once(u, theta, h, g, k_of, g_of, scale, rtol, levels):
    th = math.radians(theta)

    def f(t, s):
        x, y, vx, vy = s
        kv = k_of(y) * math.hypot(vx, vy)
        return [vx, vy, -kv * vx, -g_of(y) - kv * vy]

    land = lambda t, s: s[1]
    land.terminal, land.direction = True, -1
    top = lambda t, s: s[3]
    top.terminal, top.direction = True, -1
    t, s, top_at = 0.0, [0, h, u * math.cos(th), u * math.sin(th)], None
    if s[3] <= 0:
        top_at = (0.0, h)
    while True:
        events = [land] if top_at else [land, top]
        for lv in levels:
            cross = (lambda L: lambda t, s: s[1] - L)(lv)
            cross.terminal = True
            if abs(s[1] - lv) > 1e-9 * lv:
                events.append(cross)
        r = solve_ivp(f, [t, t + 1e9], s, method="DOP853", rtol=rtol, atol=rtol * scale,
                      events=events)
        hit = [i for i, te in enumerate(r.t_events) if len(te)]
        i = hit[0]
        t, s = r.t_events[i][0], list(r.y_events[i][0])
        if events[i] is land:
            return s[0], t, top_at[0], top_at[1]
        if events[i] is top:
            top_at = (s[0], s[1])
            s[3] = 0.0


def fly(u, theta, h, g, k_of, g_of=None, scale=1.0, levels=()):
    """(R, T, x_apogee, y_apogee) by DOP853 at rtol 1e-13, restarted at each
    of `levels`, and the reference's own uncertainty: its difference to
    rtol 3e-14 (at least 1e-13 of each value)."""
    g_of = g_of or (lambda y: g)
    a = fly_once(u, theta, h, g, k_of, g_of, scale, 1e-13, levels)
    b = fly_once(u, theta, h, g, k_of, g_of, scale, 3e-14, levels)
    return b, [max(abs(x - y), 1e-13 * abs(y)) for x, y in zip(a, b)]


def check_errors(what, q, err, ref, bound, estimate_within=None):
    """Each quantity within `bound` relative of ref; err[name] honest: the
    true error at most 3 times it, beyond the reference's own uncertainty."""
    for name, (r, unsure) in ref.items():
        v, e = q[name], err.get(name)
        rel = abs(v - r) / max(abs(r), 1e-300)
        key = (what.split(" ")[1], method_of(what))
        if rel > worst.get(key, (-1,))[0]:
            worst[key] = (rel, name, what)
        if bound is not None:
            check(rel <= bound, "%s %s = %.12g vs %.12g: rel %.1e <= %.0e" % (what, name, v, r,
                                                                              rel, bound))
        ok = e is not None and abs(v - r) <= 3 * e + 3 * unsure
        if ok and estimate_within and abs(v - r) > 30 * unsure:
            ok = e <= estimate_within * abs(v - r)
        check(ok, "%s %s: error %s for a true error %.2e (reference within %.1e)" % (
            what, name, e, abs(v - r), unsure))


def method_of(what):
    return what.split("(")[1].rstrip(")") if "(" in what else "rk45"


def named(flight, names):
    """{name: (value, uncertainty)} of a fly() result's R, T, x_a, y_a."""
    values, unsure = flight
    return {n: (values[i], unsure[i]) for i, n in enumerate(names) if n}


def check_drag(tmp):
    cases = [
        dict(),                                                   # the defaults
        dict(u=50, theta=45, h=10, cd=1, rho=1.2, A=0.05, m=0.01),  # strong drag
        dict(u=0.5, theta=80, h=0),
        dict(u=3000, theta=45, h=0, m=1),
        dict(u=20, theta=89, h=1e4),
        dict(u=100, theta=10, h=0, cd=1e-3),
        dict(u=300, theta=60, h=50, rho=0.01),
        dict(u=1e-3, theta=45, h=1),
        dict(u=1e5, theta=45, h=0, m=10),
        dict(u=30, theta=20, h=0, g=0.5, cd=0.2),
    ]
    items = {"d%d" % i: dict(task="drag", **c) for i, c in enumerate(cases)}
    items.update({"v%d" % i: dict(task="drag", method=m, dt=dt, **cases[c])
                  for i, (m, dt, c) in enumerate([("verlet", 0.01, 0), ("rk4", 0.01, 1),
                                                  ("verlet", 0.001, 1), ("rk4", 0.05, 3)])})
    got = render(tmp, "t9", scene(items))
    for name, it in got.items():
        p = it["params"]
        k = p["cd"] * p["rho"] * p["A"] / (2 * p["m"])
        L = max(p["u"] ** 2 / p["g"], p["h"], 1.0)
        ref = named(fly(p["u"], p["theta"], p["h"], p["g"], lambda y: k, scale=L),
                    ["R_drag", "T_drag", "x_apogee_drag", "y_apogee_drag"])
        ref.update(named(fly(p["u"], p["theta"], p["h"], p["g"], lambda y: 0, scale=L),
                         ["R_free", "T_free"]))
        fixed = name.startswith("v")
        check_errors("task 9 %s (%s)" % (name, p["method"]), it["quantities"],
                     it.get("error", {}), ref, None if fixed else 1e-6,
                     3 if fixed else None)


def check_atmosphere(tmp):
    cases = [
        dict(),
        dict(atmosphere="isa", u=1000, theta=55),
        dict(atmosphere="isa", u=1640, theta=50, cd=0.35, A=0.0491, m=106),
        dict(gravity="inverse_square", u=3000, theta=60),
        dict(u=0.5, theta=45, h=3, m=0.001),
    ]
    items = {"a%d" % i: dict(task="atmosphere", **c) for i, c in enumerate(cases)}
    got = render(tmp, "t10", scene(items))
    for name, it in got.items():
        p = it["params"]
        k0 = p["cd"] * p["A"] / (2 * p["m"])
        if p["atmosphere"] == "isa":
            rho = lambda y: p["rho0"] * isa_density(y) / isa_density(0)
        else:
            H = 8.314462618 * p["T0"] / (0.0289644 * p["g"])
            rho = lambda y: p["rho0"] * math.exp(-max(y, 0) / H)
        if p["gravity"] == "inverse_square":
            Rp = p["R_planet"]
            g_of = lambda y: p["g"] * (Rp / (Rp + max(y, 0))) ** 2
        else:
            g_of = None
        L = max(p["u"] ** 2 / p["g"], p["h"], 1.0)
        levels = ISA_LEVELS if p["atmosphere"] == "isa" else ()
        a = (p["u"], p["theta"], p["h"], p["g"])
        ref = named(fly(*a, lambda y: 0, g_of, L), ["R_free", "T_free"])
        ref.update(named(fly(*a, lambda y: k0 * p["rho0"], g_of, L),
                         ["R_const", "T_const", None, "y_apogee_const"]))
        ref.update(named(fly(*a, lambda y: k0 * rho(y), g_of, L, levels),
                         ["R_alt", "T_alt", None, "y_apogee_alt"]))
        check_errors("task 10 %s" % name, it["quantities"], it.get("error", {}), ref, 1e-6)


def kepler_flight(u, theta, h, R, GM):
    """T, downrange and y_max of a launch from a planet that does not turn,
    from the conic: true anomalies at launch and at |r| = R, Kepler's
    equation for the times (mpmath, 40 digits)."""
    mp.mp.dps = 40
    u, th, h, R, GM = (mp.mpf(x) for x in (u, mp.radians(theta), h, R, GM))
    r0 = R + h
    E = u ** 2 / 2 - GM / r0
    a = -GM / (2 * E)
    L = r0 * u * mp.cos(th)
    p = L ** 2 / GM
    e = mp.sqrt(1 - p / a)
    nu0 = mp.acos((p / r0 - 1) / e)              # going out: in (0, pi)
    nu1 = 2 * mp.pi - mp.acos((p / R - 1) / e)   # coming in
    def mean(nu):
        Ea = 2 * mp.atan(mp.sqrt((1 - e) / (1 + e)) * mp.tan(nu / 2))
        if Ea < 0:
            Ea += 2 * mp.pi
        return Ea - e * mp.sin(Ea)
    n = mp.sqrt(GM / a ** 3)
    T = (mean(nu1) - mean(nu0)) / n
    return float(T), float(R * (nu1 - nu0)), float(a * (1 + e) - R)


def check_flat_planet(tmp):
    """Task 10's inverse-square gravity over flat ground: a range past the
    planet's circumference is said, one within it is not."""
    r, got = testlib.render(tmp, "flat", "[figure far]\ntask = atmosphere\n"
                            "gravity = inverse_square\nu = 12000\n\n[figure near]\n"
                            "task = atmosphere\ngravity = inverse_square\nu = 3000\n")
    far = [t["text"] for t in got["far"]["texts"] if t["role"] == "note"]
    check(any("circumference" in t for t in far) and "flat.ini:1: [figure far] warning" in
          r.stderr and got["far"]["quantities"]["R_free"] > 2 * math.pi * 6.371e6,
          "u = 12 km/s, inverse square: the note %s and the warning" % far)
    check(not any("circumference" in t["text"] for t in got["near"]["texts"]) and
          "[figure near] warning" not in r.stderr, "u = 3 km/s: no note")


def check_planet(tmp):
    cases = [dict(), dict(u=10, theta=60), dict(u=7000, theta=20, h=1000),
             dict(u=9500, theta=60), dict(u=0.5, theta=45, h=2), dict(u=3000, theta=85)]
    items = {"p%d" % i: dict(task="planet", period=0, **c) for i, c in enumerate(cases)}
    items.update({"f%d" % i: dict(task="planet", period=0, method=m, dt=dt, **cases[c])
                  for i, (m, dt, c) in enumerate([("rk4", 1, 0), ("verlet", 0.1, 2)])})
    got = render(tmp, "t11", scene(items))
    for name, it in got.items():
        p, q = it["params"], it["quantities"]
        T, s, ym = kepler_flight(p["u"], p["theta"], p["h"], p["R_planet"], p["GM"])
        ref = {"T": (T, 1e-15 * T), "downrange": (s, 1e-15 * s), "y_max": (ym, 1e-15 * ym)}
        fixed = name.startswith("f")
        check_errors("task 11 %s%s" % (name, " (%s)" % p["method"] if fixed else ""), q,
                     it.get("error", {}), ref, None if fixed else 1e-6, 3 if fixed else None)


# ---- 3. task 7 -----------------------------------------------------------

def check_task7(tmp):
    got = render(tmp, "t7", scene({"e": {"task": "rangetime", "u": 10, "h": 20,
                                         "angles": "75, 85"}}))["e"]
    ex = got["quantities"]["extrema"]
    check(len(ex) == 2, "task 7: two angles with extrema (%d)" % len(ex))
    for e in ex:
        th, u, g, h = math.radians(e["theta"]), 10, got["params"]["g"], 20
        for which in ("max", "min"):
            t = e["t_" + which]
            y = h + u * math.sin(th) * t - g * t * t / 2
            check(abs(e["y_" + which] - y) <= 1e-12 * max(1, y) and
                  abs(e["dy_" + which] - (y - h)) <= 1e-12 * max(1, y),
                  "task 7 theta=%g: y_%s %.6f above the ground (want %.6f), dy %.6f" % (
                      e["theta"], which, e["y_" + which], y, e["dy_" + which]))


# ---- 4. defaults as printed ---------------------------------------------

def check_defaults(tmp):
    keys = subprocess.run([APOGEE, "--keys"], capture_output=True, text=True).stdout
    tasks = re.findall(r"^#### Task (\d+) `([^`]+)`", keys, re.M)
    blocks = re.split(r"^#### Task \d+ ", keys, flags=re.M)[1:]
    items = {name: {"task": name} for _, name in tasks}
    got = render(tmp, "defaults", scene(items))
    checked = 0
    for (_, name), block in zip(tasks, blocks):
        params = got[name]["params"]
        for key, default in re.findall(r"^\| `([^`]+)` \| ([^|]+) \|", block, re.M):
            default = default.strip()
            try:
                value = float(default)
            except ValueError:
                continue
            if key in params and isinstance(params[key], (int, float)):
                checked += 1
                check(value == params[key],
                      "%s %s: --keys prints %s, the model uses %r" % (name, key, default,
                                                                     params[key]))
    check(checked > 60, "defaults compared: %d" % checked)


# ---- 5. task 8 -----------------------------------------------------------

def check_task8(tmp):
    mp.mp.dps = 50
    cases = [(0.999, 10000, 10, 45, 2), (0.01, 50, 10, 60, 0), (0.7, 200, 3, 30, 100),
             (0.95, 3000, 25, 80, 1), (0.5, 1000, 0.5, 10, 0)]
    items = {"b%d" % i: {"task": "bounce", "e": e, "bounces": n, "u": u, "theta": th, "h": h,
                         "dt": 0.05} for i, (e, n, u, th, h) in enumerate(cases)}
    got = render(tmp, "t8", scene(items))
    for i, (e, n, u, th, h) in enumerate(cases):
        c = got["b%d" % i]["quantities"]["contacts"]
        g, em = mp.mpf("9.81"), mp.mpf(e)
        w0 = mp.mpf(u) * mp.sin(mp.radians(th))
        V = mp.sqrt(w0 ** 2 + 2 * g * h)
        t, worst, flight = (w0 + V) / g, 0.0, 2 * V / g
        for k, tk in enumerate(c):
            worst = max(worst, abs(tk - float(t)))
            flight *= em
            t += flight
        check(len(c) == n + 1 and worst <= 1e-9,
              "task 8 e=%g, %d rebounds: %d contacts, worst %.2e s" % (e, n, len(c), worst))


# ---- 6. digits earned ----------------------------------------------------

NUMBER = re.compile(r"[\u2212\-]?\d[\d\u2009]*(?:\.[\d\u2009]+)?(?:\u00d710[\u207b\u2070-\u2079\u00b9\u00b2\u00b3]+)?")
SUP = str.maketrans("\u207b\u2070\u00b9\u00b2\u00b3\u2074\u2075\u2076\u2077\u2078\u2079",
                    "-0123456789")


def parse_number(text):
    """(value, unit of the last digit) of a number as figures print it."""
    s = text.replace("\u2212", "-").replace("\u2009", "")
    mant, _, exp = s.partition("\u00d710")
    e = int(exp.translate(SUP)) if exp else 0
    decimals = len(mant.partition(".")[2])
    return float(mant) * 10 ** e, 10.0 ** (e - decimals)


def check_digits(tmp):
    scenes = sorted(f for f in os.listdir(os.path.join(ROOT, "scenes")) if f.endswith(".ini"))
    out = testlib.shipped_out()
    if out is None:
        out = os.path.join(tmp, "shipped")
        r = subprocess.run([APOGEE, "--force", "-o", out] +
                           [os.path.join(ROOT, "scenes", f) for f in scenes],
                           capture_output=True, text=True)
        check(r.returncode == 0, "the shipped scenes render: %s" % r.stderr[-300:])
    numbers = 0
    for f in scenes:
        path = os.path.join(out, f[:-4], "summary.json")
        for it in json.load(open(path))["items"]:
            err = it.get("error", {})
            q = it["quantities"]
            for t in it.get("texts", []):
                if t["role"] not in ("info", "annotation", "legend", "note"):
                    continue
                for m in NUMBER.finditer(t["text"]):
                    value, unit = parse_number(m.group())
                    for name, e in err.items():
                        vals = q[name] if isinstance(q[name], list) else [q[name]]
                        errs = e if isinstance(e, list) else [e]
                        for v, ev in zip(vals, errs):
                            if v is None or ev is None or v == 0:
                                continue
                            if abs(v - value) <= 0.5001 * unit:
                                numbers += 1
                                check(unit >= 2 * ev,
                                      "%s %s: '%s' shows %s to %g, its error is %.2e" % (
                                          f, it["name"], t["text"], name, unit, ev))
    check(numbers >= 20, "numbers of integrated quantities found in texts: %d" % numbers)


def body(tmp):
    check_task6(tmp)
    check_drag(tmp)
    check_atmosphere(tmp)
    check_planet(tmp)
    check_flat_planet(tmp)
    check_task7(tmp)
    check_defaults(tmp)
    check_task8(tmp)
    check_digits(tmp)
    print("worst relative errors against the references:")
    for (task, method), (rel, name, what) in sorted(worst.items()):
        print("  task %s %-6s %.1e  (%s, %s)" % (task, method, rel, name, what))


run_main("apogee-numerics-", body)
