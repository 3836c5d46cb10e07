#!/usr/bin/env bash
# An old apogee binary against the current build on the 20 static figures of
# bench/scenes/static20.ini, side by side: did a change make figures slower?
#
#   cp build/apogee /tmp/apogee-old    # before the change
#   ... change, meson compile -C build ...
#   bench/layout_speed.sh [OLD_BINARY]  # default /tmp/apogee-old
#
# The runs are interleaved (old, new, old, new, ...) so that both binaries see
# the same drift of this VM's speed: one warm-up each, then 7 timed runs each.
# Every run writes into a fresh temporary folder (removed afterwards, not
# timed) and must produce exactly 20 PNGs. Prints a Markdown table on stdout:
# best and median wall time of each binary and the ratios new/old. Progress
# goes to stderr. NEW=path picks another current binary (default build/apogee),
# RUNS=n another number of timed runs (default 7). Both binaries are copied
# into the temporary folder first and run from there.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
OLD=${1:-/tmp/apogee-old}
NEW=${NEW:-$ROOT/build/apogee}
RUNS=${RUNS:-7}
SCENE=bench/scenes/static20.ini
NPNG=20

die() { echo "layout_speed: $*" >&2; exit 1; }
[ $# -le 1 ] || die "usage: bench/layout_speed.sh [OLD_BINARY]"
[ -x "$OLD" ] || die "$OLD not found or not executable (copy build/apogee there before the change)"
[ -x "$NEW" ] || die "$NEW not found: build apogee first (meson compile -C build)"
[[ "$RUNS" =~ ^[1-9][0-9]*$ ]] || die "RUNS must be a positive integer, not '$RUNS'"

TMP=$(mktemp -d /tmp/apogee-layout.XXXXXX)
trap 'rm -rf "$TMP"' EXIT
cd "$ROOT"

# Snapshots of both binaries, so that a rebuild of build/apogee during the
# runs cannot mix two versions into one column (or fail a run mid-link).
cp "$OLD" "$TMP/apogee-old"
cp "$NEW" "$TMP/apogee-new"
for b in "$TMP/apogee-old" "$TMP/apogee-new"; do
    "$b" --check -q "$SCENE" || die "$b rejects $SCENE"
done

# run_once WHICH BIN: one timed run into a fresh folder; prints the seconds
run_once() {
    local which=$1 bin=$2 out t0 t1 n
    out=$(mktemp -d "$TMP/$which.XXXXXX")
    t0=$EPOCHREALTIME
    "$bin" -q -o "$out" "$SCENE" >"$TMP/$which.log" 2>&1 ||
        { cat "$TMP/$which.log" >&2; die "$which ($bin) failed"; }
    t1=$EPOCHREALTIME
    n=$(find "$out" -name '*.png' -type f | wc -l)
    [ "$n" -eq "$NPNG" ] || die "$which ($bin) wrote $n PNGs, not $NPNG (in $out)"
    rm -rf "$out"
    awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.4f", b - a }'
}

# best and median of the seconds in a file, one a line
best() { sort -g "$1" | head -n1; }
median() {
    sort -g "$1" | awk '{ v[NR] = $1 } END {
        if (NR % 2) printf "%.4f", v[(NR + 1) / 2]
        else printf "%.4f", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.3f", a / b; else print "n/a" }'; }

echo "layout_speed: old $OLD, new $NEW; $SCENE, 1 warm-up + $RUNS runs each, interleaved" >&2
: >"$TMP/old.txt"
: >"$TMP/new.txt"
for i in $(seq 0 "$RUNS"); do
    o=$(run_once old "$TMP/apogee-old")
    n=$(run_once new "$TMP/apogee-new")
    if [ "$i" -eq 0 ]; then
        printf '  warm-up  old %7.3f s  new %7.3f s\n' "$o" "$n" >&2
        continue
    fi
    echo "$o" >>"$TMP/old.txt"
    echo "$n" >>"$TMP/new.txt"
    printf '  run %-3d  old %7.3f s  new %7.3f s\n' "$i" "$o" "$n" >&2
done

OB=$(best "$TMP/old.txt"); OM=$(median "$TMP/old.txt")
NB=$(best "$TMP/new.txt"); NM=$(median "$TMP/new.txt")
same=""
cmp -s "$TMP/apogee-old" "$TMP/apogee-new" && same=" (the two binaries are byte-identical)"

echo "#### $NPNG static figures ($SCENE), $RUNS interleaved runs each after a warm-up$same"
echo
echo "| binary | best (s) | median (s) | per figure, best (ms) |"
echo "| --- | ---: | ---: | ---: |"
echo "| old: \`$OLD\` | $OB | $OM | $(awk -v t="$OB" -v n="$NPNG" 'BEGIN { printf "%.1f", 1000 * t / n }') |"
echo "| new: \`${NEW#"$ROOT"/}\` | $NB | $NM | $(awk -v t="$NB" -v n="$NPNG" 'BEGIN { printf "%.1f", 1000 * t / n }') |"
echo "| ratio new/old | $(ratio "$NB" "$OB") | $(ratio "$NM" "$OM") | |"
