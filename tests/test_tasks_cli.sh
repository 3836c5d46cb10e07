#!/usr/bin/env bash
# Every shipped scene renders, each item's legend in summary.json has the
# entries docs/tasks.md lists for its task, and its quantities are exactly
# those its task declares; edge-case inputs give clear
# errors or figures, never NaN in summary.json.
set -u
APOGEE=${APOGEE:?set APOGEE to the apogee binary}
ROOT=${SOURCE_ROOT:?set SOURCE_ROOT to the source tree}
T=$(mktemp -d /tmp/apogee-tasks-XXXXXX)
trap 'rm -rf "$T"' EXIT
pass=0 fail=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }

# The shipped scenes' summaries: tests/render_shipped.sh's run when meson
# gives it (SHIPPED_OUT; this test only reads it), else a run here.
if [ -n "${SHIPPED_OUT:-}" ] && [ -d "$SHIPPED_OUT" ]; then
    ln -s "$SHIPPED_OUT" "$T/out"; rc=0
else
    "$APOGEE" -q -o "$T/out" "$ROOT"/scenes/*.ini; rc=$?
fi
[ $rc -eq 0 ] && ok || bad "shipped scenes: exit $rc"

# legend SCENE ITEM PATTERN...: every pattern matches one legend entry.
legend() {
    local scene=$1 item=$2; shift 2
    python3 - "$T/out/$scene/summary.json" "$item" "$@" <<'PY' && ok || bad "legend of $scene/$item"
import json, re, sys
path, item, patterns = sys.argv[1], sys.argv[2], sys.argv[3:]
s = json.load(open(path))
it = [i for i in s["items"] if i["name"] == item][0]
entries = it["legend"]
missing = [p for p in patterns if not any(re.search(p, e) for e in entries)]
if missing:
    print("missing %s in %s" % (missing, entries), file=sys.stderr)
    sys.exit(1)
PY
}
legend task1 trajectory "Fixed-step model: Δt = 0.02 s" "^Launch \(0, 2\) m$" "^Landing: R = [0-9.]+ m, T = [0-9.]+ s$"
legend task2 trajectory "^Trajectory$" "^Apogee \(5.069, 3.282\) m$" "^Range R = 11.15 m"
legend task3 target "^Low ball: θ = [0-9.]+°" "^High ball: θ = [0-9.]+°" "^Minimum speed: θ = [0-9.]+°, u = [0-9.]+ m/s" "^Target \(1000, 300\) m$"
legend task4 maxrange "^θ = 60°: R = " "^Maximum range: θ = [0-9.]+°, Rₘₐₓ = "
legend task5 envelope "^Bounding parabola$" "^Reachable at u = 150 m/s$" "^Maximum range: θ = 45°" "^High ball" "^Low ball" "^Minimum speed" "^Launch" "^Target"
legend task6 arclength "^θ = 60°: s = [0-9.]+ m$" "^Maximum range, θ = [0-9.]+°: s = " "^Path length s\(θ\)$" "^Range R\(θ\)$" "^Longest path: θ = [0-9.]+°, s = "
legend task7 rangetime "^θ = 30.0°$" "^θ = 45.0°$" "^θ = 60.0°$" "^θ = 70.5°$" "^θ = 78.0°$" "^θ = 85.0°$" "^Local maximum of r$" "^Local minimum of r$"
legend task8 bounce "^Path: e = 0.7, 6 rebounds$" "^Contacts: 7, the last at t = [0-9.]+ s"
legend task9 drag "^With drag$" "^Without drag$"
legend task10 atmosphere "^No drag$" "^Drag, constant ρ₀$" "^Drag, thinning air$"
legend task10 paris-gun "^No drag$" "^Drag, constant ρ₀$" "^Drag, thinning air$"

# Quantities: every item of every task's scene (scenes/taskN*.ini, the
# tasks being those --keys lists) reports exactly the quantities its task
# declares (the reports table of `apogee --keys N`), those with a `when`
# exactly when it holds: a key's value in params, or another quantity's.
python3 - "$T/out" "$APOGEE" "$ROOT" <<'PY' && ok || bad "quantity names"
import glob, json, os, re, subprocess, sys
out, apogee, root = sys.argv[1:4]
keys = subprocess.run([apogee, "--keys"], capture_output=True, text=True, check=True).stdout
tasks = [int(n) for n in re.findall(r"^#### Task (\d+) `", keys, re.M)]
bad = []
if not tasks:
    bad.append("apogee --keys lists no tasks")
def declared(n):
    text = subprocess.run([apogee, "--keys", str(n)], capture_output=True, text=True,
                          check=True).stdout
    rows = text[text.index("| reports |"):].splitlines()[2:]
    decl = {}
    for row in rows:
        m = re.match(r"^\| `([^`]+)` \| [^|]* \| (always|when `([^`]+)`) \|", row)
        if m:
            decl[m.group(1)] = m.group(3)
    return decl
def holds(when, params, q):
    if when is None:
        return True
    name, value = [w.strip() for w in when.split("=")]
    if name in params:
        return str(params[name]) == value
    return name in q and not isinstance(q[name], (list, dict)) and q[name] == float(value)
for n in tasks:
    decl = declared(n)
    if not decl:
        bad.append("task %d declares no quantities" % n)
    scenes = sorted(glob.glob("%s/scenes/task%d.ini" % (root, n)) +
                    glob.glob("%s/scenes/task%d_*.ini" % (root, n)))
    if not scenes:
        bad.append("task %d has no scene scenes/task%d.ini" % (n, n))
    for scene in scenes:
        stem = os.path.splitext(os.path.basename(scene))[0]
        items = [i for i in json.load(open("%s/%s/summary.json" % (out, stem)))["items"]
                 if i["task"] == n]
        if not items:
            bad.append("%s has no item of task %d" % (scene, n))
        for it in items:
            q, p = it["quantities"], it["params"]
            if "sweep" in it:  # arrays a combination: the names only
                want = {k for k, w in decl.items() if w is None}
                if not want <= set(q) or not set(q) <= set(decl):
                    bad.append("%s/%s: %s, declared %s" % (stem, it["name"], sorted(q), sorted(decl)))
                continue
            want = {k for k, w in decl.items() if holds(w, p, q)}
            if set(q) != want:
                bad.append("%s/%s: reports %s it should not, lacks %s" % (stem, it["name"],
                           sorted(set(q) - want), sorted(want - set(q))))
ex = json.load(open("%s/task7/summary.json" % sys.argv[1]))["items"][0]["quantities"]["extrema"]
if sorted(round(e["theta"], 6) for e in ex) != [78, 85]:
    bad.append("task7 extrema at %s" % [e["theta"] for e in ex])
if len(json.load(open("%s/task8/summary.json" % sys.argv[1]))["items"][0]["quantities"]["contacts"]) != 7:
    bad.append("task8 contacts")
# Task 10: H only for the isothermal atmosphere (R T0 / (M g), docs/tasks.md's
# constants); thinner air never shortens the range.
for it in json.load(open("%s/task10/summary.json" % sys.argv[1]))["items"]:
    p, q = it["params"], it["quantities"]
    if p["atmosphere"] == "isothermal":
        H = 8.314462618 * p["T0"] / (0.0289644 * p["g"])
        if not abs(q.get("H", 0) - H) <= 1e-12 * H:
            bad.append("task10/%s: H = %s, expected %.12g" % (it["name"], q.get("H"), H))
    elif "H" in q:
        bad.append("task10/%s: H reported for atmosphere = %s" % (it["name"], p["atmosphere"]))
    if not q.get("R_alt", 0) >= q.get("R_const", 1):
        bad.append("task10/%s: R_alt %s < R_const %s" % (it["name"], q.get("R_alt"), q.get("R_const")))
if {i["params"]["atmosphere"] for i in json.load(open("%s/task10/summary.json" % sys.argv[1]))["items"]} != {"isothermal", "isa"}:
    bad.append("task10: the scene lacks an isothermal or an isa item")
if bad:
    print("missing:", bad, file=sys.stderr)
    sys.exit(1)
PY

# Edge cases: each renders (exit 0) with only finite numbers in summary.json.
cat > "$T/edges.ini" <<'EOF2'
[figure t2_flat]
task = 2
theta = 0
h = 5
[figure t2_steep]
task = 2
theta = 89.999
[figure t4_flat]
task = 4
theta = 0
[figure t4_steep]
task = 4
theta = 89.99
[figure t3_h0]
task = 3
h = 0
[figure t3_close]
task = 3
X = 0.001
Y = 0
[figure t3_far]
task = 3
u = 50
[figure t5_far]
task = 5
u = 50
[figure t5_close]
task = 5
X = 0.001
Y = 0.5
[figure t6_flat]
task = 6
theta = 0
[figure t6_steep]
task = 6
theta = 89.99
h = 0
[figure t7_one]
task = 7
angles = 90
[figure t8_e0]
task = 8
e = 0
[figure t8_h0]
task = 8
h = 0
theta = 30
[figure t9_strong]
task = 9
cd = 1000
m = 0.001
[figure t9_nodrag]
task = 9
cd = 0
[figure t9_rk4]
task = 9
method = rk4
[figure t1_big_dt]
task = 1
dt = 100
[figure t10_h]
task = 10
h = 500
[figure t10_flat]
task = 10
theta = 0
h = 20
[figure t10_nearflat]
task = 10
theta = 0.01
h = 20
[figure t10_vacuum]
task = 10
rho0 = 0
[figure t10_vacuum_isa]
task = 10
rho0 = 0
atmosphere = isa
[figure t10_inverse]
task = 10
gravity = inverse_square
[figure t10_above_isa]
task = 10
atmosphere = isa
h = 1e5
u = 100
EOF2
"$APOGEE" -o "$T/edges" "$T/edges.ini" > /dev/null 2> "$T/stderr"; rc=$?
[ $rc -eq 0 ] && ! grep -v "warning:" "$T/stderr" | grep -q . && ok ||
    bad "edge cases: exit $rc: $(cat "$T/stderr")"
grep -q "warning: Target out of reach" "$T/stderr" && ok || bad "out-of-reach warning on stderr"
python3 - "$T/edges/edges/summary.json" <<'PY' && ok || bad "edge cases: non-finite numbers or a wrong value"
import json, math, sys
text = open(sys.argv[1]).read()
if "null" in text or "NaN" in text or "Infinity" in text:
    print("summary holds null/NaN/Infinity", file=sys.stderr)
    sys.exit(1)
s = json.loads(text)
def walk(v, where):
    if isinstance(v, dict):
        for k, x in v.items():
            walk(x, where + "." + k)
    elif isinstance(v, list):
        for i, x in enumerate(v):
            walk(x, "%s[%d]" % (where, i))
    elif isinstance(v, float) and not math.isfinite(v):
        print("non-finite at", where, file=sys.stderr)
        sys.exit(1)
walk(s, "summary")
q = {i["name"]: i["quantities"] for i in s["items"]}
assert q["t3_far"]["reachable"] == 0 and "theta_low" not in q["t3_far"], q["t3_far"]
assert q["t8_e0"]["contacts"] == [q["t8_e0"]["t_end"]], q["t8_e0"]
assert abs(q["t9_nodrag"]["R_drag"] - q["t9_nodrag"]["R_free"]) < 1e-9 * q["t9_nodrag"]["R_free"]
assert abs(q["t9_strong"]["R_drag"] - 0.0016) < 0.0002, q["t9_strong"]
# Task 10, only what holds whatever the integrator: thinner air never
# shortens the range; drag lowers the apogee, which is never below the
# launch (with uniform gravity the drag-free one, h + (u sin theta)^2 / 2g,
# bounds it); the drag-free flight with uniform gravity is the parabola;
# with no air (rho0 = 0) all three flights are that parabola; inverse-square
# gravity, weaker at every height, carries the drag-free ball further.
p = {i["name"]: i["params"] for i in s["items"]}
def parabola(p):
    u, th, h, g = p["u"], math.radians(p["theta"]), p["h"], p["g"]
    T = (u * math.sin(th) + math.sqrt((u * math.sin(th)) ** 2 + 2 * g * h)) / g
    return u * math.cos(th) * T, T, h + (u * math.sin(th)) ** 2 / (2 * g)
def near(a, b, rel=1e-9):
    return abs(a - b) <= rel * abs(b)
for n in [n for n in q if n.startswith("t10_")]:
    Q, P = q[n], p[n]
    R, T, ya = parabola(P)
    assert Q["R_alt"] >= Q["R_const"], (n, Q)
    for k in ("y_apogee_const", "y_apogee_alt"):
        assert Q[k] >= P["h"], (n, k, Q)
        assert P["gravity"] != "uniform" or Q[k] <= ya * (1 + 1e-12), (n, k, Q, ya)
    if P["gravity"] == "uniform":
        assert near(Q["R_free"], R) and near(Q["T_free"], T), (n, Q, R, T)
    assert ("H" in Q) == (P["atmosphere"] == "isothermal"), (n, Q)
assert q["t10_flat"]["y_apogee_const"] == 20 and q["t10_flat"]["y_apogee_alt"] == 20, q["t10_flat"]
for n in ("t10_vacuum", "t10_vacuum_isa"):
    Q = q[n]
    R, T, ya = parabola(p[n])
    for k in ("R_const", "R_alt"):
        assert near(Q[k], Q["R_free"]), (n, k, Q)
    for k in ("T_const", "T_alt"):
        assert near(Q[k], Q["T_free"]), (n, k, Q)
    for k in ("y_apogee_const", "y_apogee_alt"):
        assert near(Q[k], ya), (n, k, Q, ya)
R, T, _ = parabola(p["t10_inverse"])
assert q["t10_inverse"]["R_free"] > R and q["t10_inverse"]["T_free"] > T, (q["t10_inverse"], R, T)
PY
for f in "$T"/edges/edges/*.png; do
    pngcheck -q "$f" > /dev/null && ok || bad "pngcheck $(basename "$f")"
done

# Bad values specific to tasks 3-9 name their key.
printf '[figure f]\ntask = 7\nangles = 30, x, 60\n' > "$T/list.ini"
"$APOGEE" -o "$T/o1" "$T/list.ini" 2> "$T/stderr"; rc=$?
[ $rc -eq 2 ] && grep -q "^$T/list.ini:3: \[figure f\] angles (element 2): 'x' is not a number" "$T/stderr" &&
    ok || bad "bad list element: $(cat "$T/stderr")"
printf '[figure f]\ntask = 7\nangles = 30,,60\n' > "$T/list2.ini"
"$APOGEE" -o "$T/o2" "$T/list2.ini" 2> "$T/stderr"; rc=$?
[ $rc -eq 2 ] && grep -q "angles: empty element" "$T/stderr" && ok || bad "empty list element: $(cat "$T/stderr")"
printf '[figure f]\ntask = 9\nmethod = rk5\n' > "$T/method.ini"
"$APOGEE" -o "$T/o3" "$T/method.ini" 2> "$T/stderr"; rc=$?
[ $rc -eq 2 ] && grep -q "method: 'rk5' is not one of verlet,rk4,rk45; did you mean 'rk4'?" "$T/stderr" &&
    ok || bad "bad method: $(cat "$T/stderr")"
printf '[figure f]\ntask = 8\ne = 1\n' > "$T/e.ini"
"$APOGEE" -o "$T/o4" "$T/e.ini" 2> "$T/stderr"; rc=$?
[ $rc -eq 2 ] && grep -q "e: 1 is out of range" "$T/stderr" && ok || bad "e = 1: $(cat "$T/stderr")"
[ ! -e "$T/o1" ] && [ ! -e "$T/o2" ] && [ ! -e "$T/o3" ] && [ ! -e "$T/o4" ] && ok || bad "output written on error"

echo "test_tasks_cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
