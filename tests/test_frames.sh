#!/usr/bin/env bash
# Animation frames (issue 14), from the command line, decoded with PIL
# (tests/frames_check.py):
#  - a 40-frame animation of every task (those `apogee --keys` lists) at
#    640x400 and 120-frame ones of tasks 2 and 8 at 1600x1000
#    (tests/scenes/frames.ini, with an item tN a task added); the task
#    animations through the band encoder (png_level 2, the default) and
#    plain libpng (png_level = 4): every frame decodes to the same pixels;
#  - the same bytes (sha256 of every file) with -j 1, 2 and 4 and from a
#    second run that draws every frame whole (APOGEE_WHOLE_FRAMES=1; big8
#    in the -j 2 run alone; big2 stands for it);
#  - a steady trail: tasks 2 and 8 at 1600x1000, from frame to frame only
#    pixels near the old and new ball, the trail's new end, the clock and
#    newly revealed marks change, under 6% of the rows on average;
#  - reveal: task 8's contact markers and task 2's apogee and landing
#    marks and annotations appear at their times; with reveal = off from
#    frame 0;
#  - hostile keys: a speed that makes more than 100000 frames (exit 2,
#    FILE:LINE and `speed`), duration = 0.001 (one frame), speed with
#    frames (frames wins).
set -u
APOGEE=${APOGEE:?}
ROOT=${SOURCE_ROOT:?}
# Python without meson's MALLOC_PERTURB_ fill byte, which doubles NumPy's
# time (tests/meson.build); apogee keeps it.
PY="env MALLOC_PERTURB_=0 /usr/bin/python3"
CHECK="$ROOT/tests/frames_check.py"
$PY -c 'import PIL, numpy' 2> /dev/null || {
    echo "FAIL: python3 with numpy and PIL is needed: install the Debian packages python3-numpy" \
        "and python3-pil (tools/install-deps.sh does)" >&2; exit 1; }
T=$(mktemp -d /tmp/apogee-frames-XXXXXX)
trap 'rm -rf "$T"' EXIT
pass=0 fail=0
ok() { pass=$((pass+1)); }
bad() { fail=$((fail+1)); echo "FAIL: $*"; }
count() { ls "$1" 2> /dev/null | grep -c '^frame_[0-9]\{5\}\.png$'; }
sums() { (cd "$1" && find . -type f -name '*.png' | LC_ALL=C sort | xargs sha256sum); }

# The scene: tests/scenes/frames.ini and an animation tN of every task N.
tasks=$("$APOGEE" --keys | sed -n 's/^#### Task \([0-9]*\) `.*/\1/p')
[ -n "$tasks" ] || { echo "FAIL: apogee --keys lists no tasks"; exit 1; }
items=$(for n in $tasks; do printf 't%s ' "$n"; done)
mkdir -p "$T/scene" "$T/libpng"
SCENE="$T/scene/frames.ini"
{
    cat "$ROOT/tests/scenes/frames.ini"
    for n in $tasks; do printf '\n[animation t%s]\ntask = %s\nframes = 40\n' "$n" "$n"; done
} > "$SCENE"
# The same scene with png_level = 4 (plain libpng), under the same stem.
sed 's/^\[scene\]$/[scene]\npng_level = 4/' "$SCENE" > "$T/libpng/frames.ini"
grep -q '^png_level = 4$' "$T/libpng/frames.ini" || { echo "FAIL: no png_level in the copy"; exit 1; }

# The runs after the first leave out big8, which big2 stands for; libpng's
# (4x slower) has the task animations alone (test_png_frames checks the
# two encoders at every size, 1600x1000 among them, on the same buffers).
only=$(for n in $items big2; do printf -- '--only %s ' $n; done)
only_tasks=$(for n in $items; do printf -- '--only %s ' $n; done)
"$APOGEE" -q -j 2 -o "$T/j2" "$SCENE" 2> "$T/err" && ok || bad "-j 2: $(cat "$T/err")"
for j in 1 4; do
    "$APOGEE" -q -j $j $only -o "$T/j$j" "$SCENE" 2> "$T/err" && ok || bad "-j $j: $(cat "$T/err")"
done
APOGEE_WHOLE_FRAMES=1 "$APOGEE" -q -j 2 $only -o "$T/again" "$SCENE" 2> "$T/err" && ok ||
    bad "second run, whole frames: $(cat "$T/err")"
"$APOGEE" -q -j 2 $only_tasks -o "$T/lib" "$T/libpng/frames.ini" 2> "$T/err" && ok || bad "png_level 4: $(cat "$T/err")"
echo "rendered in ${SECONDS} s"

# Every item has its frames.
nframes=0
for name in $items big2 big8; do
    want=40
    case $name in big*) want=120 ;; esac
    nframes=$((nframes + want))
    n=$(count "$T/j2/frames/$name")
    [ "$n" = $want ] && ok || bad "$name: $n frames, want $want"
done

# Byte-identical across thread counts and runs.
sums "$T/j2" > "$T/j2.sum"
[ "$(wc -l < "$T/j2.sum")" -ge $nframes ] && ok || bad "only $(wc -l < "$T/j2.sum") PNGs"
grep -v '^[0-9a-f]*  \./frames/big8/' "$T/j2.sum" > "$T/j2-no-big8.sum"
for o in j1 j4 again; do
    sums "$T/$o" > "$T/$o.sum"
    if cmp -s "$T/j2-no-big8.sum" "$T/$o.sum"; then ok; else
        bad "$o: frames differ from -j 2's: $(diff "$T/j2-no-big8.sum" "$T/$o.sum" | grep -c '^>') files," \
            "e.g. $(diff "$T/j2-no-big8.sum" "$T/$o.sum" | grep '^>' | head -1)"
    fi
done

# Band encoder against libpng, pixel for pixel.
$PY "$CHECK" pixels "$T/j2" "$T/lib" frames && ok || bad "band encoder against libpng (above)"
echo "compared in ${SECONDS} s"

# A steady trail.
$PY "$CHECK" steady "$T/j2" frames big2 big8 && ok || bad "steady trail (above)"
echo "steady checked in ${SECONDS} s"

# Reveal: on against off, 12 frames of task 2 (the ball far from the
# landing in the frame before it), 60 of task 8.
cat > "$T/reveal.ini" << 'EOF'
[scene]
width = 800
height = 500
[animation r2]
task = 2
frames = 12
[animation r2off]
task = 2
frames = 12
reveal = off
[animation r8]
task = 8
frames = 60
[animation r8off]
task = 8
frames = 60
reveal = off
[animation r9]
task = 9
frames = 4
width = 1600
height = 1000
[animation r9off]
task = 9
frames = 4
width = 1600
height = 1000
reveal = off
EOF
"$APOGEE" -q -o "$T/rv" "$T/reveal.ini" 2> "$T/err" && ok || bad "reveal scene: $(cat "$T/err")"
$PY "$CHECK" reveal "$T/rv" reveal r2 r2off && ok || bad "task 2 reveal (above)"
$PY "$CHECK" reveal "$T/rv" reveal r8 r8off && ok || bad "task 8 reveal (above)"
$PY "$CHECK" reveal "$T/rv" reveal r9 r9off && ok || bad "task 9 Results box reveal (above)"

# Hostile and edge keys.
cat > "$T/slow.ini" << 'EOF'
[animation slow]
task = 2
width = 320
height = 200
fps = 30
speed = 0.0001
EOF
"$APOGEE" -q -o "$T/slow" "$T/slow.ini" > /dev/null 2> "$T/err"; rc=$?
[ $rc -eq 2 ] && grep -q "slow.ini:6:.*speed" "$T/err" && grep -q "100000" "$T/err" &&
    [ ! -e "$T/slow/slow/slow" ] && ok || bad "speed making > 100000 frames: rc=$rc $(cat "$T/err")"
"$APOGEE" -q --check "$T/slow.ini" > /dev/null 2>&1; rc=$?
[ $rc -eq 2 ] && ok || bad "--check with that speed: rc=$rc, want 2"

cat > "$T/edge.ini" << 'EOF'
[scene]
width = 320
height = 200
[animation short]
task = 2
duration = 0.001
[animation both]
task = 2
speed = 0.01
frames = 7
[animation tiny]
task = 8
width = 64
height = 64
dpi = 64
frames = 5
[animation tinyspeed]
task = 2
width = 64
height = 64
dpi = 64
speed = 1
EOF
"$APOGEE" -q -o "$T/edge" "$T/edge.ini" 2> "$T/err" && ok || bad "edge scene: $(cat "$T/err")"
n=$(count "$T/edge/edge/short"); [ "$n" = 1 ] && ok || bad "duration = 0.001: $n frames, want 1"
n=$(count "$T/edge/edge/both"); [ "$n" = 7 ] && ok || bad "speed with frames = 7: $n frames, want 7"
n=$(count "$T/edge/edge/tiny"); [ "$n" = 5 ] && ok || bad "64x64 with its clock: $n frames, want 5"
n=$(count "$T/edge/edge/tinyspeed"); [ "$n" = 46 ] && ok || bad "64x64 at speed 1: $n frames, want 46 (T = 1.5 s at 30 fps)"
$PY - "$T/edge/edge/summary.json" << 'EOF' && ok || bad "edge summary.json frames (above)"
import json, sys
items = {it['name']: it for it in json.load(open(sys.argv[1]))['items']}
want = {'short': 1, 'both': 7, 'tiny': 5, 'tinyspeed': 46}
bad = [(k, items[k].get('frames'), v) for k, v in want.items() if items[k].get('frames') != v]
print('\n'.join(f'FAIL: {k}: summary.json frames {g}, want {v}' for k, g, v in bad))
sys.exit(1 if bad else 0)
EOF

echo "frames: $pass passed, $fail failed"
[ $fail -eq 0 ]
