#!/usr/bin/env bash
# Issue 24: what apogee reads and refuses, and what it says (points 1-2
# are tests/test_reserved.sh, 6 is test_video.sh's):
#   3-5. work budgets over the whole item: task 2's points over a sweep
#      (and a CSV), task 9's steps over a sweep, an animation's curves
#      times frames, task 11's turns of the planet: refused by --check
#      with exit 2 at the key's line, naming the value that fits;
#   7. a drag whose terminal fall alone is over the step budget is refused
#      by an estimate, in little memory;
#   8. an item whose files list one name 5000 times is rendered again;
#   9. a summary with 60 MB appended is not parsed: warned, bounded memory;
#  10. --compare names a baseline frame's size from its PNG header;
#  11. a frames folder whose frame was removed behind a file name with a
#      newline (forging the sha256sum lines) is not up to date, nor one
#      with a hidden file;
#  12. nor an item whose quantity was edited by hand (entry_sha256); a
#      shard's part edited after it was written is not joined;
#  13. --compare against a baseline with escape sequences in its names
#      prints no control character;
#  14. --merge OUT with a folder "..shard-1-of-3" leaves it (and OUT)
#      alone, naming it, and exits 1;
#  15. --only with an old summary holding \u0000 or a lone surrogate
#      fails saying so, the folder as it was; a whole run lists all items;
#  16. u = 1e-320 (and u = 5e-324 with theta = -0, h = 1e7, g = 10000) is
#      refused at its line (exit 2), for every task with a launch speed
#      that a figure plots against distance;
#  17. the CSV's panel lines name the user's xlabel and ylabel;
#  18. -q --compare that finds a change prints the changed item's line
#      (exit 1), and nothing for an identical rerun (exit 0);
#  19. --merge OUT after the last shard has joined: exit 0, "nothing to
#      join: s is joined";
#  20. theta = 45,5 is refused at its line naming both readings; 45, 5
#      and 30,45,60 (a list written without spaces) are lists;
#  21. -o /proc/x and --check say that /proc makes no folders; a missing
#      font warns at the line that names it.
# Needs $APOGEE.
set -u
APOGEE=${APOGEE:?set APOGEE to the apogee binary}
T=$(mktemp -d /tmp/apogee-hardening-XXXXXX)
trap 'rm -rf "$T"' EXIT
pass=0 fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }
is() { local what=$1; shift; if "$@"; then ok; else bad "$what"; fi; }
cd "$T" || exit 1
small='[scene]\nwidth = 320\nheight = 240\n\n'
PYBIN=/usr/bin/python3

# 16. Speeds too small for any figure.
for task in 1 2 3 4 5 6 8 9 10; do
    printf "${small}[figure f]\ntask = $task\nu = 1e-320\n" > u$task.ini
    "$APOGEE" -q -o o16 u$task.ini 2> err.txt
    rc=$?
    is "16: task $task, u = 1e-320: exit 2 (got $rc)" [ "$rc" -eq 2 ]
    is "16: task $task: the error is at u's line: $(head -c 200 err.txt)" \
        grep -q "^u$task.ini:7: \[figure f\] u: .*too slow" err.txt
done
printf "${small}[figure f]\ntask = 2\nu = 5e-324\ntheta = -0\nh = 1e7\ng = 10000\n" > tiny.ini
"$APOGEE" -q -o o16 tiny.ini 2> err.txt
rc=$?
is "16: u = 5e-324, theta = -0, h = 1e7, g = 1e4: exit 2 (got $rc): $(head -c 200 err.txt)" \
    [ "$rc" -eq 2 ]
printf "${small}[figure f]\ntask = 2\nu = 0.5\n" > slow.ini
is "16: u = 0.5 still draws" "$APOGEE" -q -o o16 slow.ini

# 3-5. Work budgets over the whole item: refused at validation, in no time.
budget() { # WHAT FILE LINE PATTERN: exit 2 from --check, the error at LINE matching PATTERN
    local what=$1 file=$2 line=$3 pat=$4 rc
    "$APOGEE" -q --check -o o3 "$file" 2> err.txt
    rc=$?
    is "$what: --check exits 2 (got $rc)" [ "$rc" -eq 2 ]
    is "$what: the error: $(head -c 300 err.txt)" grep -q "^$file:$line: .*$pat" err.txt
}
printf "${small}[figure f]\ntask = 2\npoints = 1000000\ntheta = 10:80:1\n" > p3.ini
budget "3: 71 angles of 10^6 points" p3.ini 7 "points: the item's 71 curves take 71 million samples.*use points <= 112676"
printf "${small}[figure f]\ntask = 2\npoints = 1000000\ntheta = 10, 20, 30, 40, 50, 60, 70\ncsv = on\n" > p3c.ini
budget "3: seven angles with a CSV" p3c.ini 7 "14 million samples with the CSV's rows"
printf "${small}[figure f]\ntask = 9\ndt = 0.00001\ntheta = 10:80:1\n" > p3d.ini
budget "3: task 9's steps over a sweep" p3d.ini 7 "dt: .*use dt >= "
printf "${small}[figure f]\ntask = 8\ndt = 0.0001\ne = 0.9\ntheta = 10:80:1\n" > p3e.ini
budget "3: task 8's steps over a sweep" p3e.ini 7 "dt: the item's 71 curves .*use dt >= "
printf "${small}[figure f]\ntask = 10\ndt = 0.001\ntheta = 10:80:1\n" > p3f.ini
budget "3: task 10's three flights over a sweep" p3f.ini 7 "dt: the item's 71 curves .*use dt >= "
printf "${small}[figure f]\ntask = 11\nu = 65000:66000:200\nt_max = 150000\n" > p3g.ini
budget "3: task 11's escapes over a sweep" p3g.ini 7 "dt: the item's 6 curves take 18 million samples.*use dt >= "
printf "[animation a]\ntask = 2\ntheta = 10:80:0.1\nwidth = 100\nheight = 100\nframes = 2000\n" > p4.ini
budget "4: 701 curves over 2000 frames" p4.ini 6 "frames: 2000 frames of 701 curves.*at most 285"
printf "[figure f]\ntask = 11\nperiod = 1\n" > p5.ini
budget "5: a planet turning once a second" p5.ini 3 "period: period = 1 s turns the planet .*at most 1000 turns"
printf "${small}[figure f]\ntask = 2\ntheta = 10:80:1\n" > p3ok.ini
is "3: 71 angles of the default points still draw" "$APOGEE" -q -o o3 p3ok.ini

# 7. A refusal is estimated, not flown: task 9's drag so strong that the
# fall alone needs 10^11 steps is refused by --check in little memory
# (flying it took 300 MB).
ROOTDIR=${SOURCE_ROOT:-$(cd "$(dirname "$0")/.." && pwd)}
/usr/bin/time -f "%M" -o mem7.txt "$APOGEE" -q --check -o o7 \
    "$ROOTDIR/tests/fuzz/corpus/scene/strong_drag_budget.ini" 2> err.txt
rc=$?
is "7: strong drag refused (exit $rc): $(head -c 200 err.txt)" \
    sh -c "[ $rc -eq 2 ] && grep -q 'cd: drag is so strong.*falls at its terminal speed' err.txt"
kb=$(tail -1 mem7.txt)
is "7: without flying it ($kb kB, at most 50 MB)" [ "$kb" -lt 50000 ]

# 20. A decimal comma.
printf "${small}[figure f]\ntask = 2\ntheta = 45,5\n" > comma.ini
"$APOGEE" -q -o o20 comma.ini 2> err.txt
rc=$?
is "20: theta = 45,5: exit 2 (got $rc)" [ "$rc" -eq 2 ]
is "20: the error names the line and both readings: $(cat err.txt)" \
    grep -q "^comma.ini:7: .*theta = 45,5: .*Write 45\.5 for the number, or 45, 5" err.txt
printf "${small}[figure f]\ntask = 2\ntheta = 45, 5\n" > two.ini
is "20: theta = 45, 5 is a sweep of two" "$APOGEE" -q -o o20 two.ini
printf "${small}[figure f]\ntask = 2\ntheta = 30,45,60\n" > three.ini
is "20: theta = 30,45,60 is a sweep of three" "$APOGEE" -q -o o20 three.ini

# 18. -q --compare.
printf "${small}[figure f]\ntask = 2\n" > c.ini
"$APOGEE" -q -o base c.ini
"$APOGEE" -q -o run c.ini
out=$("$APOGEE" -q --compare base -o run c.ini 2>&1)
rc=$?
is "18: an identical rerun: exit 0 (got $rc)" [ "$rc" -eq 0 ]
is "18: and -q prints nothing: '$out'" [ -z "$out" ]
printf "${small}[figure f]\ntask = 2\nu = 12\n" > c.ini
out=$("$APOGEE" -q --compare base -o run c.ini 2>&1)
rc=$?
is "18: a change: exit 1 (got $rc)" [ "$rc" -eq 1 ]
is "18: -q prints the changed item: '$out'" grep -q "^changed .*c/f" <<< "$out"

# 19. --merge after the join.
printf "${small}[figure f]\ntask = 2\n\n[figure g]\ntask = 3\n" > s.ini
"$APOGEE" -q --shard 1/2 -o o19 s.ini
"$APOGEE" -q --shard 2/2 -o o19 s.ini
is "19: the shards joined" [ -f o19/s/summary.json ]
out=$("$APOGEE" --merge o19 2>&1)
rc=$?
is "19: --merge after the join: exit 0 (got $rc): $out" [ "$rc" -eq 0 ]
is "19: it says nothing is left to join: '$out'" grep -q "nothing to join: s is joined" <<< "$out"
mkdir empty
"$APOGEE" --merge empty 2> /dev/null
rc=$?
is "19: --merge of a folder with no scenes still fails (got $rc)" [ "$rc" -ne 0 ]

# 12. A shard's part edited after the shard wrote it is not joined.
printf "${small}[figure f]\ntask = 2\n\n[figure g]\ntask = 3\n" > j.ini
"$APOGEE" -q --shard 1/2 -o o12 j.ini
part=$(ls o12/j.shard-1-of-2/summary.shard-1-of-2.json)
$PYBIN - "$part" <<'PY'
import json, sys
p = sys.argv[1]
s = json.load(open(p))
s["items"][0]["title"] = "x" * 100000   # a member no run wrote
json.dump(s, open(p, "w"))
PY
"$APOGEE" -q --shard 2/2 -o o12 j.ini 2> err.txt
rc=$?
is "12: the join of an edited part fails (exit $rc): $(head -c 300 err.txt)" \
    sh -c "[ $rc -ne 0 ] && grep -q 'not as the shard wrote it' err.txt"
is "12: and writes no joined folder" [ ! -e o12/j/summary.json ]

# 14. A shard folder with no scene name.
mkdir -p o14/..shard-1-of-3
echo '{}' > o14/..shard-1-of-3/summary.shard-1-of-3.json
"$APOGEE" --merge o14 2> err.txt
rc=$?
is "14: --merge of ..shard-1-of-3: exit 1 (got $rc)" [ "$rc" -eq 1 ]
is "14: it names the folder and leaves it: $(cat err.txt)" \
    grep -q "\.\.shard-1-of-3 is not a shard folder of a scene" err.txt
is "14: the folder stays" [ -f o14/..shard-1-of-3/summary.shard-1-of-3.json ]
left=$(find o14 -mindepth 1 -maxdepth 1 | wc -l)
is "14: nothing else appears in OUT ($left entries)" [ "$left" -eq 1 ]

# 8 and 12. A tampered summary: an item whose files list one name 5000
# times, or whose quantity was edited, is rendered again (not "up to
# date"), and the new summary is apogee's own.
printf "${small}[figure f]\ntask = 2\n\n[figure g]\ntask = 3\n" > t.ini
"$APOGEE" -q -o o8 t.ini

$PYBIN - o8/t/summary.json <<'PY'
import json, sys
p = sys.argv[1]
s = json.load(open(p))
s["items"][0]["files"] = s["items"][0]["files"] * 5000
s["items"][1]["quantities"]["theta_low"] = 99999
json.dump(s, open(p, "w"), indent=1)
PY
"$APOGEE" -v -o o8 t.ini 2> err.txt
is "8: an item listing a file 5000 times is rendered again: $(grep 'up to date' err.txt)" \
    sh -c '! grep -q "t/f: up to date" err.txt'
is "12: an item whose quantity was edited is rendered again" sh -c '! grep -q "t/g: up to date" err.txt'
is "8, 12: the new summary lists each file once and the true quantity" $PYBIN -c '
import json, sys
s = json.load(open("o8/t/summary.json"))
f, g = s["items"]
sys.exit(not (len(f["files"]) == len(set(f["files"])) and g["quantities"]["theta_low"] != 99999))'
"$APOGEE" -v -o o8 t.ini 2> err.txt
is "12: then both are up to date" sh -c 'grep -q "t/f: up to date" err.txt && grep -q "t/g: up to date" err.txt'

# 13. A baseline's strings reach the terminal escaped.
cp -r o8 base13
$PYBIN - base13/t/summary.json <<'PY'
import json, sys
p = sys.argv[1]
s = json.load(open(p))
s["items"][0]["kind"] = "\u001b[2J\u001b]0;pwned\u0007"
s["items"][0]["name"] = "f\u001b[31m"
json.dump(s, open(p, "w"))
PY
"$APOGEE" --compare base13 -o o8 t.ini > cmp.txt 2>&1
is "13: --compare prints no control character: $(od -c cmp.txt | grep -m1 '033')" \
    sh -c "! LC_ALL=C grep -q \"\$(printf '[\\001-\\010\\013-\\037\\177]')\" cmp.txt"
is "13: the escape shows as \\x1b: $(grep -m1 missing cmp.txt)" grep -q 'x1b' cmp.txt

# 17. The CSV names the user's axis labels.
printf "${small}[figure f]\ntask = 2\ncsv = on\nxlabel = Weite s (m)\nylabel = Hoehe z (m)\n" > l.ini
"$APOGEE" -q -o o17 l.ini
is "17: the CSV's panel line has the user's labels: $(sed -n 2p o17/l/f.csv)" \
    grep -q "^# panel 0: x = Weite s (m), y = Hoehe z (m)$" o17/l/f.csv

# 21. Where a folder cannot be made, the real reason; a missing font's
# warning at its line.
"$APOGEE" -q -o /proc/apogee-x l.ini 2> err.txt
rc=$?
is "21: -o /proc/x fails (exit $rc)" [ "$rc" -ne 0 ]
is "21: and says why: $(cat err.txt)" grep -q "/proc is a proc file system, where no folder can be made" err.txt
"$APOGEE" -q --check -o /proc/apogee-x l.ini 2> err.txt
is "21: --check says so too: $(cat err.txt)" grep -q "/proc is a proc file system" err.txt
printf "[scene]\nwidth = 320\nheight = 240\nfont = NoSuchFontAtAll\n\n[figure f]\ntask = 2\n" > nf.ini
"$APOGEE" -o o21 nf.ini 2> err.txt > /dev/null
is "21: a missing font's warning names its line: $(grep -m1 font err.txt)" \
    grep -q "^nf.ini:4: \[figure f\] warning: font 'NoSuchFontAtAll' is not installed" err.txt

# 15. --only with an old summary that cannot be read: said, nothing lost.
for bad in '\u0000' '\ud800'; do
    rm -rf o15
    printf "${small}[figure f]\ntask = 2\n\n[figure g]\ntask = 3\n" > s15.ini
    "$APOGEE" -q -o o15 s15.ini
    $PYBIN - o15/s15/summary.json "$bad" <<'PY'
import sys
p, bad = sys.argv[1], sys.argv[2]
t = open(p).read().replace('"task":', '"odd": "x%sy", "task":' % bad, 1)
open(p, "w").write(t)
PY
    cp o15/s15/summary.json before.json
    "$APOGEE" -q --only f -o o15 s15.ini 2> err.txt
    rc=$?
    is "15 ($bad): --only fails (exit $rc)" [ "$rc" -eq 1 ]
    is "15 ($bad): it says the summary cannot be read: $(head -c 200 err.txt)" \
        grep -q "summary.json cannot be read.*run without --only" err.txt
    is "15 ($bad): the folder is as it was" cmp -s before.json o15/s15/summary.json
    "$APOGEE" -q -o o15 s15.ini 2> /dev/null
    is "15 ($bad): a whole run lists both items again" $PYBIN -c '
import json, sys
s = json.load(open("o15/s15/summary.json"))
sys.exit(sorted(i["name"] for i in s["items"]) != ["f", "g"])'
done

# 9. A summary with a 60 MB array appended is not parsed (bounded memory):
# the run warns that it cannot be read and renders every item again.
printf "${small}[figure f]\ntask = 2\n" > big.ini
"$APOGEE" -q -o o9 big.ini
$PYBIN - o9/big/summary.json <<'PY'
import sys
p = sys.argv[1]
t = open(p).read().rstrip()
assert t.endswith("}")
open(p, "w").write(t[:-1] + ', "zeros": [' + ",".join(["0"] * 30000000) + "]}\n")
PY
/usr/bin/time -f "%M" -o mem.txt "$APOGEE" -o o9 big.ini 2> err.txt > /dev/null
is "9: the run says the big summary cannot be read: $(grep -m1 summary err.txt)" \
    grep -q "summary.json cannot be read" err.txt
kb=$(tail -1 mem.txt)
is "9: in bounded memory ($kb kB, at most 400 MB)" [ "$kb" -lt 400000 ]

# 10. --compare reads a PNG's size from its header: a baseline frame that
# claims 8192 x 8192 (and holds nothing more) is "size ..., the
# baseline's 8192x8192", not a decoding error.
printf "${small}[animation a]\ntask = 2\nframes = 3\n" > an10.ini
"$APOGEE" -q -o o10 an10.ini
cp -r o10 base10
$PYBIN - base10/an10/a/frame_00001.png <<'PY'
import struct, sys, zlib
def chunk(t, d):
    return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d))
open(sys.argv[1], "wb").write(b"\x89PNG\r\n\x1a\n" +
    chunk(b"IHDR", struct.pack(">IIBBBBB", 8192, 8192, 8, 6, 0, 0, 0)) + chunk(b"IEND", b""))
PY
$PYBIN - base10/an10/summary.json <<'PY'
import json, sys
p = sys.argv[1]
s = json.load(open(p))
s["items"][0]["sha256"]["a"] = "0" * 64   # the folder differs: frames are compared
json.dump(s, open(p, "w"))
PY
"$APOGEE" --compare base10 -o o10 an10.ini > cmp10.txt 2>&1
is "10: a frame of another size is named by its header's size: $(grep -m1 -i size o10/compare/compare.json | head -c 200)" \
    grep -q "the baseline's 8192x8192" o10/compare/compare.json

# 11. A frames folder's hash cannot be forged by a newline in a name, and
# a hidden file in it is a change.
"$APOGEE" -q -o o11 an10.ini
$PYBIN - o11/an10/a <<'PY'
import hashlib, os, sys
d = sys.argv[1]
h2 = hashlib.sha256(open(os.path.join(d, "frame_00002.png"), "rb").read()).hexdigest()
data1 = open(os.path.join(d, "frame_00001.png"), "rb").read()
os.remove(os.path.join(d, "frame_00001.png"))
os.remove(os.path.join(d, "frame_00002.png"))
# One file whose name makes the line of frame 1 and the line of frame 2.
open(os.path.join(d, "frame_00001.png\n%s  frame_00002.png" % h2), "wb").write(data1)
PY
"$APOGEE" -v -o o11 an10.ini 2> err.txt
is "11: a frame removed behind a forged name is rendered again" sh -c '! grep -q "an10/a: up to date" err.txt'
is "11: and the folder has its frames back" [ -f o11/an10/a/frame_00002.png ]
touch o11/an10/a/.planted
"$APOGEE" -v -o o11 an10.ini 2> err.txt
is "11: a hidden file in the frames folder is a change" sh -c '! grep -q "an10/a: up to date" err.txt'

echo "hardening: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
