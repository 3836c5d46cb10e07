#!/usr/bin/env bash
# Vector figures from the command line (test_vector.c compares their
# pixels with the PNGs):
#
#   2. PDF: pdffonts lists every font as an embedded subset (emb yes, sub
#      yes); pdftotext finds each title line and legend entry of
#      summary.json's "texts" (whitespace normalised away) and every tick
#      label as a word; pdfinfo's page size is the size asked for, to 0.1
#      pt (85 mm = 240.945 pt: the column.ini figures, 60 mm, 8.5 cm,
#      120 x 80 mm, 3.5 in, 640 x 400 px at 72 dpi, 4000 x 2500 px at 300
#      dpi), and equals summary.json's page_pt; the base text is font_size
#      points: summary's font_px * 72 / dpi, and the tick labels' word
#      height in pdftotext -bbox (DejaVu Sans: ascent + descent = 1.164
#      em) at 6, 8 and 14 pt.
#   3. SVG: well formed (python3's xml.etree parses it; also with XML's
#      specials, control characters and noncharacters in a title), a
#      viewBox "0 0 W H" with W, H = page_pt * dpi / 72 (within 0.5 px of
#      size_px and the PNG's own size), width/height "Npt" = page_pt, and
#      <text> elements holding every legend entry, title line and tick
#      label of summary.json.
#   4. Reproducible: two runs, -j 1 and -j 2 give byte-identical PDF, SVG
#      and EPS; SOURCE_DATE_EPOCH=1700000000 dates the PDF (and EPS)
#      2023-11-14T22:13:20Z, identically in two runs (the PDF's
#      /CreationDate a PDF date, (D:20231114221320...), as ISO 32000-1
#      7.9.4 requires), and without it
#      pdfinfo shows no CreationDate (nor the EPS a %%CreationDate).
#      Errors (exit 2, FILE:LINE: [section] format: ..., nothing written):
#      format = jpg, png, png, empty, pdf in an [animation]; --format bogus,
#      --format png,png, SOURCE_DATE_EPOCH=abc. format = pdf alone writes no
#      PNG, and each folder holds exactly summary.json plus what its
#      "files" list; a [scene] format = pdf applies to the figures while an
#      animation still writes PNG frames; --format overrides a figure's key.
#
# poppler-utils (pdfinfo, pdffonts, pdftotext) and python3 are hard
# dependencies of the test suite (tools/install-deps.sh): a missing one
# fails the test, naming its Debian package. KEEP=1 keeps the folder.
set -u
APOGEE=${APOGEE:?set APOGEE to the apogee binary}
ROOT=${SOURCE_ROOT:?set SOURCE_ROOT to the source tree}
T=$(mktemp -d /tmp/apogee-vector-cli-XXXXXX)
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
missing=0
for tool in pdfinfo:poppler-utils pdffonts:poppler-utils pdftotext:poppler-utils; do
    if ! command -v "${tool%%:*}" >/dev/null 2>&1; then
        bad "${tool%%:*} is not installed: a dependency of the test suite;" \
            "install the Debian package ${tool#*:} (tools/install-deps.sh does)"
        missing=1
    fi
done
if [ -z "$PY" ]; then
    bad "python3 is not installed: install the Debian package python3"
    missing=1
fi
if [ $missing -ne 0 ]; then echo "vector-cli: $pass passed, $fail failed"; exit 1; fi

# ---- 2 and 3: what the files hold, per figure, by python ----

cat > "$T/check.py" <<'PYEOF'
"""check.py SCENE_OUT [NAME=W_PT,H_PT,FONT_PT ...]

Checks every figure item of SCENE_OUT/summary.json whose files hold a .pdf
or an .svg (points 2 and 3 of test_vector.sh); an expectation NAME=... (a
figure's name, or a separate figure's file stem) gives the page size in
points and the base font size asked for. Prints FAIL lines; the exit status
is the number of failures (at most 100). FONT_PT 0: not asked for."""
import json, os, re, struct, subprocess, sys
import xml.etree.ElementTree as ET

folder = sys.argv[1]
expect = {}
for a in sys.argv[2:]:
    name, vals = a.split("=")
    expect[name] = [float(v) for v in vals.split(",")]
fails = 0
checks = 0
# DejaVu Sans: pdftotext's word box is the font's ascent to its descent.
EM_HEIGHT = 0.928 + 0.236


def fail(msg):
    global fails
    fails += 1
    print("FAIL: %s: %s" % (folder, msg), file=sys.stderr)


def check(cond, msg):
    global checks
    checks += 1
    if not cond:
        fail(msg)


def squash(s):
    """No whitespace at all (pdftotext adds and drops spaces and breaks)."""
    return "".join(s.split())


def norm(s):
    return " ".join(s.split())


def run(*cmd):
    return subprocess.run(cmd, capture_output=True, text=True, check=False).stdout


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    return struct.unpack(">II", head[16:24])


summary = json.load(open(os.path.join(folder, "summary.json")))
figures = 0
for item in summary["items"]:
    if item["kind"] != "figure":
        continue
    files = item["files"]
    stems = sorted({f.rsplit(".", 1)[0] for f in files})
    page = item["page_pt"]
    dpi = item["dpi"]
    size = item["size_px"]
    texts = item["texts"]
    titles = [t["text"] for t in texts if t["role"] == "title"]
    ticks = [t["text"] for t in texts if t["role"] == "tick"]
    legend = item["legend"]
    # (A figure too small for its text leaves the title or the legend out,
    # and says so: text is never shrunk to fit.)
    warned = " ".join(item.get("warnings", []))
    check((len(legend) > 0 or "the legend" in warned) and len(ticks) > 0,
          "%s: summary has a legend (or says it is left out) and ticks" % item["name"])
    check(len(titles) > 0 or "title" in " ".join(item.get("warnings", [])),
          "%s: no title, and no warning that it was left out" % item["name"])
    check(sorted(t["text"] for t in texts if t["role"] == "legend") == sorted(legend),
          "%s: texts with role legend are the legend" % item["name"])
    exp = expect.get(item["name"])
    font_pt = item["font_px"] * 72 / dpi
    if exp:
        check(abs(page[0] - exp[0]) < 0.01 and abs(page[1] - exp[1]) < 0.01,
              "%s: page_pt %s, asked for %s" % (item["name"], page, exp[:2]))
        check(exp[2] == 0 or abs(font_pt - exp[2]) < 0.01,
              "%s: font_px * 72 / dpi = %.3f pt, asked for %g" % (item["name"], font_pt, exp[2]))
    # A sweep's separate figures share their axes (the ticks), but summary's
    # texts and legend are those of the first figure (its first file).
    first = files[0].rsplit(".", 1)[0]
    for stem in stems:
        figures += 1
        label = "%s %s" % (item["name"], stem)
        e = expect.get(stem, exp)
        titles = [t["text"] for t in texts if t["role"] == "title"] if stem == first else []
        legend = item["legend"] if stem == first else []
        png = os.path.join(folder, stem + ".png")
        if os.path.exists(png):
            check(tuple(size) == png_size(png),
                  "%s: size_px %s, the PNG is %s" % (label, size, png_size(png)))
        pdf = os.path.join(folder, stem + ".pdf")
        if stem + ".pdf" in files:
            # pdfinfo: the page, to 0.1 pt.
            info = run("pdfinfo", pdf)
            m = re.search(r"^Page size:\s+([\d.]+) x ([\d.]+) pts", info, re.M)
            check(m is not None, "%s: pdfinfo gives no page size:\n%s" % (label, info))
            if m:
                w, h = float(m.group(1)), float(m.group(2))
                check(abs(w - page[0]) <= 0.1 and abs(h - page[1]) <= 0.1,
                      "%s: pdfinfo page %g x %g pt, summary page_pt %s" % (label, w, h, page))
                if e:
                    check(abs(w - e[0]) <= 0.1 and abs(h - e[1]) <= 0.1,
                          "%s: pdfinfo page %g x %g pt, asked for %g x %g" % (label, w, h, e[0], e[1]))
            # pdffonts: every font an embedded subset.
            rows = [l for l in run("pdffonts", pdf).splitlines()[2:] if l.strip()]
            check(len(rows) > 0, "%s: pdffonts lists no font" % label)
            for row in rows:
                col = row.split()
                # name type... encoding emb sub uni object ID: emb and sub are the 5th and
                # 4th fields from the end.
                check(len(col) >= 6 and col[-5] == "yes" and col[-4] == "yes" and "+" in col[0],
                      "%s: font not an embedded subset: %s" % (label, row))
            # pdftotext: the title lines, the legend and every tick label.
            text = run("pdftotext", pdf, "-")
            flat = squash(text)
            for s in titles + legend:
                check(squash(s) in flat, "%s: pdftotext does not find %r" % (label, s))
            words = text.split()
            for t in sorted(set(ticks)):
                n = ticks.count(t)
                check(words.count(t) >= n,
                      "%s: tick label %r drawn %d times, pdftotext has the word %d times"
                      % (label, t, n, words.count(t)))
            # The base text size: tick labels' word boxes, in points.
            if e and e[2] > 0:
                bbox = run("pdftotext", "-bbox", pdf, "-")
                hs = sorted(float(m.group(2)) - float(m.group(1)) for m in re.finditer(
                    r'<word xMin="[\d.]+" yMin="([\d.]+)" xMax="[\d.]+" yMax="([\d.]+)">([^<]*)</word>',
                    bbox) if m.group(3) in ticks)
                check(len(hs) > 0, "%s: no tick label in pdftotext -bbox" % label)
                if hs:
                    med = hs[len(hs) // 2]
                    check(abs(med / e[2] / EM_HEIGHT - 1) < 0.05,
                          "%s: tick labels %.3f pt high, %g pt text would be %.3f" %
                          (label, med, e[2], e[2] * EM_HEIGHT))
        svg = os.path.join(folder, stem + ".svg")
        if stem + ".svg" in files:
            try:
                root = ET.parse(svg).getroot()
            except ET.ParseError as err:
                fail("%s: the SVG is not well formed: %s" % (label, err))
                continue
            ns = "{http://www.w3.org/2000/svg}"
            check(root.tag == ns + "svg", "%s: the root is %s, not svg" % (label, root.tag))
            vb = root.get("viewBox", "").split()
            check(len(vb) == 4, "%s: viewBox %r" % (label, root.get("viewBox")))
            if len(vb) == 4:
                vb = [float(v) for v in vb]
                want = [page[0] * dpi / 72, page[1] * dpi / 72]
                check(vb[0] == 0 and vb[1] == 0, "%s: viewBox starts at %s" % (label, vb[:2]))
                check(abs(vb[2] - want[0]) < 0.002 and abs(vb[3] - want[1]) < 0.002,
                      "%s: viewBox %s, page_pt * dpi / 72 = %s" % (label, vb, want))
                check(abs(vb[2] - size[0]) <= 0.5 and abs(vb[3] - size[1]) <= 0.5,
                      "%s: viewBox %s, more than 0.5 px from size_px %s" % (label, vb, size))
            for attr, want in (("width", page[0]), ("height", page[1])):
                v = root.get(attr, "")
                check(v.endswith("pt") and abs(float(v[:-2] or "nan") - want) < 0.002,
                      "%s: %s=%r, page_pt %.4f" % (label, attr, v, want))
            strings = [norm("".join(t.itertext())) for t in root.iter(ns + "text")]
            for s in legend + titles:
                check(norm(s) in strings, "%s: no <text> holds %r" % (label, s))
            for t in sorted(set(ticks)):
                check(strings.count(t) >= ticks.count(t),
                      "%s: tick label %r drawn %d times, %d <text> hold it" %
                      (label, t, ticks.count(t), strings.count(t)))
check(figures > 0, "no figure with a PDF or SVG")
print("%s: %d figure files, %d checks, %d failed" % (folder, figures, checks, fails))
sys.exit(min(fails, 100))
PYEOF

# pt of a length: mm, in or px at a dpi.
mm() { awk -v v="$1" 'BEGIN { printf "%.6f", v * 72 / 25.4 }'; }
inch() { awk -v v="$1" 'BEGIN { printf "%.6f", v * 72 }'; }
px() { awk -v v="$1" -v d="$2" 'BEGIN { printf "%.6f", v * 72 / d }'; }

# The shipped column: 85 mm wide figures (240.945 pt) with 8 pt text.
"$APOGEE" -q -o "$T/ship" --format pdf,svg --only task2 --only task3 --only task5 --only task8 \
    --only task9 "$ROOT/scenes/column.ini"
check "column.ini renders as pdf, svg" test $? -eq 0
check "column.ini's figures: text, fonts, page size, SVG" "$PY" "$T/check.py" "$T/ship/column" \
    "task2=$(mm 85),$(mm 60),8" "task3=$(mm 85),$(mm 60),8" "task5=$(mm 85),$(mm 65),8" \
    "task8=$(mm 85),$(mm 60),8" "task9=$(mm 85),$(mm 170),8"
w=$(pdfinfo "$T/ship/column/task2.pdf" | awk '/^Page size:/ { print $3 }')
check "column.ini task2.pdf is 240.9 pt wide (85 mm), pdfinfo says '$w'" \
    awk -v w="$w" 'BEGIN { exit !(w > 240.85 && w < 241.05) }'

# Sizes of our own, and 6 and 14 pt text; a sweep's separate figures and
# task 11 (its globe as an image) too.
cat > "$T/sizes.ini" <<'EOF'
[figure mm60]
task = 2
width = 60mm
height = 45mm
dpi = 300
font_size = 6

[figure cm85]
task = 2
width = 8.5cm
height = 6cm
dpi = 150
font_size = 8

[figure mm120x80]
task = drag
width = 120mm
height = 80mm
dpi = 200
font_size = 14

[figure in35]
task = 2
width = 3.5in
height = 2.5in
dpi = 300
font_size = 14

[figure px640]
task = 2
width = 640
height = 400
dpi = 72
font_size = 8

[figure px4000]
task = 2
width = 4000
height = 2500
dpi = 300

[figure tiny600]
task = analytic
width = 60mm
height = 45mm
dpi = 600
font_size = 6

[figure sep]
task = 2
width = 85mm
height = 60mm
dpi = 300
font_size = 8
g = 1.62, 9.81
sweep = separate

[figure globe]
task = planet
width = 120mm
height = 80mm
dpi = 150
EOF
"$APOGEE" -q -o "$T/own" --format png,pdf,svg "$T/sizes.ini"
check "sizes.ini renders as png, pdf, svg" test $? -eq 0
check "sizes.ini's figures: text, fonts, page size, SVG" "$PY" "$T/check.py" "$T/own/sizes" \
    "mm60=$(mm 60),$(mm 45),6" "cm85=$(mm 85),$(mm 60),8" "mm120x80=$(mm 120),$(mm 80),14" \
    "in35=$(inch 3.5),$(inch 2.5),14" "px640=$(px 640 72),$(px 400 72),8" \
    "px4000=$(px 4000 300),$(px 2500 300),0" "tiny600=$(mm 60),$(mm 45),6" \
    "sep=$(mm 85),$(mm 60),8" "globe=$(mm 120),$(mm 80),0"

# Hostile text: XML's specials, control characters and Unicode
# noncharacters in a title and an axis label. Each is either rendered
# (exit 0: the SVG parses and holds the title as it was given, less what
# XML cannot hold, and pdftotext finds its plain part) or refused as a
# scene error at its line (exit 2); never a render failure (exit 1) or an
# SVG that is not XML.
hostile() { # name, formats (svg, or pdf,eps), then the title as printf's format
    local name=$1 formats=$2 scene="$T/hostile-$1.ini" out="$T/out-hostile-$1-$2"
    printf "[figure f]\ntask = 2\ntitle = $3\nxlabel = $3\n" > "$scene"
    "$APOGEE" -q -o "$out" --format "$formats" "$scene" 2> "$T/stderr"
    local rc=$?
    if [ $rc -eq 2 ]; then
        check "hostile $name ($formats): refused at the title's line: '$(head -n 1 "$T/stderr")'" \
            grep -Eq "^$scene:3: \\[figure f\\] title: " "$T/stderr"
        return
    fi
    check "hostile $name ($formats): exit $rc, expected 0 or 2 (a scene error): $(head -n 1 "$T/stderr")" \
        test $rc -eq 0
    [ $rc -eq 0 ] || return
    if [ "$formats" = svg ]; then
        check "hostile $name: the SVG is well formed XML with the title" "$PY" - "$out/hostile-$name/f.svg" <<'PYEOF'
import sys
import xml.etree.ElementTree as ET
try:
    root = ET.parse(sys.argv[1]).getroot()
except ET.ParseError as err:
    print("not well formed: %s" % err, file=sys.stderr)
    sys.exit(1)
texts = ["".join(t.itertext()) for t in root.iter("{http://www.w3.org/2000/svg}text")]
sys.exit(0 if any("tail" in t and "head" in t for t in texts) else 1)
PYEOF
    else
        check "hostile $name: pdftotext finds the title's plain words" \
            bash -c "pdftotext '$out/hostile-$name/f.pdf' - | grep -q 'head.*tail'"
        check "hostile $name: an EPS" grep -aq '^%!PS-Adobe-3.0 EPSF-3.0' "$out/hostile-$name/f.eps"
    fi
}
for formats in svg pdf,eps; do
    hostile xml $formats 'head <b> & "q" '"'"'a'"'"' ]]> <!-- c --> &amp; tail'
    hostile control $formats 'head \001\033[31m\177 tail'
    hostile nonchar_fffe $formats 'head \357\277\276 tail'
    hostile nonchar_ffff $formats 'head \357\277\277 tail'
    hostile nonchar_10ffff $formats 'head \364\217\277\277 tail'
    hostile nonchar_fdd0 $formats 'head \357\267\220 tail'
    # A UTF-16 surrogate written as UTF-8 (ED A0 80) is not UTF-8 at all.
    hostile surrogate $formats 'head \355\240\200 tail'
done

# ---- 4: reproducible bytes, dates ----

repro=(--only task2 --only task5 --only task9 "$ROOT/scenes/column.ini")
for run in a b j1 j2; do
    jobs=""
    case $run in j1) jobs="-j 1" ;; j2) jobs="-j 2" ;; esac
    # shellcheck disable=SC2086
    env -u SOURCE_DATE_EPOCH "$APOGEE" -q -o "$T/r-$run" $jobs --format pdf,svg,eps "${repro[@]}"
    env -u SOURCE_DATE_EPOCH "$APOGEE" -q -o "$T/r-$run" $jobs --format pdf,svg,eps \
        --only planet "$ROOT/scenes/task11.ini"
    env -u SOURCE_DATE_EPOCH "$APOGEE" -q -o "$T/r-$run" $jobs --format pdf,svg,eps \
        --only planets --only fan "$ROOT/scenes/sweeps.ini"
done
n=0
for f in "$T"/r-a/*/*.pdf "$T"/r-a/*/*.svg "$T"/r-a/*/*.eps; do
    rel=${f#"$T/r-a/"}
    n=$((n + 1))
    check "two runs give the same $rel" cmp -s "$f" "$T/r-b/$rel"
    check "-j 1 and -j 2 give the same $rel" cmp -s "$T/r-j1/$rel" "$T/r-j2/$rel"
    check "-j 1 and the default give the same $rel" cmp -s "$T/r-j1/$rel" "$f"
done
check "reproducibility compared 27 vector files, found $n" test "$n" -eq 27
for f in "$T"/r-a/*/*.pdf; do
    check "no CreationDate in pdfinfo of ${f#"$T/"} without SOURCE_DATE_EPOCH" \
        bash -c "! pdfinfo '$f' | grep -q '^CreationDate'"
done
for f in "$T"/r-a/*/*.eps; do
    check "no %%CreationDate in ${f#"$T/"} without SOURCE_DATE_EPOCH" \
        bash -c "! grep -aq '^%%CreationDate' '$f'"
done

# The time zone changes nothing (cairo dates a PDF in local time, whose
# form is longer east or west of UTC): undated, and dated (e2 runs in
# another zone than e1).
env -u SOURCE_DATE_EPOCH TZ=Asia/Kolkata "$APOGEE" -q -o "$T/r-tz" --format pdf,svg,eps "${repro[@]}"
for f in "$T"/r-tz/column/*.pdf "$T"/r-tz/column/*.eps "$T"/r-tz/column/*.svg; do
    check "TZ=Asia/Kolkata gives the same ${f#"$T/r-tz/"}" cmp -s "$f" "$T/r-a/${f#"$T/r-tz/"}"
done
for run in e1 e2; do
    tz=UTC
    [ "$run" = e2 ] && tz=America/St_Johns
    SOURCE_DATE_EPOCH=1700000000 TZ=$tz "$APOGEE" -q -o "$T/$run" --format pdf,svg,eps "${repro[@]}"
    check "SOURCE_DATE_EPOCH=1700000000 renders (TZ=$tz)" test $? -eq 0
done
for f in "$T"/e1/column/*; do
    check "two SOURCE_DATE_EPOCH runs in two time zones give the same ${f#"$T/e1/"}" \
        cmp -s "$f" "$T/e2/${f#"$T/e1/"}"
done
pdf="$T/e1/column/task2.pdf"
date=$(pdfinfo -isodates "$pdf" | awk '/^CreationDate:/ { print $2 }')
check "SOURCE_DATE_EPOCH=1700000000: CreationDate 2023-11-14T22:13:20Z, pdfinfo says '$date'" \
    test "$date" = "2023-11-14T22:13:20Z" -o "$date" = "2023-11-14T22:13:20+00"
# ISO 32000-1 7.9.4: a date is (D:YYYYMMDDHHmmSSOHH'mm), "the prefix D:
# shall be present" (cairo 1.16 writes it without).
check "the PDF's /CreationDate is (D:20231114221320...), found '$(grep -ao '/CreationDate ([^)]*)' "$pdf")'" \
    grep -aq "/CreationDate (D:20231114221320" "$pdf"
check "the EPS's %%CreationDate is 2023-11-14 22:13:20" \
    grep -aEq "^%%CreationDate: .*(2023-11-14.22:13:20|20231114221320)" "$T/e1/column/task2.eps"
check "the dated PDF differs from the undated one" \
    bash -c "! cmp -s '$pdf' '$T/r-a/column/task2.pdf'"

# ---- 4: errors ----

# expect_error NAME PATTERN: $T/NAME.ini from stdin; exit 2, a first stderr
# line "FILE:LINE: ..." matching PATTERN, and no output folder.
expect_error() {
    local name=$1 pattern=$2 scene="$T/$1.ini" out="$T/out-$1"
    cat > "$scene"
    "$APOGEE" -o "$out" "$scene" > "$T/stdout" 2> "$T/stderr"
    local rc=$?
    local first; first=$(head -n 1 "$T/stderr")
    if [ $rc -ne 2 ]; then bad "$name: exit $rc, expected 2 ($first)"; return; fi
    if ! grep -Eq -- "^$scene:[0-9]+: " <<< "$first"; then bad "$name: no FILE:LINE: in '$first'"; return; fi
    if ! grep -Eq -- "$pattern" <<< "$first"; then bad "$name: '$first' does not match '$pattern'"; return; fi
    if [ -e "$out" ]; then bad "$name: the output folder was created"; return; fi
    ok
}
expect_error format_jpg ":3: \\[figure f\\] format: .*jpg" <<'EOF'
[figure f]
task = 2
format = jpg
EOF
expect_error format_twice ":4: \\[figure f\\] format: .*png.*twice" <<'EOF'
[figure f]
task = 2
u = 10
format = png, png
EOF
expect_error format_empty ":3: \\[figure f\\] format: " <<'EOF'
[figure f]
task = 2
format =
EOF
expect_error format_animation ":7: \\[animation a\\] format: " <<'EOF'
[figure f]
task = 2

[animation a]
task = 2
frames = 2
format = pdf
EOF
expect_error format_scene_list ":2: \\[scene\\] format: .*gif" <<'EOF'
[scene]
format = png, gif
[figure f]
task = 2
EOF

printf '[figure f]\ntask = 2\n' > "$T/plain.ini"
# expect_usage NAME PATTERN CMD...: exit 2, PATTERN on stderr, no output folder.
expect_usage() {
    local name=$1 pattern=$2; shift 2
    "$@" > "$T/stdout" 2> "$T/stderr"
    local rc=$?
    if [ $rc -ne 2 ]; then bad "$name: exit $rc, expected 2"; return; fi
    if ! grep -Eq -- "$pattern" "$T/stderr"; then
        bad "$name: stderr '$(head -n 1 "$T/stderr")' does not match '$pattern'"; return
    fi
    if [ -e "$T/out-$name" ]; then bad "$name: the output folder was created"; return; fi
    ok
}
expect_usage format_bogus "--format.*bogus" "$APOGEE" -o "$T/out-format_bogus" --format bogus "$T/plain.ini"
expect_usage format_cli_twice "--format.*twice" "$APOGEE" -o "$T/out-format_cli_twice" --format png,png "$T/plain.ini"
expect_usage epoch_abc "SOURCE_DATE_EPOCH.*abc" \
    env SOURCE_DATE_EPOCH=abc "$APOGEE" -o "$T/out-epoch_abc" --format pdf "$T/plain.ini"

# ---- 4: what is written is what "files" lists ----

# listed DIR: every item's files (an animation's is its folder), one a line.
listed() {
    "$PY" - "$1/summary.json" <<'PYEOF'
import json, sys
for item in json.load(open(sys.argv[1]))["items"]:
    for f in item["files"]:
        print(f)
PYEOF
}
# same_listing NAME DIR: DIR holds summary.json and exactly its files, none twice.
same_listing() {
    local name=$1 d=$2
    local have want
    have=$(cd "$d" && ls -A | grep -vx summary.json | sort)
    want=$(listed "$d" | sort)
    if [ "$have" != "$want" ]; then
        bad "$name: the folder holds [$(echo $have)], summary.json files [$(echo $want)]"
    elif [ -n "$(listed "$d" | sort | uniq -d)" ]; then
        bad "$name: summary.json lists a file twice"
    else
        ok
    fi
}

cat > "$T/kinds.ini" <<'EOF'
[scene]
width = 400
height = 250

[figure a]
task = 2
format = pdf

[figure b]
task = 2
g = 1.62, 9.81
sweep = separate
format = svg, eps

[figure c]
task = 2
EOF
"$APOGEE" -q -o "$T/k" "$T/kinds.ini"
check "kinds.ini renders" test $? -eq 0
same_listing "kinds.ini" "$T/k/kinds"
check "format = pdf alone: a.pdf, no a.png" test -s "$T/k/kinds/a.pdf" -a ! -e "$T/k/kinds/a.png"
check "a's files are [a.pdf]" test "$(listed "$T/k/kinds" | grep '^a\.')" = "a.pdf"
check "sweep = separate, format = svg, eps: b_g-1.62.svg and .eps" \
    test -s "$T/k/kinds/b_g-1.62.svg" -a -s "$T/k/kinds/b_g-1.62.eps" -a ! -e "$T/k/kinds/b_g-1.62.png"
check "no format: c.png alone" test -s "$T/k/kinds/c.png" -a ! -e "$T/k/kinds/c.pdf"
check "a.pdf is a PDF" grep -aq '^%PDF-' "$T/k/kinds/a.pdf"
check "b_g-9.81.eps is an EPS" grep -aq '^%!PS-Adobe-3.0 EPSF-3.0' "$T/k/kinds/b_g-9.81.eps"

# --format overrides the scene's key, for every figure.
"$APOGEE" -q -o "$T/k2" --format png,eps "$T/kinds.ini"
check "--format png,eps renders" test $? -eq 0
same_listing "kinds.ini --format png,eps" "$T/k2/kinds"
check "--format png,eps: a.png and a.eps, no a.pdf" \
    test -s "$T/k2/kinds/a.png" -a -s "$T/k2/kinds/a.eps" -a ! -e "$T/k2/kinds/a.pdf"
check "--format png,eps: b_g-1.62.png, no .svg" \
    test -s "$T/k2/kinds/b_g-1.62.png" -a ! -e "$T/k2/kinds/b_g-1.62.svg"

# [scene] format = pdf: the figures' format; the animation stays PNG frames.
cat > "$T/mixed.ini" <<'EOF'
[scene]
width = 320
height = 200
format = pdf

[figure f]
task = 2

[animation m]
task = 2
frames = 3
EOF
"$APOGEE" -q -o "$T/m" "$T/mixed.ini"
check "mixed.ini renders" test $? -eq 0
same_listing "mixed.ini" "$T/m/mixed"
check "[scene] format = pdf: f.pdf, no f.png" test -s "$T/m/mixed/f.pdf" -a ! -e "$T/m/mixed/f.png"
frames=$(ls "$T/m/mixed/m" 2>/dev/null | tr '\n' ' ')
check "the animation is 3 PNG frames, found '$frames'" \
    test "$frames" = "frame_00000.png frame_00001.png frame_00002.png "
check "frame 0 is a PNG" bash -c "head -c 8 '$T/m/mixed/m/frame_00000.png' | grep -aq PNG"
check "no vector file of the animation" bash -c "! ls '$T/m/mixed' | grep -q '^m\\.'"
check "--check passes a [scene] format = pdf with an animation" "$APOGEE" -q --check "$T/mixed.ini"

echo "vector-cli: $pass passed, $fail failed"
[ $fail -eq 0 ]
