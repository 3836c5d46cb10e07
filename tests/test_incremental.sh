#!/usr/bin/env bash
# A folder's manifest and incremental runs (issue 13, parts 2 and 6):
# summary.json lists what apogee wrote, so a run removes the outputs of
# items that are gone and keeps everything else (other items' files and
# files somebody put there); an item whose inputs and files are unchanged
# is not rendered again (its files keep their inodes), one changed key
# re-renders that item alone, and --depfile lets make and ninja skip apogee
# altogether. Speed is measured in bench/run.sh, not here.
set -u
APOGEE=${APOGEE:?}
ROOT=${SOURCE_ROOT:?}
T=$(mktemp -d /tmp/apogee-incr-XXXXXX)
trap 'rm -rf "$T"' EXIT
fail=0
ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fail=1; }
PY=/usr/bin/python3
cd "$T" || exit 1

cat >s.ini <<'INI'
; a scene with figures, formats, a CSV and an animation
[scene]
width = 360
height = 240
font_size = 7
[figure a]
task = analytic
u = 10
[figure b]
task = simple
format = png, pdf
csv = on
[figure c]
task = maxrange
[animation d]
task = analytic
frames = 4
INI
inode() { stat -c %i "$1" 2>/dev/null || echo none; }
names() { $PY -c 'import json,sys; print(" ".join(i["name"] for i in json.load(open(sys.argv[1]))["items"]))' "$1"; }

"$APOGEE" -q -o out s.ini || bad "first run failed"
for f in a.png b.png b.pdf b.csv c.png d/frame_00003.png; do
    [ -f "out/s/$f" ] || bad "first run: out/s/$f missing"
done
echo "my notes" >out/s/notes.txt
mkdir out/s/extra && echo x >out/s/extra/data
cp out/s/summary.json sum1
ia=$(inode out/s/a.png); ib=$(inode out/s/b.pdf); ic=$(inode out/s/c.png)
id=$(inode out/s/d/frame_00002.png)

# 1. Nothing changed: nothing is rendered, nothing rewritten.
out=$("$APOGEE" -v -o out s.ini 2>&1) || bad "second run failed: $out"
n=$(grep -c ': up to date$' <<<"$out")
[ "$n" = 4 ] && ok "an unchanged scene: all 4 items up to date" ||
    bad "an unchanged scene: $n of 4 items up to date: $out"
grep -q 'model and layout\|frames in' <<<"$out" && bad "an unchanged scene rendered something: $out"
[ "$(inode out/s/a.png) $(inode out/s/b.pdf) $(inode out/s/c.png) $(inode out/s/d/frame_00002.png)" \
  = "$ia $ib $ic $id" ] && ok "its files are the same files (same inodes)" ||
    bad "files were written again"
cmp -s sum1 out/s/summary.json && ok "summary.json is byte-identical" ||
    bad "summary.json changed: $(diff sum1 out/s/summary.json | head -5)"
[ -f out/s/notes.txt ] && [ -f out/s/extra/data ] && ok "the user's file and folder survive" ||
    bad "the user's files were lost"
q=$("$APOGEE" -o out s.ini) && [ -z "$q" ] && ok "an up-to-date run prints no file" ||
    bad "an up-to-date run printed: $q"

# 2. A comment and a blank line change nothing.
printf '\n; a comment\n' >>s.ini
out=$("$APOGEE" -v -o out s.ini 2>&1)
[ "$(grep -c ': up to date$' <<<"$out")" = 4 ] && ok "a comment re-renders nothing" ||
    bad "a comment re-rendered: $out"

# 3. One key of one item: that item alone.
sed -i 's/^u = 10$/u = 12/' s.ini
out=$("$APOGEE" -v -o out s.ini 2>&1)
[ "$(inode out/s/a.png)" != "$ia" ] && ok "u = 12 re-renders figure a" || bad "figure a was not re-rendered"
[ "$(inode out/s/b.pdf) $(inode out/s/c.png) $(inode out/s/d/frame_00002.png)" = "$ib $ic $id" ] &&
    [ "$(grep -c ': up to date$' <<<"$out")" = 3 ] && ok "...and nothing else" ||
    bad "other items were re-rendered: $out"
u=$($PY -c 'import json; print([i for i in json.load(open("out/s/summary.json"))["items"] if i["name"]=="a"][0]["params"]["u"])')
[ "$u" = 12 ] && ok "summary.json has the new u" || bad "summary.json has u = $u"
ia=$(inode out/s/a.png)

# 4. A file changed or deleted behind apogee's back is rendered again.
printf 'x' >>out/s/c.png
rm out/s/d/frame_00001.png
out=$("$APOGEE" -v -o out s.ini 2>&1)
grep -q 's/c: up to date' <<<"$out" && bad "a changed c.png counted as up to date"
grep -q 's/d: up to date' <<<"$out" && bad "an animation missing a frame counted as up to date"
[ -f out/s/d/frame_00001.png ] && cmp -s <(head -c -1 out/s/c.png) out/s/c.png; \
    [ -f out/s/d/frame_00001.png ] && $PY - out/s <<'PYEOF' && ok "tampered and missing files are rendered again" || bad "tampered files were not restored"
import hashlib, json, os, sys
d = sys.argv[1]
for it in json.load(open(os.path.join(d, "summary.json")))["items"]:
    for f, h in it["sha256"].items():
        p = os.path.join(d, f)
        if os.path.isdir(p):
            lines = "".join("%s  %s\n" % (hashlib.sha256(open(os.path.join(p, n), "rb").read()).hexdigest(), n)
                            for n in sorted(os.listdir(p)))
            got = hashlib.sha256(lines.encode()).hexdigest()
        else:
            got = hashlib.sha256(open(p, "rb").read()).hexdigest()
        if got != h:
            sys.exit("%s: %s, summary says %s" % (f, got, h))
PYEOF

# 5. A [scene] key re-renders every item; --force renders all anyway.
sed -i 's/^font_size = 7$/font_size = 7.5/' s.ini
out=$("$APOGEE" -v -o out s.ini 2>&1)
[ "$(grep -c ': up to date$' <<<"$out")" = 0 ] && ok "a [scene] key re-renders every item" ||
    bad "a [scene] key left items up to date: $out"
ia=$(inode out/s/a.png)
out=$("$APOGEE" -v --force -o out s.ini 2>&1)
[ "$(grep -c ': up to date$' <<<"$out")" = 0 ] && [ "$(inode out/s/a.png)" != "$ia" ] &&
    ok "--force renders everything" || bad "--force left items alone: $out"

# 6. Another font file (the same face, other bytes) re-renders its items.
font=$(fc-match -f '%{file}' 'DejaVu Sans')
cp "$font" myfont.ttf
sed -i "s|^\[figure c\]$|[figure c]\nfont = $T/myfont.ttf|" s.ini
"$APOGEE" -q -o out s.ini
ic=$(inode out/s/c.png)
out=$("$APOGEE" -v -o out s.ini 2>&1)
grep -q 's/c: up to date' <<<"$out" || bad "figure c with an unchanged font file was re-rendered"
printf '\0\0\0\0' >>myfont.ttf
out=$("$APOGEE" -v -o out s.ini 2>&1)
grep -q 's/c: up to date' <<<"$out" && bad "a changed font file left figure c up to date"
grep -q 's/a: up to date' <<<"$out" && [ "$(inode out/s/c.png)" != "$ic" ] &&
    ok "a changed font file re-renders only the items that use it" ||
    bad "font change: $out"

# 7. The scene's path is in the files (PNG Source): another path re-renders.
mkdir sub && cp s.ini sub/s.ini
out=$("$APOGEE" -v -o out sub/s.ini 2>&1)
[ "$(grep -c ': up to date$' <<<"$out")" = 0 ] && ok "the scene read from another path re-renders" ||
    bad "another path left items up to date: $out"
"$APOGEE" -q -o out s.ini

# 8. Remove an item: its files go (the figure's PNG, PDF and CSV), nothing else.
ia=$(inode out/s/a.png); ic=$(inode out/s/c.png); id=$(inode out/s/d/frame_00002.png)
$PY - s.ini <<'PYEOF'
import re, sys
t = open(sys.argv[1]).read()
open(sys.argv[1], "w").write(re.sub(r"\[figure b\]\n(?:[^\[]*\n)", "", t))
PYEOF
grep -q 'figure b' s.ini && bad "could not remove [figure b] from the scene"
"$APOGEE" -q -o out s.ini || bad "run without b failed"
for f in b.png b.pdf b.csv; do [ -e "out/s/$f" ] && bad "removed item b: out/s/$f is still there"; done
[ "$(inode out/s/a.png) $(inode out/s/c.png) $(inode out/s/d/frame_00002.png)" = "$ia $ic $id" ] &&
    ok "removing figure b removes b.png, b.pdf and b.csv and leaves the rest untouched" ||
    bad "removing b touched other items"
[ "$(names out/s/summary.json)" = "a c d" ] && ok "summary.json lists a c d" ||
    bad "summary.json lists $(names out/s/summary.json)"
[ "$(cat out/s/notes.txt)" = "my notes" ] && [ -f out/s/extra/data ] &&
    ok "the user's files survive every run" || bad "the user's files were lost"

# 9. --only merges into the summary; the other items keep their files.
out=$("$APOGEE" -q --force --only c -o out s.ini 2>&1) || bad "--only c failed: $out"
[ "$(names out/s/summary.json)" = "a c d" ] && [ -f out/s/a.png ] && [ -d out/s/d ] &&
    ok "--only c keeps a and d in summary.json and in the folder" ||
    bad "--only c: summary lists $(names out/s/summary.json)"
[ "$(inode out/s/c.png)" != "$ic" ] && [ "$(inode out/s/a.png)" = "$ia" ] &&
    ok "--only --force re-renders c alone" || bad "--only --force rendered the wrong items"

# 10. A file of the user's with the name of a new item's output: replaced, with a warning.
echo mine >out/s/e.png
cat >>s.ini <<'INI'
[figure e]
task = analytic
INI
out=$("$APOGEE" -o out s.ini 2>&1)
grep -q 'warning: out/s/e.png was not written by apogee' <<<"$out" && ok "replacing a user's e.png warns" ||
    bad "no warning for replacing the user's e.png: $out"
$PY -c 'import sys; sys.exit(open("out/s/e.png","rb").read(4) != b"\x89PNG")' &&
    ok "...and e.png is the figure" || bad "e.png is not the figure"
echo mine >out/s/e.png.keep
[ -f out/s/e.png.keep ] || bad "setup"

# 11. --depfile: make and ninja rerun apogee only when a scene or font changes.
"$APOGEE" -q -o "out dir" --depfile deps.d s.ini || bad "--depfile run failed"
head -1 deps.d | grep -qF 'out\ dir out\ dir/s/summary.json:' && grep -qF ' s.ini ' deps.d &&
    grep -qF "$T/myfont.ttf" deps.d && grep -qF "$font" deps.d &&
    ok "the depfile names the outputs, the scene and both font files (spaces escaped)" ||
    bad "depfile: $(cat deps.d)"
cat >Makefile <<MK
figs: s.ini
	"$APOGEE" -q -o figs --depfile figs.d s.ini
-include figs.d
MK
make -s figs >/dev/null 2>&1 && [ -f figs/s/a.png ] || bad "make: the rule failed"
[ "$(make -s figs 2>&1)" = "" ] && make -q figs && ok "make: the second make does nothing" ||
    bad "make reran apogee"
sleep 1; touch myfont.ttf
make -q figs && bad "make: a touched font left figs up to date" || ok "make: a touched font makes figs again"
if command -v meson >/dev/null && command -v ninja >/dev/null; then
    cp -r "$ROOT/docs/meson" mesonex
    PATH=$(dirname "$APOGEE"):$PATH meson setup mesonex/build mesonex >/dev/null 2>&1 ||
        bad "meson setup of docs/meson failed"
    PATH=$(dirname "$APOGEE"):$PATH ninja -C mesonex/build >/dev/null 2>&1 &&
        [ -f mesonex/build/figures/figures/trajectory.png ] && ok "docs/meson builds the figures" ||
        bad "docs/meson: ninja failed"
    PATH=$(dirname "$APOGEE"):$PATH ninja -C mesonex/build 2>&1 | grep -q 'no work to do' &&
        ok "docs/meson: the second ninja has no work" || bad "docs/meson: ninja reran apogee"
    ninja -C mesonex/build -t deps 2>/dev/null | grep -qF "$font" &&
        ok "docs/meson: ninja records the font as a dependency" || bad "ninja does not know the font"
    sleep 1; sed -i 's/^u = 10$/u = 11/' mesonex/figures.ini
    PATH=$(dirname "$APOGEE"):$PATH ninja -C mesonex/build 2>&1 | grep -q 'Generating figures' &&
        ok "docs/meson: editing the scene reruns apogee" || bad "docs/meson: an edit did not rerun apogee"
else
    echo "SKIP: meson or ninja not installed"
fi

[ "$fail" = 0 ] && echo "incremental: all passed"
exit "$fail"
