#!/usr/bin/env bash
# --compare DIR against a baseline run (src/output/compare.c):
#
#   1. The same scene rendered again: exit 0, "0 changed", compare.json ok
#      with every item identical, no diff image; -q prints no table.
#   2. One parameter of one figure changed (u, axes fixed by xlim/ylim):
#      exit 1; the table and compare.json name that item, and only it, as
#      changed, with the param u and the quantities that moved; its
#      NAME.diff.png exists, its highlighted (magenta) pixels are exactly
#      the pixels where the two PNGs differ, some of them lie on the curve
#      inside the plot area, none in a tick label (the axes did not
#      change), and every other pixel is a grey fade (>= 191) of the new
#      image; rms and max equal numpy's.
#   3. A baseline quantity edited by 1e-12 relative: exit 0 (within, the
#      sha256 untouched); by 1e-6: exit 1, its rel difference reported;
#      --rtol 1e-3 passes it again; a quantity only in the baseline, or of
#      another type, is a change.
#   4. An animation with one changed parameter: a diff image per changed
#      frame in OUT/compare/SCENE/NAME/, the folder's "diff" its worst
#      frame's; a frame more is "new"; 60 changed
#      frames make only the 50 worst diff images (diffs_capped).
#   5. An item added and one removed: new and missing, exit 1.
#   6. PNGs: the scene file at another path (its Source text differs) is
#      within by the image data, undecoded; re-encoded (same pixels, other
#      bytes, decoded) is within; ten pixels
#      one level off are changed, --image-tol 1 makes them within and no
#      diff image; another size is changed with no diff image. A CSV
#      number 1e-13 off is within, another number changed.
#   7. A corrupt, a wrong-shaped and a symlinked baseline summary.json: a
#      message naming the file, exit 1, no crash, and the earlier
#      OUT/compare left as it was; malformed item fields are changes; the
#      baseline being OUT itself is refused; a scene without a baseline
#      folder is all new.
#
# Needs $APOGEE, $SOURCE_ROOT and python3 with numpy and PIL (the Debian
# packages python3-numpy and python3-pil). KEEP=1 keeps the folder.
set -u
APOGEE=${APOGEE:?set APOGEE to the apogee binary}
ROOT=${SOURCE_ROOT:?set SOURCE_ROOT to the source tree}
T=$(mktemp -d /tmp/apogee-compare-XXXXXX)
if [ -n "${KEEP:-}" ]; then echo "kept: $T"; else trap 'rm -rf "$T"' EXIT; fi
pass=0 fail=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }
check() { # description, then a command that must succeed
    local what=$1; shift
    if "$@"; then ok; else bad "$what"; fi
}

PY=/usr/bin/python3
[ -x "$PY" ] || PY=$(command -v python3 || true)
if [ -z "$PY" ] || ! "$PY" -c 'import numpy, PIL' 2>/dev/null; then
    bad "python3 with numpy and PIL is needed: install the Debian packages python3-numpy" \
        "and python3-pil (tools/install-deps.sh does)"
    echo "compare: $pass passed, $fail failed"; exit 1
fi

cd "$T" || exit 1
mkdir scenes
S=scenes/demo.ini   # always this path: the PNGs' Source text holds it

# The scene, with TRAJ_U, FLY_THETA, FLY_FRAMES and EXTRA (more items).
scene() {
    cat > "$S" <<EOF
[scene]
width = 320
height = 200
dpi = 50

[figure traj]
task = analytic
u = ${TRAJ_U:-10}
theta = 42
xlim = 0, 14
ylim = 0, 4

[figure range]
task = 7

[figure drag]
task = 9
width = 480
height = 300
csv = on

[animation fly]
task = analytic
u = 10
theta = ${FLY_THETA:-42}
frames = ${FLY_FRAMES:-5}
fps = 5
${EXTRA:-}
EOF
}

# run NAME ARGS...: apogee ARGS into NAME.out, NAME.err, NAME.rc.
run() {
    local name=$1; shift
    "$APOGEE" "$@" > "$T/$name.out" 2> "$T/$name.err"
    echo $? > "$T/$name.rc"
}
rc() { cat "$T/$1.rc"; }
expect_rc() { # name, expected exit status
    local got; got=$(rc "$1")
    if [ "$got" = "$2" ]; then ok; else
        bad "$1: exit $got, expected $2 (stderr: $(head -c 400 "$T/$1.err"))"; fi
}

cat > check.py <<'PYEOF'
"""check.py WHAT ARGS: the python side of test_compare.sh; prints FAIL
lines and exits non-zero on a failure."""
import hashlib, json, os, sys
import numpy as np
from PIL import Image

fails = []
def fail(msg):
    fails.append(msg)
    print("FAIL: " + msg)

def load(p):
    with open(p) as f:
        return json.load(f)

def rgb(p):
    return np.asarray(Image.open(p).convert("RGB")).astype(np.int32)

def item(rep, name):
    for it in rep["items"]:
        if it["scene"] == "demo" and it["name"] == name:
            return it
    fail("compare.json has no item demo/" + name)
    return {"files": [], "quantities": [], "params": [], "status": None}

def statuses(rep):
    return {it["name"]: it["status"] for it in rep["items"]}

what, args = sys.argv[1], sys.argv[2:]

if what == "identical":  # OUT: every item identical, counts agree
    rep = load(args[0] + "/compare/compare.json")
    st = statuses(rep)
    if set(st.values()) != {"identical"}:
        fail("not all identical: %s" % st)
    if rep["ok"] is not True or rep["counts"]["identical"] != len(st) or len(st) != 4:
        fail("counts/ok: %s %s" % (rep["counts"], rep["ok"]))
    if rep["rtol"] != 1e-9 or rep["image_tol"] != 0:
        fail("rtol/image_tol: %s %s" % (rep["rtol"], rep["image_tol"]))
    for root, dirs, files in os.walk(args[0] + "/compare"):
        if any(f.endswith(".diff.png") for f in files):
            fail("a diff image for identical items in " + root)

elif what == "moved":  # OUT BASE: traj changed by u; its diff image
    out, base = args
    rep = load(out + "/compare/compare.json")
    st = statuses(rep)
    want = {"traj": "changed", "range": "identical", "drag": "identical", "fly": "identical"}
    if st != want:
        fail("statuses %s, expected %s" % (st, want))
    if rep["ok"] is not False or rep["counts"]["changed"] != 1:
        fail("counts/ok: %s" % rep["counts"])
    it = item(rep, "traj")
    if [p["name"] for p in it["params"]] != ["u"] or it["params"][0]["base"] != 10 \
            or it["params"][0]["new"] != 10.5:
        fail("params: %s" % it["params"])
    q = {e["name"]: e for e in it["quantities"]}
    s0 = load(base + "/demo/summary.json")["items"][0]
    s1 = load(out + "/demo/summary.json")["items"][0]
    for k in ("R", "T"):
        if k not in q or q[k]["status"] != "changed" or q[k]["base"] != s0["quantities"][k] \
                or q[k]["new"] != s1["quantities"][k]:
            fail("quantity %s: %s" % (k, q.get(k)))
        else:
            a, b = s1["quantities"][k], s0["quantities"][k]
            if abs(q[k]["rel"] - abs(a - b) / max(abs(a), abs(b))) > 1e-12:
                fail("quantity %s rel %s" % (k, q[k]["rel"]))
    f = it["files"][0]
    if f["file"] != "traj.png" or f["status"] != "changed" or f["diff"] != "demo/traj.diff.png":
        fail("file entry: %s" % f)
    a, b = rgb(out + "/demo/traj.png"), rgb(base + "/demo/traj.png")
    d = np.abs(a - b)
    rms, mx = float(np.sqrt((d.astype(np.float64) ** 2).mean())), int(d.max())
    if abs(f["rms"] - rms) > 1e-9 * rms or f["max"] != mx:
        fail("rms/max %s %s, numpy's %s %s" % (f["rms"], f["max"], rms, mx))
    differ = d.max(axis=2) > 0
    if f["pixels"] != int(differ.sum()):
        fail("pixels %s, numpy's %d" % (f["pixels"], differ.sum()))
    diff = rgb(out + "/compare/demo/traj.diff.png")
    if diff.shape != a.shape:
        fail("diff image %s, the PNG %s" % (diff.shape, a.shape))
        sys.exit(1)
    hl = (diff[..., 0] == 255) & (diff[..., 1] == 0) & (diff[..., 2] == 255)
    if not hl.any():
        fail("no highlighted pixel")
    if (hl & ~differ).any():
        fail("%d highlighted pixels where the PNGs are equal" % (hl & ~differ).sum())
    if (differ & ~hl).any():
        fail("%d differing pixels not highlighted" % (differ & ~hl).sum())
    rest = diff[~hl]
    if not ((rest[:, 0] == rest[:, 1]) & (rest[:, 1] == rest[:, 2])).all() or rest.min() < 191:
        fail("the unchanged pixels are not a faded grey (min %d)" % rest.min())
    l, t, r, bt = s1["panels"][0]["plot_px"]
    inside = hl[int(t):int(bt), int(l):int(r)]
    colour = np.array(s1["series"][0]["color"])
    on_curve = (np.abs(a - colour).max(axis=2) < 40) | (np.abs(b - colour).max(axis=2) < 40)
    if inside.sum() < 20 or (hl & on_curve).sum() < 20:
        fail("highlighted pixels: %d in the plot area, %d on the curve" %
             (inside.sum(), (hl & on_curve).sum()))
    for tx in s1["texts"]:
        if tx["role"] in ("tick", "axis_label"):
            l, t, r, bt = tx["box"]
            if hl[int(t):int(bt), int(l):int(r)].any():
                fail("highlighted pixels in the unchanged %s %r" % (tx["role"], tx["text"]))

elif what == "edit":  # BASE NAME QUANTITY FACTOR: scale a quantity in the baseline
    p = args[0] + "/demo/summary.json"
    s = load(p)
    for it in s["items"]:
        if it["name"] == args[1]:
            it["quantities"][args[2]] *= float(args[3])
    with open(p, "w") as f:
        json.dump(s, f, indent=1)

elif what == "status":  # OUT NAME STATUS [QUANTITY QSTATUS RELMIN RELMAX]
    rep = load(args[0] + "/compare/compare.json")
    it = item(rep, args[1])
    if it["status"] != args[2]:
        fail("%s: %s, expected %s" % (args[1], it["status"], args[2]))
    if len(args) > 3:
        q = {e["name"]: e for e in it["quantities"]}.get(args[3])
        if not q or q["status"] != args[4] or not (float(args[5]) <= (q["rel"] or 0) <= float(args[6])):
            fail("%s.%s: %s" % (args[1], args[3], q))

elif what == "frames":  # OUT N_CHANGED N_NEW N_DIFFS CAPPED
    rep = load(args[0] + "/compare/compare.json")
    it = item(rep, "fly")
    f = it["files"][0]
    # "any": a count not checked (six frames sample the flight at other times)
    n, new, ndiff = (None if v == "any" else int(v) for v in args[1:4])
    capped = args[4] == "1"
    if it["status"] != "changed" or n not in (None, f["frames_changed"]) \
            or f["frames_new"] != new or ndiff not in (None, f["diffs"]) \
            or f["diffs_capped"] != capped or f["diffs"] > 50:
        fail("fly: %s" % {k: v for k, v in f.items() if k != "frame_files"})
    ndiff = f["diffs"]
    folder = args[0] + "/compare/demo/fly"
    have = sorted(os.listdir(folder)) if os.path.isdir(folder) else []
    listed = sorted(os.path.basename(e["diff"]) for e in f["frame_files"] if "diff" in e)
    if len(have) != ndiff or have != listed:
        fail("diff images %d in %s (%s), compare.json lists %d" % (len(have), folder,
             have[:3], len(listed)))
    changed = [e for e in f["frame_files"] if e["status"] == "changed"]
    drawn = [e["rms"] for e in changed if "diff" in e]
    undrawn = [e["rms"] for e in changed if "diff" not in e]
    if drawn and undrawn and min(drawn) < max(undrawn):
        fail("the diff images are not of the worst frames")
    if new and not any(e["status"] == "new" for e in f["frame_files"]):
        fail("no new frame listed")
    if "diff" not in f or not f["diff"].startswith("demo/fly/frame_"):
        fail("no folder diff: %s" % f.get("diff"))

elif what == "pixels":  # BASE MODE: rewrite the baseline's traj.png, and its sha256
    p = args[0] + "/demo/traj.png"
    im = np.asarray(Image.open(p).convert("RGB")).copy()
    if args[1] == "reencode":
        Image.fromarray(im.astype(np.uint8)).save(p, compress_level=9)
    elif args[1] == "ten":
        for k in range(10):
            y, x = 50 + k, 100 + 3 * k
            im[y, x, 1] = im[y, x, 1] - 1 if im[y, x, 1] > 0 else 1
        Image.fromarray(im.astype(np.uint8)).save(p)
    elif args[1] == "resize":
        Image.fromarray(im.astype(np.uint8)).resize((300, 200)).save(p)
    s = load(args[0] + "/demo/summary.json")
    with open(p, "rb") as f:
        s["items"][0]["sha256"]["traj.png"] = hashlib.sha256(f.read()).hexdigest()
    with open(args[0] + "/demo/summary.json", "w") as f:
        json.dump(s, f, indent=1)

elif what == "file":  # OUT ITEM STATUS KEY=VALUE...: the item's first file entry
    rep = load(args[0] + "/compare/compare.json")
    f = item(rep, args[1])["files"][0]
    if f["status"] != args[2]:
        fail("%s: %s, expected %s: %s" % (args[1], f["status"], args[2], f))
    for kv in args[3:]:
        k, v = kv.split("=", 1)
        got = f.get(k)
        if (v == "absent" and got is not None) or (v != "absent" and str(got) != v):
            fail("%s.%s = %r, expected %s" % (args[1], k, got, v))

elif what == "csv":  # BASE MODE: a number of drag.csv nudged (MODE rel) or replaced
    p = args[0] + "/demo/drag.csv"
    lines = open(p).read().split("\n")
    row = next(i for i, l in enumerate(lines) if l.startswith("series,")) + 5
    f = lines[row].split(",")
    f[3] = repr(float(f[3]) * (1 + 1e-13)) if args[1] == "rel" else "12345"
    lines[row] = ",".join(f)
    open(p, "w").write("\n".join(lines))
    s = load(args[0] + "/demo/summary.json")
    with open(p, "rb") as fh:
        s["items"][2]["sha256"]["drag.csv"] = hashlib.sha256(fh.read()).hexdigest()
    with open(args[0] + "/demo/summary.json", "w") as fh:
        json.dump(s, fh, indent=1)

elif what == "mangle":  # BASE: items with fields of the wrong types
    p = args[0] + "/demo/summary.json"
    s = load(p)
    s["items"][0]["files"] = "traj.png"
    s["items"][0]["quantities"] = [1, 2]
    s["items"][1]["sha256"] = 7
    s["items"][1]["params"] = None
    s["items"][2]["files"] = ["../../../../etc/passwd", 5, "drag.png", "drag.csv"]
    s["items"][2]["quantities"]["R_drag"] = {"deep": [[[1]]]}
    s["items"][3]["quantities"] = {"R": "eleven"}
    with open(p, "w") as f:
        json.dump(s, f)

sys.exit(1 if fails else 0)
PYEOF
py() { "$PY" "$T/check.py" "$@"; }

fresh_base() { rm -rf "$T/b"; cp -a "$T/base" "$T/b"; }

# ---- 1. identical ----
scene
run base -q -o base "$S"
expect_rc base 0
run same -o out --compare base "$S"
expect_rc same 0
check "identical: stdout says 0 changed" grep -q '^compare: 4 identical, 0 within tolerance, 0 changed, 0 new, 0 missing (baseline base)$' same.out
check "identical: compare.json" py identical out
run quiet -q -o out --compare base "$S"
expect_rc quiet 0
check "-q: no table" test ! -s quiet.out

# ---- 2. one parameter of one figure ----
TRAJ_U=10.5 scene
run moved -o out --compare base "$S"
expect_rc moved 1
check "moved: the table names traj as changed" grep -Eq '^changed +demo/traj +traj.png rms .*params u' moved.out
check "moved: only traj is changed" test "$(grep -c '^changed ' moved.out)" = 1
check "moved: no other item listed" test "$(grep -Ec '^(within|new|missing) ' moved.out)" = 0
check "moved: the count line" grep -q '^compare: 3 identical, 0 within tolerance, 1 changed, 0 new, 0 missing' moved.out
check "moved: the diff image" test -f out/compare/demo/traj.diff.png
check "moved: compare.json and the diff image's pixels" py moved out base
scene

# ---- 3. quantities and rtol ----
fresh_base
py edit b traj R 1.000000000001
run q12 -o out --compare b "$S"
expect_rc q12 0
check "1e-12: within" py status out traj within R within 5e-13 2e-12
check "1e-12: the table says within" grep -Eq '^within +demo/traj +quantities R \(rel 1e-12\)' q12.out
fresh_base
py edit b traj R 1.000001
run q6 -o out --compare b "$S"
expect_rc q6 1
check "1e-6: changed" py status out traj changed R changed 5e-7 2e-6
check "1e-6: the table names it" grep -Eq '^changed +demo/traj +quantities R \(rel 1e-06\)' q6.out
run q6rtol -o out --compare b --rtol 1e-3 "$S"
expect_rc q6rtol 0
check "--rtol 1e-3: within" py status out traj within R within 5e-7 2e-6
run q6rtol2 -o out --compare b --rtol 1e-7 "$S"
expect_rc q6rtol2 1

# ---- 4. an animation ----
FLY_THETA=45 scene
run anim -o out --compare base "$S"
expect_rc anim 1
check "animation: one diff per frame" py frames out 5 0 5 0
check "animation: the table" grep -Eq '^changed +demo/fly +fly 5 of 5 frames changed, rms' anim.out
FLY_FRAMES=6 scene
run anim6 -o out --compare base "$S"
expect_rc anim6 1
check "animation: a frame more is new" py frames out any 1 any 0
# 60 changed frames: only the 50 worst get diff images.
FLY_FRAMES=60 scene
run base60 -q -o base60 "$S"
FLY_FRAMES=60 FLY_THETA=45 scene
run anim60 -q -o out --compare base60 "$S"
expect_rc anim60 1
check "animation: 50 of 60 diff images" py frames out 60 0 50 1
scene

# ---- 5. new and missing items ----
sed -i '/^\[figure range\]/,/^$/d' "$S"
printf '\n[figure extra]\ntask = 4\n' >> "$S"
run newmiss -o out --compare base "$S"
expect_rc newmiss 1
check "new: the table" grep -Eq '^new +demo/extra +only in this run' newmiss.out
check "missing: the table" grep -Eq '^missing +demo/range +only in the baseline' newmiss.out
check "new/missing: the count line" grep -q '^compare: 3 identical, 0 within tolerance, 0 changed, 1 new, 1 missing' newmiss.out
check "new: compare.json" py status out extra new
check "missing: compare.json" py status out range missing
scene

# ---- 6. PNG and CSV contents ----
mkdir elsewhere && cp "$S" elsewhere/demo.ini
run moved_scene -o out --compare base elsewhere/demo.ini
expect_rc moved_scene 0
check "the scene at another path: within by image data" \
    py file out traj within by="image data" rms=0 max=0 diff=absent
check "the scene at another path: the animation's frames" \
    grep -Eq '^within +demo/fly +fly 5 of 5 frames within, same pixels' moved_scene.out
check "the scene at another path: the count line" \
    grep -q '^compare: 0 identical, 4 within tolerance, 0 changed' moved_scene.out
fresh_base
py pixels b reencode
run reenc -o out --compare b "$S"
expect_rc reenc 0
check "re-encoded: within, same pixels" py file out traj within rms=0 max=0 diff=absent
check "re-encoded: the table" grep -Eq '^within +demo/traj +traj.png same pixels' reenc.out
fresh_base
py pixels b ten
run ten -o out --compare b "$S"
expect_rc ten 1
check "ten pixels: changed" py file out traj changed max=1 pixels=10 diff=demo/traj.diff.png
run tentol -o out --compare b --image-tol 1 "$S"
expect_rc tentol 0
check "--image-tol 1: within, no diff image" py file out traj within max=1 pixels=10 diff=absent
check "--image-tol 1: no diff file" test ! -e out/compare/demo/traj.diff.png
fresh_base
py pixels b resize
run size -o out --compare b "$S"
expect_rc size 1
check "another size: changed, no diff" py file out traj changed diff=absent
check "another size: the note" grep -q 'size 320x200, the baseline.s 300x200' out/compare/compare.json
fresh_base
py csv b rel
run csv1 -o out --compare b "$S"
expect_rc csv1 0
check "CSV 1e-13: within" grep -Eq '^within +demo/drag +drag.csv within' csv1.out
fresh_base
py csv b other
run csv2 -o out --compare b "$S"
expect_rc csv2 1
check "CSV another number: changed" grep -Eq '^changed +demo/drag +drag.csv at line [0-9]+, field 4' csv2.out

# ---- 7. broken baselines ----
run good -q -o out --compare base "$S"
cp out/compare/compare.json good.json
fresh_base
printf '{"version": "0.1.0", "items": [{"name": "traj",' > b/demo/summary.json
run corrupt -o out --compare b "$S"
expect_rc corrupt 1
check "corrupt: the message names the file" grep -q 'b/demo/summary.json: not valid JSON' corrupt.err
check "corrupt: the earlier report stays" cmp -s good.json out/compare/compare.json
echo '{"items": {"name": "traj"}}' > b/demo/summary.json
run shape -o out --compare b "$S"
expect_rc shape 1
check "wrong shape: the message" grep -q 'b/demo/summary.json: not an apogee summary' shape.err
echo '{"items": [{"name": 3}]}' > b/demo/summary.json
run noname -o out --compare b "$S"
expect_rc noname 1
check "a nameless item: the message" grep -q 'b/demo/summary.json: item 0 of "items" has no "name"' noname.err
cp base/demo/summary.json b/real.json
rm b/demo/summary.json
ln -s ../real.json b/demo/summary.json
run link -o out --compare b "$S"
expect_rc link 1
check "a symlinked summary is not followed" grep -q 'b/demo/summary.json: cannot open: is a symbolic link' link.err
fresh_base
py mangle b
run mangled -o out --compare b "$S"
expect_rc mangled 1
check "mangled: no error, only changes" test -z "$(grep -E '^apogee: |ERROR|runtime error' mangled.err)"
for name in traj range drag fly; do
    check "mangled: $name is changed" py status out $name changed
done
check "mangled: the unsafe file name is ignored" grep -q 'not a plain file name is ignored' out/compare/compare.json
run self -o out --compare out "$S"
expect_rc self 2
check "the baseline is OUT: refused" grep -q "is the output folder itself" self.err
rm -rf b && mkdir b
run nobase -o out --compare b "$S"
expect_rc nobase 1
check "no baseline folder: all new" grep -q '^compare: 0 identical, 0 within tolerance, 0 changed, 4 new, 0 missing' nobase.out
run nodir -o out --compare "$T/nonexistent" "$S"
expect_rc nodir 2
check "a missing baseline: the message" grep -q -e '--compare .*nonexistent: No such file or directory' nodir.err

echo "compare: $pass passed, $fail failed"
[ $fail -eq 0 ]
