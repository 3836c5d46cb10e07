#!/usr/bin/env bash
# Nothing of a user's is lost to apogee's own names (issue 24, points 1-2):
#  1. scene files whose names apogee reserves in OUT (.NAME.tmp-PID and
#     .NAME.old-PID, NAME.shard-K-of-N, compare, index.html) are refused
#     (exit 2, naming the file and the reserved names), with nothing
#     written;
#  2. a finished folder named like a leftover (.s.tmp-424242, mode 0755,
#     with its summary.json) survives runs of s.ini;
#  3. a user's file 12 folders deep in OUT/s is carried over by a run and
#     by a --force run, and no temporary folder stays after either;
#  4. a tree deeper than a run carries (130 folders) is refused, naming
#     it, by the run and by --check, and OUT/s and the deep file stay as
#     they were, with no temporary folder left.
# Needs $APOGEE.
set -u
APOGEE=${APOGEE:?set APOGEE to the apogee binary}
T=$(mktemp -d /tmp/apogee-reserved-XXXXXX)
trap 'rm -rf "$T"' EXIT
pass=0 fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }
is() { local what=$1; shift; if "$@"; then ok; else bad "$what"; fi; }
cd "$T" || exit 1
printf '[scene]\nwidth = 320\nheight = 240\n\n[figure a]\ntask = analytic\n' > s.ini

# 1. Reserved names.
for name in .s.tmp-424242 .s.old-77 s.shard-1-of-2 compare index.html; do
    cp s.ini "$name.ini"
    "$APOGEE" -q -o out1 "$name.ini" 2> err.txt
    rc=$?
    is "$name.ini: exit 2 (got $rc)" [ "$rc" -eq 2 ]
    is "$name.ini: the error names the file and the reserved names: $(cat err.txt)" \
        grep -q "^$name.ini:0: the name '$name' is reserved.*\.NAME\.tmp-PID.*NAME\.shard-K-of-N.*compare.*index\.html" err.txt
    is "$name.ini: nothing written" [ ! -e "out1/$name" ]
    "$APOGEE" -q --check -o out1 "$name.ini" 2> /dev/null
    rc=$?
    is "$name.ini: --check exits 2 (got $rc)" [ "$rc" -eq 2 ]
    rm -f "$name.ini"
done

# 2. A finished folder named like a leftover of s.
mkdir -p out2/.s.tmp-424242
echo '{"scene": ".s.tmp-424242.ini", "items": []}' > out2/.s.tmp-424242/summary.json
echo "a finished figure" > out2/.s.tmp-424242/a.png
chmod 0755 out2/.s.tmp-424242
"$APOGEE" -q -o out2 s.ini
is "2: a run of s.ini succeeds" [ -f out2/s/a.png ]
"$APOGEE" -q --force -o out2 s.ini
is "2: the folder .s.tmp-424242 survives two runs of s.ini" \
    grep -q "a finished figure" out2/.s.tmp-424242/a.png

# 3. A file 12 folders deep.
"$APOGEE" -q -o out3 s.ini
deep=out3/s/k1/k2/k3/k4/k5/k6/k7/k8/k9/k10/k11/k12
mkdir -p "$deep"
echo "my notes" > "$deep/notes.txt"
printf '\n[figure b]\ntask = analytic\nu = 12\n' >> s.ini # a change: a real rerun
"$APOGEE" -q -o out3 s.ini
is "3: the deep file is carried over by a run" grep -q "my notes" "$deep/notes.txt"
is "3: the run drew the new figure" [ -f out3/s/b.png ]
"$APOGEE" -q --force -o out3 s.ini
is "3: the deep file is carried over by a --force run" grep -q "my notes" "$deep/notes.txt"
left=$(find out3 -maxdepth 1 -name '.s.*' | wc -l)
is "3: no temporary folder is left ($left)" [ "$left" -eq 0 ]

# 4. A tree deeper than a run carries.
path=out3/s
for k in $(seq 1 130); do path="$path/d"; done
mkdir -p "$path"
echo "very deep" > "$path/deep.txt"
"$APOGEE" -q --force -o out3 s.ini 2> err4.txt
rc=$?
is "4: the run is refused (exit $rc)" [ "$rc" -ne 0 ]
is "4: the error names the deep folder: $(head -c 300 err4.txt)" \
    grep -q "out3/s/d/d/d.*folders more than 128 deep.*move them out" err4.txt
is "4: the deep file stays" grep -q "very deep" "$path/deep.txt"
is "4: OUT/s stays as it was" [ -f out3/s/a.png ] && is "4: and its notes" grep -q "my notes" "$deep/notes.txt"
left=$(find out3 -maxdepth 1 -name '.s.*' | wc -l)
is "4: no temporary folder is left ($left)" [ "$left" -eq 0 ]
"$APOGEE" -q --check -o out3 s.ini 2> err5.txt
rc=$?
is "4: --check refuses it too (exit $rc): $(head -c 200 err5.txt)" \
    grep -q "folders more than 128 deep" err5.txt
is "4: --check exits non-zero" [ "$rc" -ne 0 ]

echo "reserved: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
