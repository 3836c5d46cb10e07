#!/usr/bin/env bash
# Safety tests of how a run replaces OUT/SCENE (src/output/stage.c): a
# SIGKILL at any moment (also during --compare and --gallery), a full disk, planted symlinks and concurrent runs
# only ever leave one complete run under the real names, never a mix or a
# partial file, never a write through a link, and no hidden leftovers once
# a later run has finished.
# Needs $APOGEE (the binary) and $SOURCE_ROOT; pngcheck and /usr/bin/python3
# with PIL. The disk-full part mounts a tmpfs (as root); where it cannot, it
# limits the file size instead (ulimit -f; SAFETY_NO_MOUNT=1 forces that).
set -u
umask 022 # a committed folder gets 0777 less the umask; a private one 0700
APOGEE=${APOGEE:?set APOGEE to the apogee binary}
ROOT=${SOURCE_ROOT:?set SOURCE_ROOT to the source tree}
PY=/usr/bin/python3
T=$(mktemp -d /tmp/apogee-safety-XXXXXX)
MNT=""
HELD="" # a run of ours stopped with SIGSTOP, while it is
cleanup() {
    local p
    [ -n "$HELD" ] && kill -KILL "$HELD" 2> /dev/null
    for p in $(jobs -p); do kill -KILL "$p" 2> /dev/null; done # our own, still running
    wait 2> /dev/null
    [ -n "$MNT" ] && umount "$MNT" 2> /dev/null
    rm -rf "$T"
}
trap cleanup EXIT
trap 'exit 143' TERM INT
pass=0 fail=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }
# is WHAT TEST...: ok when the test holds, else bad WHAT.
is() { local what=$1; shift; if "$@"; then ok; else bad "$what"; fi; }
# vok WHAT CMD...: ok when CMD (verify, no_leftovers) succeeds, else bad
# with its reasons.
vok() { local what=$1; shift; if "$@"; then ok; else bad "$what: $(head -c 2000 "$T/verify.err")"; fi; }
shopt -s nullglob

# ---------------------------------------------------------------- helpers

cat > "$T/verify.py" <<'EOF'
"""manifest DIR FILE: write DIR's tree (paths, kinds, md5) as JSON.
check DIR [--decode|--pngcheck] LABEL=MANIFEST...: DIR holds one complete
run (and, given manifests, is byte for byte one of them: prints its LABEL);
--decode: every PNG decodes with PIL and passes pngcheck, --pngcheck: the
latter only."""
import hashlib, json, os, stat, subprocess, sys

def tree(top):
    m = {}
    for dirpath, dirs, files in os.walk(top):
        for n in dirs + files:
            p = os.path.join(dirpath, n)
            r = os.path.relpath(p, top)
            st = os.lstat(p)
            if stat.S_ISLNK(st.st_mode):
                m[r] = "link:" + os.readlink(p)
            elif stat.S_ISDIR(st.st_mode):
                m[r] = "dir"
            elif stat.S_ISREG(st.st_mode):
                with open(p, "rb") as f:
                    m[r] = hashlib.md5(f.read()).hexdigest()
            else:
                m[r] = "other"
    return m

def check(top, decode, refs):
    errs = []
    try:
        st = os.lstat(top)
    except OSError as e:
        return [str(e)], None
    if not stat.S_ISDIR(st.st_mode):
        return ["%s is not a folder (mode %o)" % (top, st.st_mode)], None
    m = tree(top)
    for r, kind in sorted(m.items()):
        if any(c.startswith(".") for c in r.split("/")):
            errs.append("hidden entry under the real folder: " + r)
        if kind.startswith("link:") or kind == "other":
            errs.append("not a file or folder: %s (%s)" % (r, kind))
    try:
        with open(os.path.join(top, "summary.json"), "rb") as f:
            s = json.loads(f.read())
        items = s["items"]
    except Exception as e:
        return errs + ["summary.json: %r" % e], None
    want = {"summary.json"}
    for it in items:
        for f in it.get("files", []):
            want.add(f)
            if f not in m:
                errs.append("summary lists %s, which is missing" % f)
        if it.get("kind") == "animation":
            name, n = it["name"], it.get("frames")
            frames = sorted(r for r in m if r.startswith(name + "/"))
            exp = ["%s/frame_%05d.png" % (name, i) for i in range(n or 0)]
            if frames != exp:
                errs.append("%s: %d frame files, summary says %s frames; differences "
                            "%s" % (name, len(frames), n,
                                    sorted(set(frames) ^ set(exp))[:4]))
            want.update(exp)
    stray = sorted(set(m) - want)
    if stray:
        errs.append("files no summary entry names: %s" % stray[:5])
    pngs = [os.path.join(top, r) for r in sorted(m) if r.endswith(".png")]
    for p in pngs:
        with open(p, "rb") as f:
            d = f.read()
        if not d.startswith(b"\x89PNG\r\n\x1a\n") or not d.endswith(b"IEND\xaeB`\x82"):
            errs.append("not a whole PNG: " + p)
    if decode == "--decode" and pngs:
        from PIL import Image
        for p in pngs:
            try:
                with Image.open(p) as im:
                    im.load()
            except Exception as e:
                errs.append("%s: PIL: %s" % (p, e))
    if decode and pngs:
        for i in range(0, len(pngs), 500):
            r = subprocess.run(["pngcheck", "-q"] + pngs[i:i + 500],
                               capture_output=True, text=True)
            if r.returncode != 0:
                errs.append("pngcheck: " + (r.stdout + r.stderr)[:300])
    match = None
    for label, path in refs:
        with open(path) as f:
            if json.load(f) == m:
                match = label
    if match is None and refs:
        errs.append("the folder is none of the complete runs %s (summary: scene %s, "
                    "frames %s; %d entries)" % ([l for l, _ in refs], s.get("scene"),
                    [it.get("frames") for it in items], len(m)))
    return errs, match

if sys.argv[1] == "manifest":
    with open(sys.argv[3], "w") as f:
        json.dump(tree(sys.argv[2]), f, sort_keys=True)
else:
    top, rest = sys.argv[2], sys.argv[3:]
    refs = [a.split("=", 1) for a in rest if not a.startswith("--")]
    decode = ([a for a in rest if a in ("--decode", "--pngcheck")] + [None])[0]
    errs, match = check(top, decode, refs)
    for e in errs:
        print(e, file=sys.stderr)
    print(match or "-")
    sys.exit(1 if errs else 0)
EOF

# verify DIR [--decode|--pngcheck] LABEL=MANIFEST...: DIR is one complete run; sets
# MATCH to the label of the manifest it equals ("-" for none); the reasons
# of a failure are in $T/verify.err.
verify() {
    MATCH=$("$PY" "$T/verify.py" check "$@" 2> "$T/verify.err")
}
manifest() { "$PY" "$T/verify.py" manifest "$1" "$2"; }

# no_leftovers OUT STEM: OUT holds STEM alone (no .STEM.tmp-*, .STEM.old-*)
# and nothing under OUT/STEM is hidden.
no_leftovers() {
    local extra hidden
    extra=$(ls -A "$1" | grep -vx -- "$2")
    hidden=$(find "$1/$2" -name '.*' | head -3)
    [ -z "$extra" ] && [ -z "$hidden" ] && return 0
    echo "leftovers in $1: $extra $hidden" > "$T/verify.err"
    return 1
}

# anim FILE FRAMES [KEY=VALUE...]: a tiny animation scene, item "a".
anim() {
    local f=$1 n=$2 kv
    shift 2
    mkdir -p "$(dirname "$f")"
    { printf '[scene]\nwidth = 160\nheight = 100\n[animation a]\ntask = bounce\nframes = %s\n' "$n"
      for kv in "$@"; do printf '%s = %s\n' "${kv%%=*}" "${kv#*=}"; done; } > "$f"
}

# exited PID: whether the process has finished (a zombie counts). No fork,
# so that the polls below are fine-grained.
exited() {
    local st
    read -r st 2> /dev/null < "/proc/$1/stat" || return 0
    st=${st##*) }
    [ "${st%% *}" = Z ]
}

# ref NAME SCENE: render SCENE alone, check it (complete, every PNG
# decodes) and keep its manifest as $T/NAME.json.
ref() {
    local stem; stem=$(basename "$2" .ini)
    "$APOGEE" -q -o "$T/ref-$1" "$2" 2> /dev/null
    vok "reference $1" verify "$T/ref-$1/$stem" --decode
    manifest "$T/ref-$1/$stem" "$T/$1.json"
}

# ------------------------------------------------- 1. SIGKILL at any moment
# Versions of 1000 and 900 frames (other scene paths: summary and PNG
# metadata differ too) alternate. Each rerun is killed at a moment: when its
# private folder holds k frames, when it holds the last one (the summary
# and the swap come next), or when the real folder has changed (the swap
# done, the old run being deleted). It is stopped there first, so that what the kill
# finds can be told: a private folder still 0700 is before the swap. OUT/s
# must then be exactly one of the two complete runs, the old one before the
# swap and the new one after it; the next run to completion leaves nothing
# hidden.
t_start=$SECONDS
V1=$T/v1000/s.ini V2=$T/v900/s.ini
anim "$V1" 1000
anim "$V2" 900
ref r900 "$V2"
OUT=$T/crash
"$APOGEE" -q -o "$OUT" "$V1" 2> /dev/null; rc=$?
is "run A: exit $rc" [ $rc -eq 0 ]
vok "run A" verify "$OUT/s" --decode
is "run A: OUT/s has mode $(stat -c %a "$OUT/s"), expected 755 (umask 022)" [ "$(stat -c %a "$OUT/s")" = 755 ]
manifest "$OUT/s" "$T/r1000.json"
refs=("r1000=$T/r1000.json" "r900=$T/r900.json")
targets=(1 swapped 200 350 last 500 650 800 swapped 990)
killed=0 before=0 hits=""
state=r1000
for i in "${!targets[@]}"; do
    tg=${targets[$i]}
    if [ $state = r1000 ]; then new=r900 scene=$V2; else new=r1000 scene=$V1; fi
    last=$(printf 'frame_%05d.png' $((${new#r} - 1)))
    "$APOGEE" -q -j 1 -o "$OUT" "$scene" 2> /dev/null &
    pid=$!
    tmp=$OUT/.s.tmp-$pid
    t0=$SECONDS
    while ! exited "$pid" && [ $((SECONDS - t0)) -lt 60 ]; do
        case $tg in
            last) # the last frame is being written, or the summary
                [ -e "$tmp/a/$last" -o -e "$tmp/summary.json" ] && break ;;
            swapped) # the old run has a frame_00950, the new one not, or back
                if [ $new = r900 ]; then [ -e "$OUT/s/a/frame_00950.png" ] || break
                else [ -e "$OUT/s/a/frame_00950.png" ] && break; fi ;;
            *) f=("$tmp"/a/frame_*.png); [ ${#f[@]} -ge "$tg" ] && break ;;
        esac
    done
    kill -STOP "$pid" 2> /dev/null
    mode=$(stat -c %a "$tmp" 2> /dev/null)
    { kill -KILL "$pid"; wait "$pid"; } 2> /dev/null # no "Killed" notice
    rc=$?
    what="kill $((i + 1)) at $tg ($state -> $new)"
    if [ $rc -eq 0 ]; then
        expect=$new phase="finished first"
    elif [ $tg = swapped ]; then
        expect=$new phase="after the swap"
    elif [ "$mode" = 700 ]; then
        expect=$state phase="before the swap"
        before=$((before + 1))
    else
        expect="" phase="at the swap" # either
    fi
    [ $rc -eq 137 ] && killed=$((killed + 1))
    hits+=" $tg($phase${mode:+, ${tmp##*/} left})"
    is "$what: exit $rc, expected 137 (SIGKILL) or 0" [ $rc -eq 137 -o $rc -eq 0 ]
    # (a)-(c): only whole PNGs (pngcheck inflates and checks every chunk),
    # one whole run, a summary that matches it.
    vok "$what: OUT/s is not one complete run" verify "$OUT/s" --pngcheck "${refs[@]}"
    # Before the swap the old run is there, after it the new one.
    is "$what ($phase): OUT/s holds $MATCH, expected ${expect:-either}" [ -z "$expect" -o "$MATCH" = "$expect" ]
    # Nothing else beside it but hidden leftovers of this stem.
    others=$(ls -A "$OUT" | grep -vxE 's|\.s\.(tmp|old)-[0-9]+')
    is "$what: unexpected entries in OUT: $others" [ -z "$others" ]
    # (d) a run to completion: the new run is in place, no leftovers.
    "$APOGEE" -q -o "$OUT" "$scene" 2> "$T/err"; rc=$?
    is "$what: the next run: exit $rc $(head -3 "$T/err")" [ $rc -eq 0 ]
    vok "$what: after the next run" verify "$OUT/s" "${refs[@]}"
    is "$what: after the next run OUT/s holds $MATCH, expected $new" [ "$MATCH" = $new ]
    vok "$what: after the next run" no_leftovers "$OUT" s
    state=$new
done
echo "crash: ${#targets[@]} reruns:$hits"
# A loaded machine may let a run finish before the poll sees its moment;
# most must really be killed, and the k-frame ones (7) before the swap, in
# a private folder of mode 0700, or this part proves nothing.
is "only $killed of ${#targets[@]} reruns were killed before they finished" [ $killed -ge 6 ]
is "only $before of 7 reruns killed at k frames were killed before the swap in a 0700 folder" [ $before -ge 5 ]
# A swap cut short on a file system without RENAME_EXCHANGE (the old run
# moved aside first): OUT/s missing beside .s.old-DEADPID. The next run
# puts it back before it starts, so an --only run of another item keeps
# the old item's file.
anim "$T/two/s.ini" 20
printf '[figure f]\ntask = 2\nwidth = 160\nheight = 100\n' >> "$T/two/s.ini"
O2=$T/putback
"$APOGEE" -q -o "$O2" "$T/two/s.ini" 2> /dev/null
cp "$O2/s/f.png" "$T/f.png"
sh -c 'exit 0' & dead=$!; wait $dead
mv "$O2/s" "$O2/.s.old-$dead"
"$APOGEE" -q -o "$O2" --only a "$T/two/s.ini" 2> "$T/err"; rc=$?
is "put back: exit $rc $(head -3 "$T/err")" [ $rc -eq 0 ]
is "put back: the kept f.png is not the old one" cmp -s "$O2/s/f.png" "$T/f.png"
vok "put back" verify "$O2/s"
vok "put back" no_leftovers "$O2" s
echo "crash part: $((SECONDS - t_start)) s"

# SIGKILL during --compare and --gallery (issue 24): OUT/compare is one
# whole report or none, index.html one whole page or none, never a part;
# the next run leaves nothing hidden. OUT/s holds the 1000 frames, the
# baseline the 900 of ref-r900, so the comparison has every frame to do.
t_start=$SECONDS
report_ok() { # OUT: compare.json parses and every PNG in OUT/compare is whole
    [ -e "$1/compare" ] || return 0
    "$PY" -c 'import json, sys; json.load(open(sys.argv[1]))' "$1/compare/compare.json" \
        2> /dev/null || return 1
    find "$1/compare" -name '*.png' -print0 | xargs -0 -r pngcheck -q > /dev/null 2>&1
}
# (tail's newline: the $() drops it; the page ends "</html>\n")
page_ok() { [ ! -e "$1/index.html" ] || [ "$(tail -c 8 "$1/index.html" | od -An -c | tr -d ' ')" = '</html>\n' ]; }
"$APOGEE" -q -o "$OUT" "$V1" 2> /dev/null
for i in 1 2 3 4 5 6 7 8; do
    "$APOGEE" -q -o "$OUT" --compare "$T/ref-r900" "$V1" > /dev/null 2>&1 &
    pid=$!
    sleep "0.$((i * 11))"
    { kill -KILL "$pid"; wait "$pid"; } 2> /dev/null
    is "compare kill $i: OUT/compare is one whole report or none" report_ok "$OUT"
    others=$(ls -A "$OUT" | grep -vxE 's|compare|\.(s|compare)\.(tmp|old)-[0-9]+')
    is "compare kill $i: unexpected entries in OUT: $others" [ -z "$others" ]
    "$APOGEE" -q -o "$OUT" --compare "$T/ref-r900" "$V1" > /dev/null 2>&1; rc=$?
    is "compare kill $i: the next comparison: exit $rc, expected 1 (changed)" [ $rc -eq 1 ]
    is "compare kill $i: after it, a whole report" report_ok "$OUT"
    hidden=$(ls -A "$OUT" | grep '^\.' | head -3)
    is "compare kill $i: after it, leftovers in OUT: $hidden" [ -z "$hidden" ]
done
for i in 1 2 3 4 5 6; do
    "$APOGEE" -q -o "$OUT" --gallery "$V1" > /dev/null 2>&1 &
    pid=$!
    sleep "0.0$((i * 3))"
    { kill -KILL "$pid"; wait "$pid"; } 2> /dev/null
    is "gallery kill $i: index.html is one whole page or none" page_ok "$OUT"
    "$APOGEE" -q -o "$OUT" --gallery "$V1" > /dev/null 2>&1; rc=$?
    is "gallery kill $i: the next page: exit $rc" [ $rc -eq 0 ]
    is "gallery kill $i: after it, a whole page" sh -c "[ -s '$OUT/index.html' ]" && page_ok "$OUT"
    hidden=$(ls -A "$OUT" | grep '^\.' | head -3)
    is "gallery kill $i: after it, leftovers in OUT: $hidden" [ -z "$hidden" ]
done
echo "compare and gallery kills: $((SECONDS - t_start)) s"

# ------------------------------------------------------------ 2. disk full
# On a 2 MB tmpfs: a rerun that does not fit fails with exit 1, naming the
# file under OUT/s and "No space left on device", and leaves the old run
# byte for byte, with nothing hidden left. The same when only the last
# file (summary.json) does not fit, by space and by inodes.
t_start=$SECONDS
D=$T/full
mkdir -p "$D"
# expect_full WHAT FILE-ERE REASON: the run of $scene fails cleanly.
expect_full() {
    "$APOGEE" -q -o "$D" "$scene" > /dev/null 2> "$T/err"; local rc=$?
    local at; at=$(printf '%s' "$D/s/" | sed 's/[].[\*^$()+?{|]/\\&/g')
    is "disk $1: exit $rc, expected 1: $(head -3 "$T/err")" [ $rc -eq 1 ]
    is "disk $1: no message naming $D/s/$2 with '$3': $(head -3 "$T/err")" \
        grep -Eq "$at$2: .*$3" "$T/err"
    is "disk $1: no 'is left as it was': $(cat "$T/err")" grep -Fq "$D/s is left as it was" "$T/err"
    vok "disk $1: the old run" verify "$D/s" "small=$T/small.json"
    is "disk $1: OUT/s holds $MATCH, expected the old run" [ "$MATCH" = small ]
    vok "disk $1" no_leftovers "$D" s
}
if [ -z "${SAFETY_NO_MOUNT:-}" ] && mount -t tmpfs -o size=2m tmpfs "$D" 2> /dev/null; then
    MNT=$D
    anim "$T/small/s.ini" 100            # 0.8 MB
    anim "$T/big/s.ini" 300              # 2.4 MB: with the old run, too much
    anim "$T/same/s.ini" 100 u=6         # as big as the small one
    "$APOGEE" -q -o "$D" "$T/small/s.ini" 2> "$T/err"; rc=$?
    is "disk: the small run: exit $rc $(head -3 "$T/err")" [ $rc -eq 0 ]
    manifest "$D/s" "$T/small.json"
    scene=$T/big/s.ini
    expect_full "frames" 'a/frame_[0-9]{5}\.png' "No space left on device"
    # Room for the frames of "same" exactly, not for its summary.json
    # (tmpfs counts the pages of file data only).
    "$APOGEE" -q -o "$T/ref-same" "$T/same/s.ini" 2> /dev/null
    pages=0
    for f in "$T"/ref-same/s/a/*.png; do pages=$((pages + ($(stat -c %s "$f") + 4095) / 4096)); done
    used=$(df -B4096 --output=used "$D" | tail -1)
    mount -o remount,size=$(((used + pages) * 4096)) "$D"
    scene=$T/same/s.ini
    expect_full "summary (space)" 'summary\.json' "No space left on device"
    # The same by inodes: the private folder, a/ and the frames, no more.
    inodes=$(df --output=iused "$D" | tail -1)
    mount -o remount,size=8m,nr_inodes=$((inodes + 2 + 100)) "$D"
    expect_full "summary (inodes)" 'summary\.json' "No space left on device"
    # With room again, the big run goes in.
    mount -o remount,nr_inodes=10000 "$D"
    "$APOGEE" -q -o "$D" "$T/big/s.ini" 2> "$T/err"; rc=$?
    is "disk: with room, the big run: exit $rc $(head -3 "$T/err")" [ $rc -eq 0 ]
    vok "disk: with room, the big run" verify "$D/s"
    is "disk: with room, the big run has $(ls "$D/s/a" | wc -l) frames" [ "$(ls "$D/s/a" | wc -l)" -eq 300 ]
    vok "disk: with room, the big run" no_leftovers "$D" s
    umount "$D" && MNT=""
else
    # No tmpfs: a file size limit (RLIMIT_FSIZE, with SIGXFSZ ignored so
    # that write fails with EFBIG, "File too large") stops the big frames.
    echo "disk: no tmpfs, using ulimit -f"
    anim "$T/small/s.ini" 20
    anim "$T/big/s.ini" 3 width=1600 height=1000
    "$APOGEE" -q -o "$D" "$T/small/s.ini" 2> "$T/err"; rc=$?
    is "disk: the small run: exit $rc $(head -3 "$T/err")" [ $rc -eq 0 ]
    manifest "$D/s" "$T/small.json"
    scene=$T/big/s.ini
    APOGEE_REAL=$APOGEE
    APOGEE=$T/limited
    printf '#!/bin/bash\nulimit -f 40\ntrap "" XFSZ\nexec "%s" "$@"\n' "$APOGEE_REAL" > "$APOGEE"
    chmod +x "$APOGEE"
    expect_full "frames" 'a/frame_[0-9]{5}\.png' "File too large"
    APOGEE=$APOGEE_REAL
fi
echo "disk part: $((SECONDS - t_start)) s"

# -------------------------------------------------------------- 3. symlinks
# Links planted where a run looks: inside OUT/g in place of its outputs,
# and as OUT/.g.tmp-N and OUT/.g.old-N for the next few hundred process ids
# (the run's own among them). No victim outside OUT may change (nor gain a
# file), and the run succeeds or fails cleanly.
t_start=$SECONDS
V=$T/victim
mkdir -p "$V/dir"
echo "victim file" > "$V/file"
echo "victim two" > "$V/file2"
echo '{"items": []}' > "$V/dir/summary.json"
echo "keep me" > "$V/dir/data"
manifest "$V" "$T/victim.json"
victim_same() { manifest "$V" "$T/victim-now.json" && cmp -s "$T/victim.json" "$T/victim-now.json"; }
G1=$T/links1/g.ini G2=$T/links2/g.ini
anim "$G1" 20
printf '[figure f]\ntask = 2\nwidth = 160\nheight = 100\n' >> "$G1"
anim "$G2" 30
printf '[figure f]\ntask = 2\nwidth = 160\nheight = 100\nu = 12\n' >> "$G2"
ref g1 "$G1"
ref g2 "$G2"
# plant OUT: links .g.tmp-N and .g.old-N to the victim folder for the 400
# process ids after the planter's (ids are given out in turn, so the next
# run's is very likely among them); sets FIRST and LAST.
plant() {
    read -r FIRST LAST < <("$PY" -c '
import os, sys
first = os.getpid() + 1
for n in range(first, first + 400):
    for kind in ("tmp", "old"):
        p = "%s/.g.%s-%d" % (sys.argv[1], kind, n)
        if not os.path.lexists(p):
            os.symlink(sys.argv[2], p)
print(first, first + 399)' "$1" "$V/dir")
}
# rerun WHAT OUT SCENE LABEL: the victims stay the same; on success OUT/g
# is the complete run LABEL, without any link; on failure apogee said why
# and left OUT/g as it was.
rerun() {
    local what=$1 o=$2 rc
    manifest "$o/g" "$T/before.json"
    "$APOGEE" -q -o "$o" "$3" > /dev/null 2> "$T/err" & local pid=$!
    wait $pid; rc=$?
    is "links $what: a victim outside OUT changed: $(ls -la "$V" "$V/dir")" victim_same
    is "links $what: exit $rc: $(head -3 "$T/err")" [ $rc -le 2 ]
    if [ $rc -eq 0 ]; then
        vok "links $what: after success" verify "$o/g" "g1=$T/g1.json" "g2=$T/g2.json"
        is "links $what: OUT/g holds $MATCH, expected $4" [ "$MATCH" = "$4" ]
    else
        is "links $what: failed (exit $rc) without a message" [ -s "$T/err" ]
        manifest "$o/g" "$T/after.json"
        is "links $what: failed (exit $rc) and changed OUT/g" cmp -s "$T/before.json" "$T/after.json"
    fi
    # Its own pid's planted link was removed (not followed, not kept).
    [ $rc -ne 0 ] || is "links $what: OUT/.g.tmp-$pid is left" [ ! -e "$o/.g.tmp-$pid" -a ! -L "$o/.g.tmp-$pid" ]
    [ "$pid" -ge "${FIRST:-0}" ] && [ "$pid" -le "${LAST:-0}" ] && inrange=yes || inrange=no
    echo "links $what: exit $rc; apogee's pid $pid; planted ${FIRST:-none}..${LAST:-} (its own among them: $inrange)"
}
L=$T/out-links
"$APOGEE" -q -o "$L" "$G1" 2> /dev/null
# (a1) outputs replaced by links to the victim file, another link beside.
rm "$L/g/a/frame_00003.png" "$L/g/f.png"
ln -s "$V/file" "$L/g/a/frame_00003.png"
ln -s "$V/file" "$L/g/f.png"
ln -s "$V/file2" "$L/g/a/frame_00025.png"
plant "$L"
rerun "outputs are links" "$L" "$G2" g2
# (a2) the animation's folder a link to the victim folder.
rm -r "$L/g/a"
ln -s "$V/dir" "$L/g/a"
plant "$L"
rerun "a/ is a link" "$L" "$G1" g1
# (a3) summary.json a link: OUT/g no longer looks like a run's folder.
rm "$L/g/summary.json"
ln -s "$V/file2" "$L/g/summary.json"
plant "$L"
rerun "summary.json is a link" "$L" "$G2" g2
# (a4) OUT/g missing and a dead run's .g.old-N (what a swap cut short
# leaves) a link to the victim folder: a link is no run's folder, so it is
# not put back as OUT/g; the run renders a real folder (or fails cleanly,
# saying why, with no link in place).
L2=$T/out-links2
mkdir -p "$L2"
sh -c 'exit 0' & dead=$!; wait $dead
ln -s "$V/dir" "$L2/.g.old-$dead"
"$APOGEE" -q -o "$L2" "$G1" > /dev/null 2> "$T/err"; rc=$?
is "links .old: a victim outside OUT changed" victim_same
is "links .old: a planted .g.old link was put back: OUT/g is a link to $(readlink "$L2/g")" [ ! -L "$L2/g" ]
is "links .old: exit $rc: $(head -3 "$T/err")" [ $rc -le 2 ]
if [ $rc -eq 0 ]; then
    vok "links .old" verify "$L2/g" "g1=$T/g1.json"
    vok "links .old" no_leftovers "$L2" g
else
    is "links .old: exit $rc without a message" [ -s "$T/err" ]
fi
# (b) OUT/g itself a link to the victim folder (which even holds a
# summary.json): exit 2, nothing touched, nothing created.
L3=$T/out-links3
mkdir -p "$L3"
ln -s "$V/dir" "$L3/g"
"$APOGEE" -q -o "$L3" "$G1" > /dev/null 2> "$T/err"; rc=$?
is "links OUT/g: exit $rc, expected 2: $(head -3 "$T/err")" [ $rc -eq 2 ]
is "links OUT/g: no 'is a symbolic link': $(cat "$T/err")" grep -q "g: is a symbolic link" "$T/err"
is "links OUT/g: a victim outside OUT changed" victim_same
is "links OUT/g: OUT changed: $(ls -A "$L3")" [ "$(ls -A "$L3")" = g -a -L "$L3/g" ]
echo "links part: $((SECONDS - t_start)) s"

# ----------------------------------------------------------- 4. concurrency
# Two scene files with one stem, into one OUT: both succeed (the second
# waits), OUT/s is one of them whole, nothing is left; --no-wait fails. A
# run caught writing is held with SIGSTOP, so that the others find the lock
# taken however fast or slow the machine is.
t_start=$SECONDS
C1=$T/dir1/s.ini C2=$T/dir2/s.ini C3=$T/dir3/s.ini
anim "$C1" 300
anim "$C2" 200 u=6
anim "$C3" 100 u=7
ref c1 "$C1"
ref c2 "$C2"
ref c3 "$C3"
refs=("c1=$T/c1.json" "c2=$T/c2.json" "c3=$T/c3.json")
# stop_writing PID: once its private folder holds a frame, stop it there
# (it holds the lock); returns non-zero if it finished first.
stop_writing() {
    local t0=$SECONDS f
    while ! exited "$1" && [ $((SECONDS - t0)) -lt 60 ]; do
        f=("$OC/.s.tmp-$1"/a/frame_*.png)
        [ ${#f[@]} -ge 1 ] && kill -STOP "$1" && HELD=$1 && break
    done
    # Stopped while writing, its private folder holds a/ (the empty folder
    # it replaces in a new OUT does not) and is 0700.
    [ -d "$OC/.s.tmp-$1/a" ] || return 1
    local mode; mode=$(stat -c %a "$OC/.s.tmp-$1")
    is "stopped writer: its private folder has mode $mode, expected 700" [ "$mode" = 700 ]
}
# waits PID FILE: until run PID has said in FILE that it waits (or ended).
waits() {
    local t0=$SECONDS
    until grep -q "another apogee run is writing this folder; waiting" "$2"; do
        exited "$1" || [ $((SECONDS - t0)) -ge 60 ] && return 1
        sleep 0.02
    done
}
# (1) started together.
OC=$T/conc1
"$APOGEE" -q -o "$OC" "$C1" 2> "$T/e1" & p1=$!
"$APOGEE" -q -o "$OC" "$C2" 2> "$T/e2" & p2=$!
wait $p1; r1=$?; wait $p2; r2=$?
is "together: exit $r1 and $r2: $(cat "$T/e1" "$T/e2")" [ $r1 -eq 0 -a $r2 -eq 0 ]
vok "together" verify "$OC/s" "${refs[@]}"
echo "concurrency: started together, OUT/s holds $MATCH"
vok "together" no_leftovers "$OC" s
# (2) the second starts while the first writes: it says it waits, goes on
# when the first is done, and its run is the one in place at the end.
OC=$T/conc2
"$APOGEE" -q -o "$OC" "$C1" 2> "$T/e1" & p1=$!
stop_writing $p1; st=$?
is "one after another: the first run was never seen writing" [ $st -eq 0 ]
"$APOGEE" -o "$OC" "$C2" > /dev/null 2> "$T/e2" & p2=$!
waits $p2 "$T/e2"; st=$?
kill -CONT $p1; HELD=""
wait $p1; r1=$?; wait $p2; r2=$?
is "one after another: exit $r1 and $r2: $(cat "$T/e1" "$T/e2")" [ $r1 -eq 0 -a $r2 -eq 0 ]
is "one after another: the second did not say it waits: $(cat "$T/e2")" [ $st -eq 0 ]
vok "one after another" verify "$OC/s" "${refs[@]}"
is "one after another: OUT/s holds $MATCH, expected c2" [ "$MATCH" = c2 ]
vok "one after another" no_leftovers "$OC" s
# (3) three at once on an existing folder: two wait on the old folder and,
# after the swap, lock the new one in turn.
OC=$T/conc3
"$APOGEE" -q -o "$OC" "$C3" 2> /dev/null
"$APOGEE" -q -o "$OC" "$C2" 2> "$T/e1" & p1=$!
"$APOGEE" -q -o "$OC" "$C1" 2> "$T/e2" & p2=$!
"$APOGEE" -q -o "$OC" "$C2" 2> "$T/e3" & p3=$!
wait $p1; r1=$?; wait $p2; r2=$?; wait $p3; r3=$?
is "three: exit $r1 $r2 $r3: $(cat "$T/e1" "$T/e2" "$T/e3")" [ $r1 -eq 0 -a $r2 -eq 0 -a $r3 -eq 0 ]
vok "three" verify "$OC/s" "${refs[@]}"
is "three: OUT/s holds $MATCH, the run that was there before" [ "$MATCH" != c3 ]
vok "three" no_leftovers "$OC" s
# (4) --no-wait while the first writes: exit 1 at once; the first goes on.
OC=$T/conc4
"$APOGEE" -q -o "$OC" "$C1" 2> "$T/e1" & p1=$!
stop_writing $p1; st=$?
is "--no-wait: the first run was never seen writing" [ $st -eq 0 ]
"$APOGEE" -q --no-wait -o "$OC" "$C2" > /dev/null 2> "$T/e2"; r2=$?
kill -CONT $p1; HELD=""
wait $p1; r1=$?
is "--no-wait: exit $r2, expected 1: $(cat "$T/e2")" [ $r2 -eq 1 ]
is "--no-wait: no message: $(cat "$T/e2")" grep -q "another apogee run is writing this folder" "$T/e2"
is "--no-wait: the first run: exit $r1 $(cat "$T/e1")" [ $r1 -eq 0 ]
vok "--no-wait" verify "$OC/s" "${refs[@]}"
is "--no-wait: OUT/s holds $MATCH, expected c1" [ "$MATCH" = c1 ]
vok "--no-wait" no_leftovers "$OC" s
# (5) the writer is killed while the second waits: the lock goes with it,
# the second takes over and, finding the dead run's private folder, deletes
# it. The killed run's parent is slow to reap it (here a python that reaps
# on SIGUSR1 only): a zombie is a dead process, its folder a leftover like
# any other.
OC=$T/conc5
mkdir -p "$OC"
"$PY" -c '
import os, signal, sys
signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGUSR1})
pid = os.fork()
if pid == 0:
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGUSR1})
    os.execv(sys.argv[2], sys.argv[2:])
with open(sys.argv[1], "w") as f:
    f.write("%d\n" % pid)
signal.sigwait({signal.SIGUSR1})
os.waitpid(pid, 0)' "$T/p1" "$APOGEE" -q -o "$OC" "$C1" 2> /dev/null & parent=$!
until [ -s "$T/p1" ]; do sleep 0.02; done
p1=$(cat "$T/p1")
stop_writing $p1; st=$?
is "killed writer: the first run was never seen writing" [ $st -eq 0 ]
"$APOGEE" -o "$OC" "$C2" > /dev/null 2> "$T/e2" & p2=$!
waits $p2 "$T/e2"; st=$?
is "killed writer: the second did not say it waits: $(cat "$T/e2")" [ $st -eq 0 ]
kill -KILL $p1; HELD=""
wait $p2; r2=$?
is "killed writer: the second run: exit $r2 $(cat "$T/e2")" [ $r2 -eq 0 ]
vok "killed writer" verify "$OC/s" "${refs[@]}"
is "killed writer: OUT/s holds $MATCH, expected c2" [ "$MATCH" = c2 ]
vok "killed writer, its zombie not reaped yet" no_leftovers "$OC" s
kill -USR1 $parent # now it is reaped
wait $parent
"$APOGEE" -q -o "$OC" "$C3" 2> /dev/null; rc=$?
is "killed writer: a later run: exit $rc" [ $rc -eq 0 ]
vok "killed writer: a later run" no_leftovers "$OC" s
echo "concurrency part: $((SECONDS - t_start)) s"

echo "test_safety: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
