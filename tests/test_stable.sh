#!/usr/bin/env bash
# Stable bytes (issue 13): one scene gives byte-identical outputs (PNGs,
# PDF, SVG, EPS, summary.json) however its path is spelled: bare, absolute,
# with ./ and //, through .. and through a symlinked folder. The outputs
# name it relative to the current folder (or by its file name when it lies
# outside), never as typed.
set -u
APOGEE=${APOGEE:?}
ROOT=${SOURCE_ROOT:?}
T=$(mktemp -d /tmp/apogee-stable-XXXXXX)
trap 'rm -rf "$T"' EXIT
fail=0
ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fail=1; }

mkdir -p "$T/work/sub" "$T/elsewhere"
cp "$ROOT/scenes/task2.ini" "$T/work/sub/bpho.ini"
ln -s "$T/work/sub" "$T/work/link"
cd "$T/work" || exit 1
i=0
for spelling in sub/bpho.ini "$T/work/sub/bpho.ini" ./sub/bpho.ini .//sub//bpho.ini \
                sub/../sub/bpho.ini link/bpho.ini; do
    i=$((i + 1))
    "$APOGEE" -q -o "$T/out$i" --only trajectory --format png,pdf,svg,eps "$spelling" ||
        bad "apogee failed on '$spelling'"
    (cd "$T/out$i/bpho" && sha256sum trajectory.png trajectory.pdf trajectory.svg trajectory.eps \
        summary.json) >"$T/sums$i"
    if [ "$i" -gt 1 ]; then
        if cmp -s "$T/sums1" "$T/sums$i"; then ok "'$spelling' gives the bytes of 'sub/bpho.ini'"
        else bad "'$spelling' gives other bytes: $(diff "$T/sums1" "$T/sums$i" | tr '\n' ' ')"; fi
    fi
done
scene=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["scene"])' \
        "$T/out1/bpho/summary.json")
[ "$scene" = "sub/bpho.ini" ] && ok "summary.json names the scene sub/bpho.ini" ||
    bad "summary.json names the scene '$scene', not sub/bpho.ini"
grep -aq 'sub/bpho.ini \[figure trajectory\]' "$T/out1/bpho/trajectory.png" &&
    ok "the PNG's Source is 'sub/bpho.ini [figure trajectory]'" ||
    bad "the PNG's Source does not name sub/bpho.ini"
# Outside the current folder: the file name alone, from anywhere.
cd "$T/elsewhere" || exit 1
"$APOGEE" -q -o "$T/outside" --only trajectory "$T/work/sub/bpho.ini" || bad "apogee failed"
scene=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["scene"])' \
        "$T/outside/bpho/summary.json")
[ "$scene" = "bpho.ini" ] && ok "a scene outside the current folder is named bpho.ini" ||
    bad "a scene outside the current folder is named '$scene'"
# summary.json's sha256 of each file (a folder: `sha256sum *` in it, hashed)
# is what sha256sum says, for figures, vector files and an animation.
"$APOGEE" -q -o "$T/hashes" --format png,pdf "$T/work/sub/bpho.ini" || bad "apogee failed"
sums=$(/usr/bin/python3 - "$T/hashes/bpho" <<'PY'
import hashlib, json, os, sys
d = sys.argv[1]
bad = n = 0
for it in json.load(open(os.path.join(d, "summary.json")))["items"]:
    for f in it["files"]:
        p = os.path.join(d, f)
        if os.path.isdir(p):
            lines = "".join("%s  %s\n" % (hashlib.sha256(open(os.path.join(p, x), "rb").read()).hexdigest(), x)
                            for x in sorted(os.listdir(p)))
            want = hashlib.sha256(lines.encode()).hexdigest()
        else:
            want = hashlib.sha256(open(p, "rb").read()).hexdigest()
        n += 1
        if it.get("sha256", {}).get(f) != want:
            bad += 1
            print("mismatch:", f)
print("checked", n, "bad", bad)
PY
)
case $sums in
    "checked "*" bad 0") ok "summary.json's sha256 of every file is right ($sums)" ;;
    *) bad "summary.json's sha256: $sums" ;;
esac
# Messages still name the file as typed.
printf '[figure f]\ntask = 2\nthta = 3\n' >"$T/work/sub/bad.ini"
msg=$(cd "$T/work" && "$APOGEE" -q -o "$T/bad" ./sub//bad.ini 2>&1)
case $msg in
    ./sub//bad.ini:3:*) ok "errors name the path as typed ($msg)" ;;
    *) bad "errors do not name './sub//bad.ini:3:': $msg" ;;
esac
exit $fail
