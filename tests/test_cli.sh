#!/usr/bin/env bash
# Command-line tests: bad scenes fail with exit 2, a FILE:LINE: message and
# nothing written; good scenes render valid, deterministic PNGs.
# Needs $APOGEE (the binary) and $SOURCE_ROOT; pngcheck must be installed.
set -u
APOGEE=${APOGEE:?set APOGEE to the apogee binary}
ROOT=${SOURCE_ROOT:?set SOURCE_ROOT to the source tree}
T=$(mktemp -d /tmp/apogee-cli-XXXXXX)
trap 'rm -rf "$T"' EXIT
pass=0 fail=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }

# expect_error NAME PATTERN: writes $T/NAME.ini from stdin, expects exit 2,
# a first stderr line "FILE:LINE: ..." matching PATTERN, and no output.
expect_error() {
    local name=$1 pattern=$2 scene="$T/$1.ini" out="$T/out-$1"
    cat > "$scene"
    "$APOGEE" -o "$out" "$scene" > "$T/stdout" 2> "$T/stderr"
    local rc=$?
    local first; first=$(head -n 1 "$T/stderr")
    if [ $rc -ne 2 ]; then bad "$name: exit $rc, expected 2"; return; fi
    if ! grep -Eq "^$scene:[0-9]+: " <<< "$first"; then bad "$name: no FILE:LINE: in '$first'"; return; fi
    if ! grep -Eq -- "$pattern" <<< "$first"; then bad "$name: '$first' does not match '$pattern'"; return; fi
    if [ -e "$out" ]; then bad "$name: the output folder was created"; return; fi
    ok
}

expect_error unknown_key "\\[figure f\\] colour: unknown key" <<'EOF2'
[figure f]
task = 2
colour = red
EOF2
# A gravity so weak that the flight overflows is refused at g, for the
# flight tasks and the target ones alike (it used to render an empty
# figure with infinite quantities).
expect_error tiny_g ":3: \\[figure f\\] g: g = 4.94066e-324 m/s\\^2 is too weak" <<'EOF2'
[figure f]
task = 2
g = 5e-324
EOF2
expect_error tiny_g_envelope ":4: \\[figure f\\] g: .* is too weak" <<'EOF2'
[figure f]
task = envelope
u = 150
g = 1e-320
EOF2
# A font file that does not exist is found by validation (and --check), at
# the font key's line, before anything is rendered.
expect_error missing_font ":3: \\[figure f\\] font: cannot load font file" <<'EOF2'
[figure f]
task = 2
font = /nonexistent/apogee-font.ttf
EOF2
expect_error misspelt_key "thta: unknown key; did you mean 'theta'\\?" <<'EOF2'
[figure f]
task = 2
thta = 40
EOF2
expect_error misspelt_scene_key "widht: unknown key; did you mean 'width'\\?" <<'EOF2'
[scene]
widht = 800
[figure f]
task = 2
EOF2
expect_error not_a_number ":3: \\[figure f\\] u: 'fast' is not a number" <<'EOF2'
[figure f]
task = 2
u = fast
EOF2
expect_error out_of_range ":4: \\[figure f\\] theta: 95 is out of range" <<'EOF2'
[figure f]
task = 2
u = 10
theta = 95
EOF2
expect_error nan "u: 'nan' is not a finite number" <<'EOF2'
[figure f]
task = 2
u = nan
EOF2
expect_error infinity "u: 'inf' is not a finite number" <<'EOF2'
[figure f]
task = 2
u = inf
EOF2
expect_error overflow "u: '1e999' is too large" <<'EOF2'
[figure f]
task = 2
u = 1e999
EOF2
expect_error not_integer "width: '800.5' is not a whole number" <<'EOF2'
[figure f]
task = 2
width = 800.5
EOF2
expect_error before_section ":2: key 'u' comes before any section" <<'EOF2'
; a comment
u = 10
[figure f]
task = 2
EOF2
expect_error duplicate_item ":4: \\[figure f\\]: item name 'f' is already used at line 1" <<'EOF2'
[figure f]
task = 2
theta = 40
[figure f]
task = 1
EOF2
expect_error slash_name "item name 'a/b' may use only letters" <<'EOF2'
[figure a/b]
task = 2
EOF2
expect_error dotdot_name "item name '\\.\\.' may use only letters" <<'EOF2'
[figure ..]
task = 2
EOF2
expect_error dotdot_path_name "item name '\\.\\./\\.\\./etc' may use only letters" <<'EOF2'
[figure ../../etc]
task = 2
EOF2
expect_error unknown_section "\\[figur f\\]: unknown section; did you mean \\[figure f\\]\\?" <<'EOF2'
[figur f]
task = 2
EOF2
expect_error missing_task ":1: \\[figure f\\] task: missing" <<'EOF2'
[figure f]
u = 3
EOF2
expect_error bad_task "task: unknown task 'analytc'; did you mean 'analytic'\\?" <<'EOF2'
[figure f]
task = analytc
EOF2
expect_error wrong_task_key "dt: task 2 \\(analytic\\) has no such key; it is a key of task 1" <<'EOF2'
[figure f]
task = 2
dt = 0.1
EOF2
expect_error no_flight "theta: with h = 0 the ball must be launched upwards" <<'EOF2'
[figure f]
task = 2
h = 0
theta = -10
EOF2
expect_error tiny_dt "dt: dt = 1e-09 s takes 3.02e\\+03 million steps for 3.018 s of flight, more than the 4 million an item may take: use dt >= 7.6e-07 s" <<'EOF2'
[figure f]
task = 1
dt = 1e-9
EOF2
expect_error syntax ":2: syntax error" <<'EOF2'
[figure f]
this line has no equals sign
task = 2
EOF2
expect_error duplicate_key ":3: \\[figure f\\] u: given twice \\(first at line 2\\)" <<'EOF2'
[figure f]
u = 10
u = 12
task = 2
EOF2
expect_error empty "no \\[figure NAME\\]" <<'EOF2'
; nothing here
EOF2

expect_error long_value "u: '1600 +junk' is not a number" <<EOF2
[figure f]
task = 2
u = 1600 $(printf '%70s' '')junk
EOF2
expect_error leading_comma "angles: empty element" <<'EOF2'
[figure f]
task = 7
angles = ,30,45
EOF2
expect_error indented_header ":4: an indented line continues the value above it" <<'EOF2'
[figure a]
task = 2
u = 10
  [figure b]
task = 2
EOF2
expect_error long_name "may use only letters, digits, '-' and '_' \\(at most 39\\)" <<EOF2
[figure $(printf 'a%.0s' {1..40})]
task = 2
EOF2
expect_error drag_overflow ":7: \\[figure f\\] m: the drag constant k = cd rho A / .2 m. is too large" <<'EOF2'
[figure f]
task = drag
cd = 1e6
rho = 1e5
A = 1e6
dt = 1e-3
m = 1e-300
EOF2
# Drag so strong that its shortened steps break the budget: dt cannot help.
expect_error strong_drag_budget ":4: \\[figure f\\] cd: drag is so strong .k = 5e\\+19 1/m. .* a larger dt does not help" <<'EOF2'
[figure f]
task = drag
m = 1e-3
cd = 1e6
rho = 1e5
A = 1e6
EOF2
# Task 10 (atmosphere): a choice that is not one names both words; ranges
# name their key; the escape speed blames u; the step budget blames dt.
expect_error atmo_choice ":3: \\[figure f\\] atmosphere: 'vacuum' is not one of isothermal,isa" <<'EOF2'
[figure f]
task = atmosphere
atmosphere = vacuum
EOF2
expect_error atmo_gravity ":3: \\[figure f\\] gravity: 'sideways' is not one of uniform,inverse_square" <<'EOF2'
[figure f]
task = atmosphere
gravity = sideways
EOF2
expect_error atmo_T0 ":4: \\[figure f\\] T0: 0 is out of range; it must lie in \\(0\\.\\." <<'EOF2'
[figure f]
task = atmosphere
atmosphere = isothermal
T0 = 0
EOF2
expect_error atmo_rho0 ":3: \\[figure f\\] rho0: -1 is out of range; it must lie in \\[0\\.\\." <<'EOF2'
[figure f]
task = atmosphere
rho0 = -1
EOF2
expect_error atmo_R_planet ":4: \\[figure f\\] R_planet: 0 is out of range; it must lie in \\(0\\.\\." <<'EOF2'
[figure f]
task = atmosphere
gravity = inverse_square
R_planet = 0
EOF2
# Escape: near-vertical, so that the vertical speed alone (gravity acts
# along y only) passes the 11.18 km/s escape speed; at u's line, not
# gravity's.
expect_error atmo_escape ":5: \\[figure f\\] u: the vertical launch speed u sin\\(theta\\) = 11998.2 m/s reaches the escape speed, 11180.3 m/s" <<'EOF2'
[figure f]
task = atmosphere
gravity = inverse_square
theta = 89
u = 12000
EOF2
expect_error atmo_tiny_dt ":4: \\[figure f\\] dt: dt = 1e-06 s takes 130 million steps for 129.7 s of the three flights, more than the 4 million an item may take: use dt >= 3.3e-05 s" <<'EOF2'
[figure f]
task = atmosphere
u = 300
dt = 1e-6
EOF2
# Under the budget for one flight, over it for the three together.
expect_error atmo_three_flights_dt ":3: \\[figure f\\] dt: dt = 2e-05 s takes 6.49 million steps for 129.7 s of the three flights" <<'EOF2'
[figure f]
task = atmosphere
dt = 2e-5
EOF2
# Longer than three drag-free flights under uniform gravity (near escape
# speed, inverse-square gravity): the flights are measured at a coarser
# step and the dt that fits is named.
expect_error atmo_near_escape_dt ":1: \\[figure f\\] dt: dt = 0.01 s takes more than the 4 million steps an item may take for the three flights \\(3.081e\\+05 s in all\\): use dt >= 0.081 s" <<'EOF2'
[figure f]
task = atmosphere
gravity = inverse_square
theta = 89
u = 11000
EOF2
# A temperature so low that the scale height underflows is refused at T0.
expect_error atmo_tiny_T0 ":4: \\[figure f\\] T0: T0 = 4.94066e-324 K gives a scale height" <<'EOF2'
[figure f]
task = atmosphere
g = 1e4
T0 = 5e-324
EOF2
# Task 11: a latitude past the pole, a period that is no number, and a
# launch along the surface from the surface, each at its line.
expect_error planet_lat ":3: \\[figure f\\] lat: 91 is out of range" <<'EOF2'
[figure f]
task = planet
lat = 91
EOF2
expect_error planet_period_nan ":3: \\[figure f\\] period: " <<'EOF2'
[figure f]
task = planet
period = nan
EOF2
expect_error planet_sideways ":3: \\[figure f\\] theta: with h = 0 the ball must be launched above the horizontal" <<'EOF2'
[figure f]
task = planet
theta = 0
EOF2
expect_error planet_view_inside ":3: \\[figure f\\] view_distance: view_distance = 6e\\+06 m puts the camera inside the planet" <<'EOF2'
[figure f]
task = planet
view_distance = 6e6
EOF2
expect_error planet_dt ":3: \\[figure f\\] dt: dt = 1e-05 s takes .* use dt >= " <<'EOF2'
[figure f]
task = planet
dt = 1e-5
EOF2
# The CSV: '#' lines, then series,panel,t,x,y; task 2's trajectory ends at
# (R, 0) at t = T, to the last bit of summary.json's numbers; --csv writes it
# without the key.
printf '[figure f]\ntask = 2\ntheta = 37\n' > "$T/csv.ini"
if "$APOGEE" -q --csv -o "$T/csv" "$T/csv.ini"; then
    header=$(grep -v '^#' "$T/csv/csv/f.csv" | head -n 1)
    last=$(grep -v '^#' "$T/csv/csv/f.csv" | awk -F, '$1 == "trajectory"' | tail -n 1)
    R=$(sed -n 's/^[[:space:]]*"R":[[:space:]]*\([^,]*\),*$/\1/p' "$T/csv/csv/summary.json")
    Tq=$(sed -n 's/^[[:space:]]*"T":[[:space:]]*\([^,]*\),*$/\1/p' "$T/csv/csv/summary.json")
    if [ "$header" = "series,panel,t,x,y" ] &&
       awk -F, -v R="$R" -v T="$Tq" '{ exit !($4 == R + 0 && $5 == 0 && $3 == T + 0) }' <<< "$last" &&
       grep -q '"f.csv"' "$T/csv/csv/summary.json"; then
        ok
    else
        bad "csv: header '$header', last trajectory row '$last', R = $R, T = $Tq"
    fi
else
    bad "csv: apogee --csv failed"
fi

# Sweeps: each bad list or range is an error at its line.
expect_error sweep_wrong_sign ":3: \\[figure f\\] theta: from 80 to 10 the step must be negative, not 5" <<'EOF2'
[figure f]
task = 2
theta = 80:10:5
EOF2
expect_error sweep_zero_step ":3: \\[figure f\\] theta: the range's step is 0" <<'EOF2'
[figure f]
task = 2
theta = 10:80:0
EOF2
expect_error sweep_too_many ":3: \\[figure f\\] theta: 0:80:0.01 gives more than 1000 values" <<'EOF2'
[figure f]
task = 2
theta = 0:80:0.01
EOF2
expect_error sweep_list_too_long ":3: \\[figure f\\] u: 1001 values; a sweep has at most 1000" <<EOF2
[figure f]
task = 2
u = $(seq -s, 1 1001)
EOF2
expect_error sweep_repeated ":3: \\[figure f\\] theta: the value 30 is in the sweep twice" <<'EOF2'
[figure f]
task = 2
theta = 30, 45, 30
sweep = separate
EOF2
expect_error sweep_int_key ":3: \\[figure f\\] points: a whole-number key cannot sweep" <<'EOF2'
[figure f]
task = 2
points = 100, 200
EOF2
expect_error sweep_bounce_count ":3: \\[figure f\\] bounces: a whole-number key cannot sweep" <<'EOF2'
[figure f]
task = bounce
bounces = 1:5:1
EOF2
expect_error sweep_three_keys ":5: \\[figure f\\] g: at most 2 keys of an item sweep" <<'EOF2'
[figure f]
task = 2
u = 5, 10
theta = 30, 60
g = 1.62, 9.81
EOF2
expect_error sweep_value_out_of_range ":3: \\[figure f\\] theta: the range's value 90 is out of range" <<'EOF2'
[figure f]
task = 2
theta = 10:95:5
EOF2
expect_error sweep_list_element ":3: \\[figure f\\] theta \\(element 2\\): 95 is out of range" <<'EOF2'
[figure f]
task = 2
theta = 10, 95
EOF2
expect_error sweep_bad_range ":3: \\[figure f\\] theta: a range is start:stop:step" <<'EOF2'
[figure f]
task = 2
theta = 10:80
EOF2
expect_error sweep_not_number ":3: \\[figure f\\] theta \\(the range's step\\): 'x' is not a number" <<'EOF2'
[figure f]
task = 2
theta = 10:80:x
EOF2
expect_error sweep_mode_without ":3: \\[figure f\\] sweep: no key of this item has several values" <<'EOF2'
[figure f]
task = 2
sweep = panels
EOF2
expect_error sweep_frames_figure ":4: \\[figure f\\] sweep: frames .* is for \\[animation" <<'EOF2'
[figure f]
task = 2
theta = 30, 60
sweep = frames
EOF2
expect_error sweep_separate_anim ":4: \\[animation f\\] sweep: an animation shows a sweep as frames" <<'EOF2'
[animation f]
task = 2
theta = 30, 60
sweep = separate
EOF2
expect_error sweep_bad_mode ":3: \\[figure f\\] sweep: " <<'EOF2'
[figure f]
task = 2
sweep = overlays
theta = 30, 60
EOF2
expect_error sweep_two_key_overlay ":4: \\[figure f\\] sweep: an overlay of two swept keys" <<'EOF2'
[figure f]
task = 2
u = 5, 10, 15
theta = 20, 30, 40, 50, 60, 70
EOF2
expect_error sweep_check_names_value ":3: \\[figure f\\] theta \\(in the sweep, at theta = 0\\): " <<'EOF2'
[figure f]
task = planet
theta = 0, 30
EOF2
# Escape depends on the vertical speed only: at 45 degrees 12 km/s lands.
printf '[figure f]\ntask = atmosphere\ngravity = inverse_square\nu = 12000\n' > "$T/atmo_lands.ini"
if "$APOGEE" --check "$T/atmo_lands.ini" 2> "$T/stderr"; then ok
else bad "atmo_lands: u = 12000 m/s at 45 degrees refused: $(head -n 1 "$T/stderr")"; fi
expect_error atmo_drag_overflow ":7: \\[figure f\\] m: the drag constant k = cd rho0 A / .2 m. is too large" <<'EOF2'
[figure f]
task = atmosphere
cd = 1e6
rho0 = 1e5
A = 1e6
dt = 1e-3
m = 1e-300
EOF2
# From h = 1 m (at h = 0 the ball lands at once): shortened steps break the
# budget, which dt cannot help.
expect_error atmo_strong_drag_budget ":5: \\[figure f\\] cd: drag is so strong .k = 5e\\+19 1/m at the ground. .* a larger dt does not help" <<'EOF2'
[figure f]
task = atmosphere
h = 1
m = 1e-3
cd = 1e6
rho0 = 1e5
A = 1e6
EOF2
# The bounce budget sums the bounces asked for: e close to 1 with 6
# bounces is short and accepted; 9999 bounces at dt = 1e-4 is not.
printf '[figure f]\ntask = 8\ne = 0.9999\n' > "$T/e1.ini"
"$APOGEE" -q --check "$T/e1.ini" && ok || bad "e = 0.9999 with 6 bounces refused"
expect_error bounce_budget ":5: \\[figure f\\] dt: dt = 0.0001 s takes .* million steps for .* s of bouncing, more than the 4 million an item may take: use dt >= " <<'EOF2'
[figure f]
task = 8
e = 0.9999
bounces = 9999
dt = 1e-4
EOF2
# The picture budget: a frame's pixels, and an animation's frames x pixels.
expect_error frame_pixels ":3: \\[animation a\\] width, height: 8192 x 8192 px is 67.1 Mpx, more than the 40 Mpx an animation frame may have" <<'EOF2'
[animation a]
task = 2
width = 8192
height = 8192
EOF2
expect_error animation_pixels ":5: \\[animation a\\] frames: 100000 frames of 4000 x 2500 px .* at most 2000 frames at this size" <<'EOF2'
[animation a]
task = 2
width = 4000
height = 2500
frames = 100000
EOF2

# A byte order mark, a header with a trailing space, a 39-character name:
# all understood, every key applied.
printf '\xef\xbb\xbf[scene ]\nwidth = 300\nheight = 200\n[figure a]\ntask = analytic\n[figure %s]\ntask = 2\n' \
    "$(printf 'b%.0s' {1..39})" > "$T/bom.ini"
"$APOGEE" -q -o "$T/out-bom" "$T/bom.ini"; rc=$?
w=$(python3 -c "import struct,sys; d=open(sys.argv[1],'rb').read(24); print(struct.unpack('>I', d[16:20])[0])" "$T/out-bom/bom/a.png" 2>/dev/null)
[ $rc -eq 0 ] && [ "$w" = 300 ] && [ -f "$T/out-bom/bom/$(printf 'b%.0s' {1..39}).png" ] && ok ||
    bad "BOM / [scene ] / 39-character name: rc=$rc width=$w"
printf '[scene ]\nbogus = 1\n[figure a]\ntask = 2\n' > "$T/bogus.ini"
"$APOGEE" -o "$T/out-bogus" "$T/bogus.ini" 2> "$T/stderr"; rc=$?
[ $rc -eq 2 ] && grep -q "bogus: unknown key" "$T/stderr" && ok || bad "[scene ] keys checked: rc=$rc"

# A scene whose file name cannot name a folder.
mkdir -p "$T/dots"; printf '[figure f]\ntask = 2\n' > "$T/dots/...ini"
"$APOGEE" -o "$T/dots/out/sub" "$T/dots/...ini" 2> "$T/stderr"; rc=$?
[ $rc -eq 2 ] && grep -q "cannot name an output folder" "$T/stderr" && [ ! -e "$T/dots/out" ] && ok ||
    bad "'...ini': rc=$rc $(cat "$T/stderr")"

# A folder that an earlier run did not make (no summary.json) is never
# replaced: exit 2 at validation, naming it, and nothing in it touched.
mkdir -p "$T/blocked/task2/trajectory.png"; echo mine > "$T/blocked/task2/notes.txt"
"$APOGEE" -o "$T/blocked" "$ROOT/scenes/task2.ini" > "$T/stdout" 2> "$T/stderr"; rc=$?
[ $rc -eq 2 ] && grep -q "^$ROOT/scenes/task2.ini:0: $T/blocked/task2: holds files but no summary.json" "$T/stderr" &&
    [ ! -s "$T/stdout" ] && [ "$(ls -A "$T/blocked/task2")" = "$(printf 'notes.txt\ntrajectory.png')" ] &&
    [ "$(ls -A "$T/blocked")" = task2 ] && ok ||
    bad "somebody's folder: rc=$rc stderr=$(cat "$T/stderr") stdout=$(cat "$T/stdout")"
mkdir -p "$T/linked"; ln -s "$T/blocked/task2" "$T/linked/task2"
"$APOGEE" -o "$T/linked" "$ROOT/scenes/task2.ini" > /dev/null 2> "$T/stderr"; rc=$?
[ $rc -eq 2 ] && grep -q "linked/task2: is a symbolic link" "$T/stderr" && [ -L "$T/linked/task2" ] && ok ||
    bad "a symlink as the scene folder: rc=$rc $(cat "$T/stderr")"

# A missing file: FILE:0: names the file as a whole.
"$APOGEE" -o "$T/out-missing" "$T/does-not-exist.ini" 2> "$T/stderr"; rc=$?
if [ $rc -eq 2 ] && grep -q "^$T/does-not-exist.ini:0: cannot open the scene file" "$T/stderr" &&
   [ ! -e "$T/out-missing" ]; then ok; else bad "missing file: rc=$rc $(cat "$T/stderr")"; fi

# One bad scene among good ones: nothing at all is rendered.
"$APOGEE" -o "$T/out-mixed" "$ROOT/scenes/task2.ini" "$T/unknown_key.ini" 2> /dev/null; rc=$?
if [ $rc -eq 2 ] && [ ! -e "$T/out-mixed" ]; then ok; else bad "mixed scenes: rc=$rc"; fi

# Every error of a file is reported, not only the first.
printf '[figure f]\ntask = 2\nu = x\ntheta = 100\n' > "$T/two.ini"
n=$("$APOGEE" -o "$T/out-two" "$T/two.ini" 2>&1 | grep -c "^$T/two.ini:")
if [ "$n" -eq 2 ]; then ok; else bad "two errors reported as $n"; fi

# Usage errors.
"$APOGEE" > /dev/null 2>&1; [ $? -eq 2 ] && ok || bad "no scene: exit 2"
"$APOGEE" --bogus x.ini > /dev/null 2>&1; [ $? -eq 2 ] && ok || bad "unknown option: exit 2"
"$APOGEE" -j 0 "$ROOT/scenes/task2.ini" > /dev/null 2>&1; [ $? -eq 2 ] && ok || bad "-j 0: exit 2"
"$APOGEE" -o "$T/out-only" --only nosuch "$ROOT/scenes/task2.ini" > /dev/null 2>&1; rc=$?
[ $rc -eq 2 ] && [ ! -e "$T/out-only" ] && ok || bad "--only nosuch: exit $rc"
# Axis ranges so narrow that the curve maps to 1e12 px and beyond: the
# renderer clamps before it converts to int (UBSan caught it).
printf '[figure f]\ntask = 2\nwidth = 320\nheight = 200\nxlim = 0, 1e-12\nylim = 0, 1e-150\n' > "$T/narrow.ini"
"$APOGEE" -q -o "$T/narrow" "$T/narrow.ini" 2> /dev/null && pngcheck -q "$T/narrow/narrow/f.png" > /dev/null && ok ||
    bad "narrow xlim/ylim: rc=$?"
# title = none leaves the title block out; legend_labels replaces the
# legend's texts in order ('-' keeps one); another count is an error at
# its line (exit 2, nothing rendered) that lists the entries.
printf '[figure f]\ntask = 2\ntitle = none\nlegend_labels = Path | - | Range\n' > "$T/labels.ini"
"$APOGEE" -q -o "$T/labels" "$T/labels.ini" 2> /dev/null
got=$(/usr/bin/python3 -c 'import json,sys; it=json.load(open(sys.argv[1]))["items"][0]; print("|".join(it["legend"]) + "#" + ",".join(t["text"] for t in it["texts"] if t["role"] in ("title", "subtitle")))' "$T/labels/labels/summary.json")
[ "$got" = "Path|Apogee (5.069, 3.282) m|Range#" ] && ok || bad "title = none, legend_labels: '$got'"
printf '[figure f]\ntask = 2\n\nlegend_labels = a | b\n' > "$T/labels2.ini"
"$APOGEE" -q -o "$T/labels2" "$T/labels2.ini" 2> "$T/stderr"; rc=$?
if [ $rc -eq 2 ] && grep -q "labels2.ini:4: \[figure f\] legend_labels: 2 labels for 3 legend entries: Trajectory | Apogee" "$T/stderr" &&
   [ ! -e "$T/labels2/labels2" ]; then ok; else bad "legend_labels count: rc=$rc $(cat "$T/stderr")"; fi
# A marked point a user's xlim leaves out of view has no legend entry:
# task 2's apogee (5.07 m) and range (11.15 m) beyond xlim = 0, 4.
printf '[figure f]\ntask = 2\nxlim = 0, 4\n' > "$T/xlim.ini"
"$APOGEE" -q -o "$T/xlim" "$T/xlim.ini" 2> /dev/null
legend=$(/usr/bin/python3 -c 'import json,sys; print("|".join(json.load(open(sys.argv[1]))["items"][0]["legend"]))' "$T/xlim/xlim/summary.json")
[ "$legend" = "Trajectory" ] && ok || bad "points out of xlim keep their legend entries: '$legend'"
# At 320x200 the axis labels are shortened or left out, but never their
# scale: the tick numbers 0..1 mean 0..1e-12 m only with it.
scales=$(/usr/bin/python3 -c 'import json,sys; t=json.load(open(sys.argv[1]))["items"][0]["texts"]; print("|".join(x["text"] for x in t if x["role"]=="axis_label"))' "$T/narrow/narrow/summary.json")
case "$scales" in *"(×10⁻¹² m)|"*"(×10⁻¹⁵⁰ m)") ok ;; *) bad "a left-out axis label keeps its scale: '$scales'" ;; esac

# --only replaces the folder whole too, keeping the other items' files
# (the very same inodes: hard links) and their summary entries, in scene
# order; the rendered one is new.
printf '[scene]\nwidth = 320\nheight = 200\n[figure one]\ntask = 2\n[animation two]\ntask = 8\nframes = 3\n[figure three]\ntask = 2\ncsv = on\n' > "$T/keep.ini"
"$APOGEE" -q -o "$T/keep" "$T/keep.ini" 2> /dev/null
ino_two=$(stat -c %i "$T/keep/keep/two/frame_00001.png"); ino_csv=$(stat -c %i "$T/keep/keep/three.csv")
sum_one=$(md5sum < "$T/keep/keep/one.png")
sed -i 's/^task = 2$/task = 2\nu = 12/' "$T/keep.ini"
"$APOGEE" -q --only one -o "$T/keep" "$T/keep.ini" 2> /dev/null; rc=$?
names=$(/usr/bin/python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); print(" ".join(i["name"]+":"+str(i["params"].get("u")) for i in s["items"]))' "$T/keep/keep/summary.json")
[ $rc -eq 0 ] && [ "$names" = "one:12 two:5 three:10" ] && [ "$(stat -c %i "$T/keep/keep/two/frame_00001.png")" = "$ino_two" ] &&
    [ "$(stat -c %i "$T/keep/keep/three.csv")" = "$ino_csv" ] && [ -f "$T/keep/keep/three.png" ] &&
    [ "$(md5sum < "$T/keep/keep/one.png")" != "$sum_one" ] && [ "$(ls "$T/keep/keep/two" | wc -l)" -eq 3 ] &&
    [ -z "$(ls -A "$T/keep" | grep -v '^keep$')" ] && ok ||
    bad "--only keeps the rest: rc=$rc names='$names'"
"$APOGEE" --help | grep -q "theta = 42" && ok || bad "--help lists task keys"
"$APOGEE" --version | grep -Eq "^apogee [0-9]+\.[0-9]+\.[0-9]+$" && ok || bad "--version"
"$APOGEE" --check -o "$T/out-check" "$ROOT"/scenes/*.ini > /dev/null; rc=$?
[ $rc -eq 0 ] && [ ! -e "$T/out-check" ] && ok || bad "--check renders nothing (rc $rc)"

# An output root that cannot be created: exit 2 at validation (--check
# says so too), nothing made.
touch "$T/a-file"
"$APOGEE" -q --check -o "$T/a-file/out" "$ROOT/scenes/task2.ini" 2> "$T/stderr"; rc=$?
[ $rc -eq 2 ] && grep -q "a-file/out: cannot create the folder: .*a-file exists and is not a folder" "$T/stderr" || bad "--check: unwritable output: rc=$rc $(cat "$T/stderr")"
"$APOGEE" -q -o "$T/a-file/out" "$ROOT/scenes/task2.ini" 2> "$T/stderr"; rc=$?
[ $rc -eq 2 ] && grep -q "not a folder" "$T/stderr" && ok ||
    bad "unwritable output: rc=$rc $(cat "$T/stderr")"

# Every shipped scene rendered: valid PNGs, no temporary files left, a
# summary in place. The run is the one tests/render_shipped.sh made for
# every test (SHIPPED_OUT, apogee -q -j 2 -o SHIPPED_OUT scenes/*.ini) when
# meson gives it; test_shard.sh's 7 shards at -j 1 must equal it byte for
# byte (one thread against two, sharded against not).
if [ -n "${SHIPPED_OUT:-}" ] && [ -d "$SHIPPED_OUT" ]; then
    ln -s "$SHIPPED_OUT" "$T/r1"; rc1=0
else
    "$APOGEE" -q -j 2 -o "$T/r1" "$ROOT"/scenes/*.ini; rc1=$?
fi
[ $rc1 -eq 0 ] && ok || bad "render shipped scenes: $rc1"
for s in "$ROOT"/scenes/*.ini; do
    stem=$(basename "$s" .ini)
    [ -f "$T/r1/$stem/summary.json" ] && ok || bad "$stem: no summary.json"
done
# Every PNG is whole: a
# signature, chunks in order with their CRCs, one IHDR first, IEND last.
# pngcheck inflates and checks the figures and each animation's first,
# middle and last frames; inflating all 1000 frames (4.8 GB of pixels) took
# 11 s of the test, and test_frames.sh decodes 1560 frames of the same
# encoder pixel for pixel against libpng's. Each file carries its chunks
# (checked on the figures and each animation's first frame).
mapfile -t pngs < <(find "$T/r1/" -name '*.png' | sort)
npng=${#pngs[@]}
[ "$npng" -ge 2 ] && ok || bad "only $npng PNGs rendered"
if MALLOC_PERTURB_=0 /usr/bin/python3 - "${pngs[@]}" > "$T/chunks" 2>&1 <<'PY'
import struct, sys, zlib
bad = 0
for path in sys.argv[1:]:
    d, p, kinds = open(path, "rb").read(), 8, []
    why = "" if d[:8] == b"\x89PNG\r\n\x1a\n" else "no PNG signature"
    while not why and p < len(d):
        if p + 12 > len(d):
            why = "a chunk cut short at byte %d" % p
            break
        n, kind = struct.unpack(">I4s", d[p:p + 8])
        if p + 12 + n > len(d) or zlib.crc32(d[p + 4:p + 8 + n]) != struct.unpack(">I", d[p + 8 + n:p + 12 + n])[0]:
            why = "chunk %r at byte %d: cut short or a wrong CRC" % (kind, p)
        kinds.append(kind)
        p += 12 + n
    if not why and (not kinds or kinds[0] != b"IHDR" or kinds[-1] != b"IEND" or b"IDAT" not in kinds):
        why = "chunks %r" % kinds[:6]
    if why:
        bad += 1
        print(path, why)
sys.exit(1 if bad else 0)
PY
then ok; else bad "PNG chunks: $(head -5 "$T/chunks")"; fi
declare -A nframes
for f in "${pngs[@]}"; do
    [[ ${f##*/} == frame_* ]] && nframes[${f%/*}]=$((${nframes[${f%/*}]:-0} + 1))
done
inflate=()
for f in "${pngs[@]}"; do
    base=${f##*/} n=${nframes[${f%/*}]:-0}
    if [[ $base == frame_* ]]; then
        printf -v mid 'frame_%05d.png' $((n / 2))
        printf -v last 'frame_%05d.png' $((n - 1))
        [[ $base == frame_00000.png || $base == "$mid" || $base == "$last" ]] || continue
    fi
    inflate+=("$f")
done
[ ${#inflate[@]} -ge 3 ] && ok || bad "only ${#inflate[@]} PNGs for pngcheck"
if pngcheck -q "${inflate[@]}" > "$T/pngcheck" 2>&1; then ok; else bad "pngcheck: $(head -5 "$T/pngcheck")"; fi
for f in "${pngs[@]}"; do
    base=${f##*/}
    [[ $base == frame_* && $base != frame_00000.png ]] && continue
    info=$(pngcheck -v -t "$f")
    grep -q "pHYs" <<< "$info" && grep -q "Software" <<< "$info" &&
        grep -q "Source" <<< "$info" && grep -q "RGB" <<< "$info" && ok ||
        bad "${f#"$T/r1/"}: chunks: $info"
done
leftover=$(find "$T/r1/" -name '.*' | head -n 3)
[ -z "$leftover" ] && ok || bad "temporary files left: $leftover"

# The font key: another family changes the pixels; a missing one warns.
printf '[figure f]\ntask = 2\nfont = DejaVu Serif\n' > "$T/serif.ini"
printf '[figure f]\ntask = 2\n' > "$T/sans.ini"
"$APOGEE" -q -o "$T/fonts" "$T/serif.ini" "$T/sans.ini"; rc=$?
[ $rc -eq 0 ] && ! cmp -s "$T/fonts/serif/f.png" "$T/fonts/sans/f.png" && ok ||
    bad "font = DejaVu Serif: rc=$rc, or same pixels as DejaVu Sans"
printf '[figure f]\ntask = 2\nfont = No Such Font Family\n' > "$T/nofont.ini"
"$APOGEE" -o "$T/nofont" "$T/nofont.ini" > /dev/null 2> "$T/stderr"; rc=$?
[ $rc -eq 0 ] && grep -q "font 'No Such Font Family' is not installed; using" "$T/stderr" && ok ||
    bad "missing font: rc=$rc $(cat "$T/stderr")"

# png_level: 9 makes a smaller file than the fast default, same pixels.
printf '[figure f]\ntask = 2\n' > "$T/fast.ini"
printf '[figure f]\ntask = 2\npng_level = 9\n' > "$T/small.ini"
"$APOGEE" -q -o "$T/lv" "$T/fast.ini" "$T/small.ini"; rc=$?
a=$(stat -c %s "$T/lv/fast/f.png" 2>/dev/null || echo 0); b=$(stat -c %s "$T/lv/small/f.png" 2>/dev/null || echo 0)
same=$(python3 - "$T/lv/fast/f.png" "$T/lv/small/f.png" <<'PY'
import sys, zlib, struct
def pixels(path):
    d = open(path, "rb").read(); i = 8; idat = b""
    while i < len(d):
        n, t = struct.unpack(">I4s", d[i:i + 8]); i += 8
        if t == b"IDAT": idat += d[i:i + n]
        i += n + 4
    return zlib.decompress(idat)
# Rows carry their filter byte; both files use the same filter, so the
# decompressed streams are equal exactly when the pixels are.
print(int(pixels(sys.argv[1]) == pixels(sys.argv[2])))
PY
)
[ $rc -eq 0 ] && [ "$b" -gt 0 ] && [ "$b" -lt "$a" ] && [ "$same" = 1 ] && ok ||
    bad "png_level = 9: rc=$rc sizes $a vs $b, same pixels: $same"

# A scene file name that is not UTF-8 still gives valid JSON, saying so; a
# UTF-8 name goes into the PNG as iTXt, never as Latin-1 tEXt.
mkdir -p "$T/names"
printf '[figure f]\ntask = 2\n' > "$T/names/$(printf 'bad\xff')-name.ini"
printf '[figure f]\ntask = 2\n' > "$T/names/θ-scène.ini"
"$APOGEE" -q -o "$T/names/out" "$T/names/"*.ini
rc=$?
python3 - "$T/names/out" <<'PY' && [ $rc -eq 0 ] && ok || bad "non-UTF-8 and UTF-8 scene names: rc=$rc"
import sys, json, glob, struct
root = sys.argv[1]
notes = 0
for f in glob.glob(root + "/*/summary.json"):
    d = json.loads(open(f, "rb").read().decode("utf-8"))  # strict: raises on bad bytes
    notes += "scene_note" in d
chunks = []
for png in glob.glob(root + "/*/f.png"):
    b = open(png, "rb").read(); i = 8
    while i < len(b):
        n, t = struct.unpack(">I4s", b[i:i + 8])
        if t in (b"tEXt", b"iTXt") and b[i + 8:i + 8 + n].startswith(b"Source\0"):
            chunks.append((t, b[i + 8:i + 8 + n]))
        i += n + 12
itxt = [c for t, c in chunks if t == b"iTXt"]
ok = notes == 1 and any("θ-scène".encode() in c for c in itxt) and all(
    t == b"iTXt" or all(x < 128 for x in c) for t, c in chunks)
sys.exit(0 if ok else 1)
PY

# An output root so long that its paths would pass PATH_MAX is refused up
# front, naming the option, not cut into another folder's name.
long="$T/$(printf 'd%.0s' $(seq 1 4000))"
"$APOGEE" -o "$long" "$ROOT/scenes/task2.ini" > /dev/null 2> "$T/stderr"; rc=$?
[ $rc -eq 2 ] && grep -q "^apogee: --out .*output paths would be" "$T/stderr" &&
    [ -z "$(ls "$T" | grep '^ddd')" ] && ok || bad "long --out: rc=$rc $(head -c 300 "$T/stderr")"

# Two runs on one scene folder never mix: the second waits for the first,
# or with --no-wait fails at once, naming the folder.
printf '[scene]\nwidth = 160\nheight = 100\n[animation a]\ntask = bounce\nframes = 6000\n' > "$T/lock.ini"
"$APOGEE" -q -j 1 -o "$T/lk" "$T/lock.ini" & first=$!
for _ in $(seq 1 200); do compgen -G "$T/lk/.lock.tmp-*/a/frame_00002.png" > /dev/null && break; sleep 0.05; done
"$APOGEE" --no-wait -q -o "$T/lk" "$T/lock.ini" > /dev/null 2> "$T/stderr"; rc=$?
grep -q "lk/lock: another apogee run is writing this folder" "$T/stderr" && [ $rc -eq 1 ] && ok ||
    bad "--no-wait while another run writes: rc=$rc $(cat "$T/stderr")"
"$APOGEE" -o "$T/lk" "$T/lock.ini" > /dev/null 2> "$T/stderr"; rc=$?
wait $first; rc1=$?
[ $rc -eq 0 ] && [ $rc1 -eq 0 ] && grep -q "waiting" "$T/stderr" &&
    [ "$(ls "$T/lk/lock/a" | wc -l)" -eq 6000 ] && ok ||
    bad "a second run waits: rc=$rc first=$rc1 $(cat "$T/stderr")"

echo "test_cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
