#!/usr/bin/env bash
# --gallery: OUT/index.html, checked as a file and in a real browser.
#
#   1. A scene of every kind of item (figures of tasks 2, 3, 7 and 9, a
#      PDF-only figure, PNG + PDF + SVG + CSV, a 3-frame animation, an
#      overlay sweep, a separate sweep, a figure smaller than a thumbnail,
#      a title full of HTML specials), the same scene under a file name
#      with a space, '#' and non-ASCII, and every shipped scene, in one
#      run with --gallery. test_gallery.py then checks the page: UTF-8,
#      <!DOCTYPE html>, every element closed in order, one <title>, no
#      <script>/<link>/<iframe>/event handler, no http(s) reference or
#      url() anywhere, only relative links, every #fragment's target
#      there; the hostile title shown as text, none of it parsed as tags;
#      every <img> a data: PNG of its width/height attributes, at most
#      360x260, inside a link to its full image (an animation: its folder)
#      and equal, to a mean of 1 level, to that image shrunk by area; every
#      item of every summary.json a card: one thumbnail (or, with no PNG, a
#      placeholder naming its files), a link to each of its files (which
#      exist), its parameters, its first quantities with 6 significant
#      digits, its warnings.
#   2. Headless Chromium takes a screenshot of the whole page; every
#      embedded thumbnail must be found in it, pixel for pixel (mean
#      difference < 4 over the thumbnail): a broken-image icon, a missing
#      image or one drawn scaled fails.
#   3. The page is replaced atomically: no temporary file is left; a
#      symlink at index.html is replaced, its target untouched; the same
#      scene gives the same bytes twice (no date in the page); an
#      index.html that cannot be replaced (a folder) is exit 1 with a
#      message naming it, no temporary left.
#   4. --compare: the scene again with one figure changed, one added and
#      one removed, against the first run: "Changed since the baseline"
#      comes first, the changed item with its diff image and RMS, then the
#      new, then the missing one; a second screenshot finds every
#      thumbnail of it. A comparison that fails (a damaged baseline) leaves
#      the earlier compare.json: the page says so and shows none of it.
#      While --compare is not built, this part is skipped
#      (a SKIP line) and the page must have no comparison section.
#   5. A hostile summary.json entry (carried over by --only as it is):
#      wrong types, 100000-value lists, 5000 files and warnings, a
#      200000-character title, markup and "../" in strings: exit 0, a
#      well-formed page under 4 MB, the markup shown as text, the lists
#      cut with "... and N more", no link outside OUT or to a missing file.
#
# Without Chromium (Debian package chromium, tools/install-deps.sh) the
# browser parts are skipped: exit 77 when everything else passed. KEEP=1
# keeps the folder (screenshots in it).
set -u
APOGEE=${APOGEE:?set APOGEE to the apogee binary}
ROOT=${SOURCE_ROOT:?set SOURCE_ROOT to the source tree}
T=$(mktemp -d /tmp/apogee-gallery-XXXXXX)
if [ -n "${KEEP:-}" ]; then echo "kept: $T"; else trap 'rm -rf "$T"' EXIT; fi
pass=0 fail=0 skipped=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }
check() { # description, then a command that must succeed
    local what=$1; shift
    if "$@"; then ok; else bad "$what"; fi
}
PY=/usr/bin/python3
[ -x "$PY" ] || PY=$(command -v python3 || true)
if [ -z "$PY" ] || ! "$PY" -c 'import numpy, PIL' 2>/dev/null; then
    echo "FAIL: python3 with numpy and PIL is needed (Debian python3-numpy python3-pil)" >&2
    exit 1
fi
CHECK="$ROOT/tests/test_gallery.py"
# Python and Chromium without meson's MALLOC_PERTURB_ fill byte, which
# doubles their time (tests/meson.build); apogee keeps it.
PYBIN=$PY
py() { MALLOC_PERTURB_=0 "$PYBIN" "$@"; }
PY=py
CHROMIUM=${CHROMIUM:-$(command -v chromium || command -v chromium-browser || true)}

# shot URL_FILE PNG: a screenshot of the whole page, 1400 px wide: tall
# enough when its last rows are background, else taller (to 32000 px).
shot() {
    local page=$1 png=$2 h=${3:-4000}
    while :; do
        rm -f "$png"
        MALLOC_PERTURB_=0 timeout 180 "$CHROMIUM" --headless --no-sandbox --disable-gpu --hide-scrollbars \
            --force-device-scale-factor=1 --user-data-dir="$T/chromium-profile" \
            --no-first-run --window-size=1400,$h --screenshot="$png" "file://$page" \
            > "$T/chromium.log" 2>&1
        if [ ! -s "$png" ]; then
            echo "chromium wrote no screenshot of $page:" >&2
            tail -n 20 "$T/chromium.log" >&2
            return 1
        fi
        # Whole when the last 40 rows are the page's background, one colour.
        if "$PY" -c 'import sys, numpy as np; from PIL import Image
a = np.asarray(Image.open(sys.argv[1]).convert("RGB"))[-40:]
sys.exit(0 if (a == a[0, 0]).all() else 1)' "$png"; then
            return 0
        fi
        [ $h -ge 32000 ] && { echo "the page is taller than 32000 px" >&2; return 1; }
        h=$((h * 2 > 32000 ? 32000 : h * 2))
        echo "screenshot: the page is taller; again at $h px" >&2
    done
}

# ---- 1: every kind of item, and every shipped scene ----

TITLE="Escapes: <b>bold</b> & \"quotes\" 'apos' </article><script>alert(1)</script>"
write_scene() { # FILE, then the theta of traj, then 1 to include 'tiny'
    cat > "$1" <<EOF
[scene]
width = 480
height = 300

[figure traj]
task = 2
theta = $2
title = $TITLE

[figure rangetime]
task = 7

[figure drag]
task = 9

[figure vec]
task = 2
format = pdf

[figure target]
task = 3
format = png, pdf, svg
csv = on

[animation flight]
task = 2
frames = 3

[figure angles]
task = 2
theta = 30, 45, 60

[figure planets]
task = 2
g = 1.62, 9.81
sweep = separate
EOF
    if [ "$3" = 1 ]; then
        printf '\n[figure tiny]\ntask = 2\nwidth = 150\nheight = 100\ndpi = 50\n' >> "$1"
    else
        printf '\n[figure extra]\ntask = 4\n' >> "$1"
    fi
}
write_scene "$T/gal.ini" 42 1
ODD="$T/odd né #1.ini"
cp "$T/gal.ini" "$ODD"
start=$(date +%s)
# Every shipped scene; under the sanitizers (CI's second, slower pass) three.
shipped=("$ROOT"/scenes/*.ini)
[ -n "${ASAN_OPTIONS:-}" ] &&
    shipped=("$ROOT/scenes/task2.ini" "$ROOT/scenes/task11.ini" "$ROOT/scenes/sweeps.ini")
# The shipped scenes' files from tests/render_shipped.sh when meson gives
# it (SHIPPED_OUT), hard-linked in (apogee replaces a file, never writes
# into one): this run finds them up to date and writes the page of them all.
if [ -n "${SHIPPED_OUT:-}" ] && [ -d "$SHIPPED_OUT" ]; then
    mkdir -p "$T/out"
    for s in "${shipped[@]}"; do
        stem=$(basename "$s" .ini)
        cp -al "$SHIPPED_OUT/$stem" "$T/out/" 2>/dev/null || cp -a "$SHIPPED_OUT/$stem" "$T/out/" ||
            bad "cannot copy $SHIPPED_OUT/$stem"
    done
fi
"$APOGEE" -q -o "$T/out" --gallery "$T/gal.ini" "$ODD" "${shipped[@]}" 2> "$T/stderr1"
rc=$?
check "--gallery run: exit $rc, expected 0 ($(head -c 300 "$T/stderr1"))" test $rc -eq 0
check "OUT/index.html written" test -s "$T/out/index.html"
echo "render + gallery: $(( $(date +%s) - start )) s, index.html $(stat -c %s "$T/out/index.html" 2>/dev/null) bytes"
check "the page's checks" "$PY" "$CHECK" check "$T/out" "$T/thumbs1" --title "$TITLE"
check "no temporary file left in OUT" bash -c "! ls -a '$T/out' | grep -q '^\\.index\\.html\\.tmp'"

# ---- 2: the browser ----

if [ -n "$CHROMIUM" ]; then
    start=$(date +%s)
    # Every shipped scene's page is taller than 16000 px (the shot was
    # taken again at 32000): start there; the three scenes' fit in 16000.
    first_h=32000
    [ ${#shipped[@]} -le 3 ] && first_h=16000
    if shot "$T/out/index.html" "$T/shot1.png" $first_h; then
        ok
        echo "screenshot: $(( $(date +%s) - start )) s, $("$PY" -c 'import sys; from PIL import Image; print("%dx%d" % Image.open(sys.argv[1]).size)' "$T/shot1.png")"
        check "every thumbnail in the screenshot" "$PY" "$CHECK" find "$T/shot1.png" "$T/thumbs1"
    else
        bad "no screenshot of the page"
    fi
else
    echo "SKIP: chromium is not installed (Debian package chromium; tools/install-deps.sh" \
         "installs it): the page was not checked in a browser"
    skipped=1
fi

# ---- 3: written atomically ----

echo "not a page" > "$T/elsewhere.html"
"$APOGEE" -q -o "$T/a" --gallery "$T/gal.ini" 2>/dev/null
cp "$T/a/index.html" "$T/index1.html"
rm "$T/a/index.html"
ln -s "$T/elsewhere.html" "$T/a/index.html"
"$APOGEE" -q -o "$T/a" --gallery "$T/gal.ini" 2>/dev/null
check "a symlink at index.html is replaced by the page" \
    bash -c "test -f '$T/a/index.html' -a ! -L '$T/a/index.html'"
check "the symlink's target is untouched" grep -qx "not a page" "$T/elsewhere.html"
# The same scene gives the same page, byte for byte (no date in it).
check "a second run writes the same page" cmp -s "$T/index1.html" "$T/a/index.html"
rm -f "$T/a/index.html"
mkdir -p "$T/a/index.html/x"
"$APOGEE" -q -o "$T/a" --gallery "$T/gal.ini" > /dev/null 2> "$T/stderr3"
rc=$?
check "index.html a folder: exit $rc, expected 1" test $rc -eq 1
check "index.html a folder: the message names it: $(cat "$T/stderr3")" \
    grep -q "^apogee: --gallery: $T/a/index.html: cannot replace it: " "$T/stderr3"
check "index.html a folder: no temporary file left" \
    bash -c "! ls -a '$T/a' | grep -q '^\\.index\\.html\\.tmp'"

# ---- 4: --compare ----

mkdir -p "$T/new"
write_scene "$T/new/gal.ini" 50 0    # traj changed, tiny gone, extra new
"$APOGEE" -q -o "$T/cmp" --compare "$T/out" --gallery "$T/new/gal.ini" > "$T/stdout4" 2> "$T/stderr4"
rc=$?
check "--compare --gallery writes the page (exit $rc)" test -s "$T/cmp/index.html"
if grep -q "not built yet" "$T/stderr4"; then
    echo "SKIP: --compare is not built yet ($(grep "not built yet" "$T/stderr4")): the" \
         "comparison section was not checked"
    check "no compare.json: no comparison section" "$PY" "$CHECK" check "$T/cmp" "$T/thumbs2"
else
    check "--compare with a changed item: exit $rc, expected 1 ($(head -c 300 "$T/stderr4"))" \
        test $rc -eq 1
    check "the comparison section" "$PY" "$CHECK" check "$T/cmp" "$T/thumbs2" \
        --changed traj --new extra --missing tiny
    if [ -n "$CHROMIUM" ]; then
        if shot "$T/cmp/index.html" "$T/shot2.png"; then
            check "every thumbnail of the comparison in the screenshot" \
                "$PY" "$CHECK" find "$T/shot2.png" "$T/thumbs2"
        else
            bad "no screenshot of the comparison page"
        fi
    fi
    # A comparison that fails leaves the last one's compare.json: the page
    # must not show it as this run's (main does not ask for it then).
    mkdir -p "$T/bad/gal"
    echo '{"damaged' > "$T/bad/gal/summary.json"
    "$APOGEE" -q -o "$T/cmp" --compare "$T/bad" --gallery "$T/new/gal.ini" > /dev/null 2>&1
    check "a failed comparison: the page shows no earlier run's changes" bash -c \
        "[ -s '$T/cmp/index.html' ] && ! grep -q 'id=\"changed/' '$T/cmp/index.html'"
fi

# ---- 5: a hostile summary.json ----

# --only carries the other items' entries over from the old summary.json
# as they are: the way a damaged or edited one reaches the gallery.
mkdir -p "$T/h"
"$APOGEE" -q -o "$T/h" "$T/gal.ini" 2>/dev/null
"$PY" - "$T/h/gal/summary.json" <<'PYEOF'
import json, sys
path = sys.argv[1]
s = json.load(open(path))
for it in s["items"]:
    if it["name"] == "drag":
        it["params"] = {"big": list(range(100000)), "html": "<script>x</script>&amp;" * 2000,
                        "deep": [[[[[1]]]]], "obj": {"a": {"b": {"c": 1}}}, "t": True, "n": None}
        it["quantities"] = [1, 2, 3]
        it["files"] = ["drag.png", "../../../etc/passwd", "/etc/passwd", "javascript:alert(1)",
                       5, None, {"x": 1}, ".hidden"] + ["f%d.png" % i for i in range(5000)]
        it["warnings"] = ["w<%d>" % i for i in range(5000)] + [7]
        it["texts"] = [{"role": "title", "text": "T" * 200000}, 3, {"role": 1}]
        it["kind"] = {"x": 1}
        it["task"] = "nine"
        it["size_px"] = "big"
        it["sweep"] = {"mode": 3, "keys": [1, "k" * 5000], "values": list(range(10 ** 5))}
    if it["name"] == "angles":
        it["params"] = "not an object"
        it["files"] = "angles.png"
        it["name"] = "angles</h3><script>"
open(path, "w").write(json.dumps(s))
PYEOF
"$APOGEE" -q -o "$T/h" --only traj --gallery "$T/gal.ini" > /dev/null 2> "$T/stderr5"
rc=$?
check "a hostile summary: exit $rc, expected 0 ($(head -c 300 "$T/stderr5"))" test $rc -eq 0
if grep -q "f4999.png" "$T/h/gal/summary.json"; then
    check "a hostile summary: the page" "$PY" "$CHECK" hostile "$T/h" gal drag "<script>x</script>&amp;"
else
    echo "SKIP: --only no longer carries an edited summary.json entry over: the hostile" \
         "summary was not checked"
fi

echo "gallery: $pass passed, $fail failed"
[ $fail -eq 0 ] || exit 1
[ $skipped -eq 0 ] || exit 77
exit 0
