#!/usr/bin/env bash
# apogee against gnuplot (pngcairo) and matplotlib (Agg), and against the
# libpng encode floor; peak memory for 300 and 3000 frames.
#
#   bench/install-deps.sh     # once, as root: gnuplot-nox, matplotlib, numpy, GNU time
#   bench/run.sh              # after the README quick start (build/apogee exists)
#
# Prints a table of wall times and ratios and writes it as Markdown to
# bench/results.md, and the headline numbers into README.md's table
# (between its bench markers). Every output goes to a temporary folder under /tmp,
# removed at the end. About 3-5 minutes on 2 cores.
#
#   (a) a 300-frame 1600x1000 bouncing-ball animation (bench/scenes/anim300.ini,
#       task 8 defaults): apogee; gnuplot, one process, `set output` per frame
#       (bench/gp/anim.gp); matplotlib Agg, one figure, artists updated and
#       savefig per frame (bench/mpl_anim.py)
#   (b) 20 static figures (bench/scenes/static20.ini): apogee, one process;
#       gnuplot, one process running one driver script that loads a script a
#       task (bench/gp/TASK.gp) per figure, as a user batching figures would;
#       matplotlib, one python process (bench/mpl_static.py)
#   (c) the encode floor: libpng alone through apogee's pngwrite_file()
#       encoding apogee's 300 frames (bench/encode_floor.c), divided by nproc
#   (d) peak RSS (GNU time -v) of apogee for 300 and 3000 frames
#   (f) a 300-frame 1600x1000 globe animation (bench/scenes/globe300.ini,
#       task 11 defaults) against (a): issue 10 asks for at least half the
#       bouncing ball's frame rate
#   (g) a 15-value overlay (bench/scenes/sweep15.ini, task 2 over theta =
#       10:80:5) against the same figure for one value (single1.ini): issue
#       11 asks for at most 3x; each is one apogee process, start-up included
#   (h) vector files: (b)'s 20 figures as PDF, SVG and EPS against PNG, in
#       apogee (--format), matplotlib (savefig .pdf/.svg) and gnuplot
#       (pdfcairo): issue 12 asks that a PDF cost at most 2x the PNG
#   (i) incremental runs: every shipped scene rendered into an empty folder,
#       then again unchanged (issue 13 asks under 10% of the first), and
#       make with apogee's --depfile on the unchanged tree
#   (j) task 1 stepped at dt = 1e-5 against dt = 0.02 (a figure and 120
#       frames each): issue 14 asks within 1.5x in time and memory
#   (k) start-up: --version, --check, one figure with Mesa's shader cache
#       cold and warm, and the floor under them: a program that only opens
#       OSMesa, makes a context and clears it (bench/osmesa_floor.c)
#
# (a), (b), (j) and (k) run in BENCH_PAIRS rounds (default 5), every tool
# once a round, back to back, and report medians: CPU time (user + system)
# as well as wall time, and the median of the rounds' ratios.
# Timing: wall clock; each measurement runs once as a warm-up, then three
# times, and the best of the three is reported. A command whose warm-up took
# longer than BENCH_LONG seconds (default 60) is reported from that one run.
# APOGEE=path picks another apogee binary (default build/apogee).
#
# See also bench/layout_speed.sh (an old apogee binary against build/apogee on
# the static batch, interleaved) and bench/mpl_column.py (tasks 2, 3, 5, 8 and 9 in
# matplotlib at 85 mm column width, to compare looks; not timed).
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
B=$ROOT/bench
BUILD=$ROOT/build
APOGEE=${APOGEE:-$BUILD/apogee}
PY=/usr/bin/python3          # Debian's python, where python3-matplotlib lives
LONG=${BENCH_LONG:-60}
NPROC=$(nproc)

die() { echo "bench: $*" >&2; exit 1; }
[ -x "$APOGEE" ] || die "$APOGEE not found: run the README quick start first"
[ -f "$BUILD/libapogee_core.a" ] || die "$BUILD/libapogee_core.a not found: build apogee first"
command -v gnuplot >/dev/null || die "gnuplot not found: run bench/install-deps.sh"
[ -x /usr/bin/time ] || die "/usr/bin/time not found: run bench/install-deps.sh"
"$PY" -c 'import matplotlib, numpy' 2>/dev/null || die "matplotlib/numpy not found for $PY: run bench/install-deps.sh"
command -v cc >/dev/null || die "cc not found"
if command -v ninja >/dev/null && [ -f "$BUILD/build.ninja" ] &&
   ninja -C "$BUILD" -n 2>/dev/null | grep -q '^\['; then
    echo "bench: warning: $BUILD is out of date with the sources (ninja -C build would rebuild)" >&2
fi

TMP=$(mktemp -d /tmp/apogee-bench.XXXXXX)
trap 'rm -rf "$TMP"' EXIT
cd "$ROOT"

S300=bench/scenes/anim300.ini
S3000=bench/scenes/anim3000.ini
S20=bench/scenes/static20.ini
SGLOBE=bench/scenes/globe300.ini
SSWEEP=bench/scenes/sweep15.ini
SONE=bench/scenes/single1.ini
"$APOGEE" --check -q "$S300" "$S3000" "$S20" "$SGLOBE" "$SSWEEP" "$SONE" ||
    die "apogee rejects the bench scenes (apogee --check $S300 $S3000 $S20 $SGLOBE $SSWEEP $SONE)"

# ---------------------------------------------------------------- helpers
# fresh DIR: an empty output folder (not timed)
fresh() { rm -rf "$1"; mkdir -p "$1"; }

# count_png DIR N WHAT: fail unless DIR holds exactly N files *.$EXT
# (EXT: png unless set for a measurement)
EXT=png
count_png() {
    local n
    n=$(find "$1" -name "*.$EXT" -type f | wc -l)
    [ "$n" -eq "$2" ] || die "$3 wrote $n .$EXT files, not $2 (in $1)"
}

# bench_cmd NAME OUTDIR NPNG CMD...: warm-up + best of 3 (or the warm-up
# alone when it took longer than LONG s); sets T[NAME] and RUNS[NAME].
declare -A T RUNS KB
bench_cmd() {
    local name=$1 out=$2 npng=$3
    shift 3
    local best="" t0 t1 dt i runs=0
    for i in 0 1 2 3; do
        fresh "$out"
        t0=$EPOCHREALTIME
        "$@" >"$TMP/$name.log" 2>&1 || { cat "$TMP/$name.log" >&2; die "$name failed: $*"; }
        t1=$EPOCHREALTIME
        count_png "$out" "$npng" "$name"
        dt=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')
        if [ "$i" -eq 0 ]; then
            printf '  %-22s warm-up %8.2f s\n' "$name" "$dt" >&2
            if awk -v d="$dt" -v l="$LONG" 'BEGIN { exit !(d > l) }'; then
                best=$dt; runs=1; break
            fi
            continue
        fi
        runs=$((runs + 1))
        printf '  %-22s run %d   %8.2f s\n' "$name" "$i" "$dt" >&2
        if [ -z "$best" ] || awk -v d="$dt" -v b="$best" 'BEGIN { exit !(d < b) }'; then best=$dt; fi
    done
    T[$name]=$best
    RUNS[$name]=$runs
}

ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.1f", a / b; else print "n/a" }'; }
ratio2() { awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.2f", a / b; else print "n/a" }'; }

# ---------------------------------------------------------------- machine
CPU=$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //')
CPU_FM=$(awk -F': ' '/^cpu family/ { f = $2 } /^model\t/ { m = $2 } END { if (f != "") printf " (family %s, model %s)", f, m }' /proc/cpuinfo)
CPU="$CPU$CPU_FM"
MEM=$(awk '/MemTotal/ { printf "%.1f GiB", $2 / 1048576 }' /proc/meminfo)
OS=$(. /etc/os-release && echo "$PRETTY_NAME")
KERNEL=$(uname -r)
GNUPLOT_V=$(gnuplot --version)
MPL_V=$("$PY" -c 'import matplotlib; print(matplotlib.__version__)')
NUMPY_V=$("$PY" -c 'import numpy; print(numpy.__version__)')
PY_V=$("$PY" -c 'import platform; print(platform.python_version())')
APOGEE_V=$("$APOGEE" -V)
LIBPNG_V=$(pkg-config --modversion libpng 2>/dev/null || echo "?")
ZLIB_V=$(pkg-config --modversion zlib 2>/dev/null || echo "?")
LOAD=$(cut -d' ' -f1-3 /proc/loadavg)
fresh "$TMP/probe"
"$APOGEE" -v -o "$TMP/probe" scenes/task2.ini >/dev/null 2>"$TMP/probe.log" ||
    die "apogee -v scenes/task2.ini failed: $(cat "$TMP/probe.log")"
MESA=$(head -n1 "$TMP/probe.log" | sed 's/^apogee: //')
CC_V=$(cc --version | head -n1)
echo "bench: $APOGEE_V on $CPU, $NPROC cores, load $LOAD; outputs in $TMP" >&2

# ---------------------------------------------------------------- paired runs
# paired NAME N 'TOOL|OUT|CMD'...: N rounds, each running every tool once,
# back to back (this kind of machine drifts in speed over minutes, so tools
# are compared within a round); OUT, CMD's output folder, is made fresh
# before each run, and a TOOL named *cold* starts with no shader cache. Records, per tool, the wall and
# CPU (user + system, children included) times of every round:
# PW[NAME.TOOL.i], PC[NAME.TOOL.i]; and the median wall and CPU time.
declare -A PW PC PMW PMC
median() { tr ' ' '\n' | grep . | sort -g | awk '{ v[NR] = $1 } END { if (NR % 2) printf "%.3f", v[(NR + 1) / 2]; else printf "%.3f", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
paired() {
    local name=$1 n=$2 i spec tool cmd out t0 t1
    shift 2
    for i in $(seq 1 "$n"); do
        for spec in "$@"; do
            IFS='|' read -r tool out cmd <<<"$spec"
            case $tool in *cold*) rm -rf "$TMP/cold_cache" ;; esac
            fresh "$out"
            t0=$EPOCHREALTIME
            /usr/bin/time -f "%U %S" -o "$TMP/cpu.txt" bash -c "$cmd" >"$TMP/$name.$tool.log" 2>&1 ||
                { cat "$TMP/$name.$tool.log" >&2; die "$name $tool failed: $cmd"; }
            t1=$EPOCHREALTIME
            PW[$name.$tool.$i]=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')
            PC[$name.$tool.$i]=$(awk '{ printf "%.3f", $1 + $2 }' "$TMP/cpu.txt")
            printf '  %-8s %-14s round %d  %8.2f s wall %8.2f s CPU\n' "$name" "$tool" "$i" \
                "${PW[$name.$tool.$i]}" "${PC[$name.$tool.$i]}" >&2
        done
    done
    for spec in "$@"; do
        tool=${spec%%|*}
        PMW[$name.$tool]=$(for i in $(seq 1 "$n"); do printf '%s ' "${PW[$name.$tool.$i]}"; done | median)
        PMC[$name.$tool]=$(for i in $(seq 1 "$n"); do printf '%s ' "${PC[$name.$tool.$i]}"; done | median)
    done
}
# pratio NAME A B W|C N: the median over rounds of B's time / A's
pratio() {
    local i arr=() key=$4
    for i in $(seq 1 "$5"); do
        if [ "$key" = W ]; then arr+=("$(ratio2 "${PW[$1.$3.$i]}" "${PW[$1.$2.$i]}")")
        else arr+=("$(ratio2 "${PC[$1.$3.$i]}" "${PC[$1.$2.$i]}")"); fi
    done
    printf '%s ' "${arr[@]}" | median | awk '{ printf "%.1f", $1 }'
}
NPAIR=${BENCH_PAIRS:-5}
# The share of the cores a paired measurement kept busy: CPU / wall / nproc.
busy() { awk -v c="${PMC[$1]}" -v w="${PMW[$1]}" -v n="$NPROC" 'BEGIN { printf "%.0f%%", 100 * c / w / n }'; }

# ---------------------------------------------------------------- (a) animation
echo "bench: (a) 300-frame animation, $NPAIR paired rounds" >&2
GP_ANIM_ARGS=$("$PY" "$B/gp_driver.py" anim "$S300" "$TMP/gp_anim")
printf '%s\n' "$GP_ANIM_ARGS" >"$TMP/gp_anim_args"
paired anim "$NPAIR" "apogee|$TMP/apo_anim|$APOGEE -q -o $TMP/apo_anim $S300" \
    "gnuplot|$TMP/gp_anim|gnuplot -e \"\$(cat $TMP/gp_anim_args)\" $B/gp/anim.gp" \
    "mpl|$TMP/mpl_anim|$PY $B/mpl_anim.py $S300 $TMP/mpl_anim"
count_png "$TMP/apo_anim" 300 apogee
count_png "$TMP/gp_anim" 300 gnuplot
count_png "$TMP/mpl_anim" 300 matplotlib
T[apogee_anim]=${PMW[anim.apogee]}; RUNS[apogee_anim]=-$NPAIR
# one more apogee run with -v, kept: its timings, and the frames for (c)
fresh "$TMP/frames"
"$APOGEE" -v -o "$TMP/frames" "$S300" >/dev/null 2>"$TMP/apogee_v.log"
count_png "$TMP/frames/anim300/bounce" 300 "apogee -v"
APOGEE_VLINE=$(tr '\r' '\n' <"$TMP/apogee_v.log" | grep -m1 'frames in' || true)
APOGEE_ELINE=$(tr '\r' '\n' <"$TMP/apogee_v.log" | grep -m1 'frames encoded in' || true)
ENC_MS=$(sed -n 's/.*encoded in \([0-9.]*\) ms.*/\1/p' <<<"$APOGEE_ELINE")

# ---------------------------------------------------------------- (b) static
echo "bench: (b) 20 static figures, $NPAIR paired rounds" >&2
"$PY" "$B/gp_driver.py" static "$S20" "$TMP/gp_static" >"$TMP/static20.gp"
# warm: Mesa's shader cache as apogee points it (run once first so it is
# filled); cold: an empty cache folder every round.
"$APOGEE" -q -o "$TMP/apo_static" "$S20" >/dev/null 2>&1 || die "apogee $S20 failed"
paired static "$NPAIR" "apogee|$TMP/apo_static|$APOGEE -q -o $TMP/apo_static $S20" \
    "apogee_cold|$TMP/apo_cold|MESA_SHADER_CACHE_DIR=$TMP/cold_cache $APOGEE -q -o $TMP/apo_cold $S20" \
    "gnuplot|$TMP/gp_static|gnuplot $TMP/static20.gp" \
    "mpl|$TMP/mpl_static|$PY $B/mpl_static.py $S20 $TMP/mpl_static"
count_png "$TMP/apo_static" 20 apogee
count_png "$TMP/gp_static" 20 gnuplot
count_png "$TMP/mpl_static" 20 matplotlib
T[apogee_static]=${PMW[static.apogee]}; RUNS[apogee_static]=-$NPAIR
T[gnuplot_static]=${PMW[static.gnuplot]}; RUNS[gnuplot_static]=-$NPAIR
T[mpl_static]=${PMW[static.mpl]}; RUNS[mpl_static]=-$NPAIR

# ---------------------------------------------------------------- (c) encode floor
echo "bench: (c) encode floor" >&2
# The level: apogee's default for frames, SCENE_PNG_LEVEL_FRAMES in
# src/scene/scene.h, read by encode_floor.c at compile time; a png_level key
# in the bench scene overrides it, as it does in apogee.
LEVEL_DEF=()
SCENE_LEVEL=$(sed -n 's/^[[:space:]]*png_level[[:space:]]*=[[:space:]]*\([0-9]\+\).*/\1/p' "$S300" | tail -n1)
[ -n "$SCENE_LEVEL" ] && LEVEL_DEF=(-DBENCH_PNG_LEVEL="$SCENE_LEVEL")
cc -O2 -std=c11 -Wall -Wextra -I"$ROOT/src" -I"$BUILD" ${LEVEL_DEF[@]+"${LEVEL_DEF[@]}"} \
    "$B/encode_floor.c" "$BUILD/libapogee_core.a" -lpng -lm -lpthread -o "$TMP/encode_floor"
fresh "$TMP/floor_out"
"$TMP/encode_floor" "$TMP/frames/anim300/bounce" "$TMP/floor_out" 1 >/dev/null   # warm-up
# This kind of machine (a VM) drifts in speed by up to 50% over minutes, so
# the floor is measured in pairs with apogee, back to back, three times:
# the ratio compares the best of each from the same few seconds.
A_PAIR=""
ENC_BEST=""
for i in 1 2 3; do
    fresh "$TMP/apo_pair"
    t0=$EPOCHREALTIME
    "$APOGEE" -q -o "$TMP/apo_pair" "$S300" || die "apogee (paired run) failed"
    t1=$EPOCHREALTIME
    dt=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')
    "$TMP/encode_floor" "$TMP/frames/anim300/bounce" "$TMP/floor_out" 1 >"$TMP/floor_$i.txt"
    e=$(sed -n 's/^encode_s=//p' "$TMP/floor_$i.txt")
    printf '  %-22s pair %d  %8.2f s apogee, %8.2f s encode (one thread)\n' floor "$i" "$dt" "$e" >&2
    if [ -z "$A_PAIR" ] || awk -v d="$dt" -v b="$A_PAIR" 'BEGIN { exit !(d < b) }'; then A_PAIR=$dt; fi
    if [ -z "$ENC_BEST" ] || awk -v d="$e" -v b="$ENC_BEST" 'BEGIN { exit !(d < b) }'; then
        ENC_BEST=$e
        cp "$TMP/floor_$i.txt" "$TMP/floor.txt"
    fi
done
floor_get() { sed -n "s/^$1=//p" "$TMP/floor.txt"; }
ENC_S=$(floor_get encode_s)
ENC_RGBA_S=$(floor_get encode_rgba_s)
ENC_LEVEL=$(floor_get level)
ENC_IDENT=$(floor_get identical)
ENC_BYTES=$(floor_get bytes)
ENC_APO_BYTES=$(floor_get apogee_bytes)
FLOOR=$(awk -v e="$ENC_S" -v n="$NPROC" 'BEGIN { printf "%.3f", e / n }')

# ---------------------------------------------------------------- (d) memory
echo "bench: (d) peak memory" >&2
rss_run() {   # rss_run SCENE OUT -> "maxrss_kB wall_s"
    fresh "$2"
    /usr/bin/time -v "$APOGEE" -q -o "$2" "$1" >/dev/null 2>"$TMP/rss.log" ||
        { cat "$TMP/rss.log" >&2; die "apogee $1 failed"; }
    local kb wall
    kb=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$TMP/rss.log")
    wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$TMP/rss.log" |
           awk -F: '{ s = 0; for (i = 1; i <= NF; i++) s = s * 60 + $i; printf "%.2f", s }')
    echo "$kb $wall"
}
# Peak RSS drifts by about 10 MiB from run to run (where glibc's and
# llvmpipe's heaps settle): three runs each, interleaved, and the medians.
r300=() w300=() r3000=() w3000=()
for i in 1 2 3; do
    read -r kb w < <(rss_run "$S300" "$TMP/rss300")
    count_png "$TMP/rss300" 300 "apogee (300 frames)"
    r300+=("$kb"); w300+=("$w")
    read -r kb w < <(rss_run "$S3000" "$TMP/rss3000")
    count_png "$TMP/rss3000" 3000 "apogee (3000 frames)"
    r3000+=("$kb"); w3000+=("$w")
    printf '  rss      round %d  300 frames %s kB, 3000 frames %s kB\n' "$i" "${r300[-1]}" \
        "${r3000[-1]}" >&2
done
rm -rf "$TMP/rss300" "$TMP/rss3000"
RSS300=$(printf '%s ' "${r300[@]}" | median); W300=$(printf '%s ' "${w300[@]}" | median)
RSS3000=$(printf '%s ' "${r3000[@]}" | median); W3000=$(printf '%s ' "${w3000[@]}" | median)
mib() { awk -v k="$1" 'BEGIN { printf "%.1f", k / 1024 }'; }

# ---------------------------------------------------------------- (f) globe
echo "bench: (f) 300-frame globe animation" >&2
bench_cmd apogee_globe "$TMP/apo_globe" 300 "$APOGEE" -q -o "$TMP/apo_globe" "$SGLOBE"

# ---------------------------------------------------------------- (g) sweep
echo "bench: (g) a 15-value overlay against one value" >&2
bench_cmd apogee_one "$TMP/apo_one" 1 "$APOGEE" -q -o "$TMP/apo_one" "$SONE"
bench_cmd apogee_sweep "$TMP/apo_sweep" 1 "$APOGEE" -q -o "$TMP/apo_sweep" "$SSWEEP"

# ---------------------------------------------------------------- (h) vector
echo "bench: (h) 20 static figures as PDF, SVG, EPS" >&2
for f in pdf svg eps; do
    EXT=$f bench_cmd "apogee_$f" "$TMP/apo_$f" 20 "$APOGEE" -q --format "$f" -o "$TMP/apo_$f" "$S20"
done
for f in pdf svg; do
    EXT=$f bench_cmd "mpl_$f" "$TMP/mpl_$f" 20 "$PY" "$B/mpl_static.py" "$S20" "$TMP/mpl_$f" "$f"
done
"$PY" "$B/gp_driver.py" static "$S20" "$TMP/gp_pdf" pdf >"$TMP/static20pdf.gp"
EXT=pdf bench_cmd gnuplot_pdf "$TMP/gp_pdf" 20 gnuplot "$TMP/static20pdf.gp"
# ---------------------------------------------------------------- (i) incremental
echo "bench: (i) incremental runs of every shipped scene" >&2
best_of() { # best_of NAME SETUP CMD...: best wall time of 3 after SETUP, into T[NAME]
    local name=$1 setup=$2 best="" t0 t1 dt
    shift 2
    for i in 1 2 3; do
        eval "$setup"
        t0=$EPOCHREALTIME
        "$@" >"$TMP/$name.log" 2>&1 || { cat "$TMP/$name.log" >&2; die "$name failed: $*"; }
        t1=$EPOCHREALTIME
        dt=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')
        printf '  %-22s run %d   %8.2f s\n' "$name" "$i" "$dt" >&2
        if [ -z "$best" ] || awk -v d="$dt" -v b="$best" 'BEGIN { exit !(d < b) }'; then best=$dt; fi
    done
    T[$name]=$best
    RUNS[$name]=3
}
SHIPPED=(scenes/*.ini)
best_of incr_first 'fresh "$TMP/incr"' "$APOGEE" -q -o "$TMP/incr" "${SHIPPED[@]}"
best_of incr_second ':' "$APOGEE" -q -o "$TMP/incr" "${SHIPPED[@]}"
printf 'all: %s/incr\n%s/incr: %s\n\t%s -q -o %s/incr --depfile %s/incr.d %s\n-include %s/incr.d\n' \
    "$TMP" "$TMP" "${SHIPPED[*]}" "$APOGEE" "$TMP" "$TMP" "${SHIPPED[*]}" "$TMP" >"$TMP/incr.mk"
make -s -f "$TMP/incr.mk" >/dev/null 2>&1 || die "make with --depfile failed"
best_of incr_make ':' make -s -f "$TMP/incr.mk"

# ---------------------------------------------------------------- (j) task 1's steps
echo "bench: (j) task 1 at dt = 1e-5 against dt = 0.02" >&2
STEP_C=bench/scenes/task1_coarse.ini; STEP_F=bench/scenes/task1_fine.ini
paired steps "$NPAIR" "coarse|$TMP/t1c|$APOGEE -q -o $TMP/t1c $STEP_C" \
    "fine|$TMP/t1f|$APOGEE -q -o $TMP/t1f $STEP_F"
read -r RSS_C _ < <(rss_run "$STEP_C" "$TMP/t1c")
read -r RSS_F _ < <(rss_run "$STEP_F" "$TMP/t1f")

# ---------------------------------------------------------------- (k) start-up
echo "bench: (k) start-up" >&2
cc -O2 "$B/osmesa_floor.c" -ldl -o "$TMP/osmesa_floor" || die "cannot build bench/osmesa_floor.c"
"$TMP/osmesa_floor" >/dev/null || die "bench/osmesa_floor.c found no OSMesa"
paired start "$NPAIR" "version|$TMP/ver|$APOGEE --version" \
    "osmesa|$TMP/osm|$TMP/osmesa_floor" \
    "check|$TMP/chk|$APOGEE --check -q $SONE" \
    "one_cold|$TMP/one_cold|MESA_SHADER_CACHE_DIR=$TMP/cold_cache $APOGEE -q -o $TMP/one_cold $SONE" \
    "one_warm|$TMP/one_warm|$APOGEE -q -o $TMP/one_warm $SONE"
/usr/bin/time -v "$APOGEE" --version >/dev/null 2>"$TMP/ver.log"
RSS_VER=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$TMP/ver.log")

size_of() { du -sk --apparent-size "$1" | cut -f1; }
# Sizes of one run's files (the last run of each measurement is left in place).
for d in apo_static apo_pdf apo_svg apo_eps mpl_static mpl_pdf mpl_svg gp_static gp_pdf; do
    KB[$d]=$(find "$TMP/$d" -type f \( -name '*.png' -o -name '*.pdf' -o -name '*.svg' -o -name '*.eps' \) -printf '%s\n' | awk '{ s += $1 } END { printf "%.0f", s / 1024 }')
done

# ---------------------------------------------------------------- the table
runs_of() {
    local r=${RUNS[$1]}
    if [ "$r" -lt 0 ]; then echo "median of $((-r)) paired"; elif [ "$r" -eq 1 ]; then echo "1 run"; else echo "best of $r"; fi
}
A=${T[apogee_anim]}
AS=${T[apogee_static]}; GS=${T[gnuplot_static]}; MS=${T[mpl_static]}
DATE=$(date -u '+%Y-%m-%d %H:%M UTC')
FPS_A=$(awk -v t="$A" 'BEGIN { printf "%.0f", 300 / t }')

{
echo "# apogee benchmark"
echo
echo "Run by \`bench/run.sh\` on $DATE. Wall times; (a), (b), (j), (k): medians of $NPAIR paired rounds; elsewhere warm-up then best of 3 unless marked."
echo
echo "## (a) 300-frame 1600x1000 bouncing-ball animation (task 8 defaults)"
echo
echo "$NPAIR rounds, each running the three tools back to back; medians of the rounds, and the median of each round's ratio."
echo
echo "| tool | wall (s) | CPU (s) | frames/s | wall vs apogee | CPU vs apogee |"
echo "| --- | ---: | ---: | ---: | ---: | ---: |"
echo "| apogee | ${PMW[anim.apogee]} | ${PMC[anim.apogee]} | $(awk -v t="${PMW[anim.apogee]}" 'BEGIN { printf "%.0f", 300 / t }') | 1.0 | 1.0 |"
echo "| gnuplot pngcairo, one process | ${PMW[anim.gnuplot]} | ${PMC[anim.gnuplot]} | $(awk -v t="${PMW[anim.gnuplot]}" 'BEGIN { printf "%.0f", 300 / t }') | $(pratio anim apogee gnuplot W "$NPAIR") | $(pratio anim apogee gnuplot C "$NPAIR") |"
echo "| matplotlib Agg, one figure, savefig per frame | ${PMW[anim.mpl]} | ${PMC[anim.mpl]} | $(awk -v t="${PMW[anim.mpl]}" 'BEGIN { printf "%.1f", 300 / t }') | $(pratio anim apogee mpl W "$NPAIR") | $(pratio anim apogee mpl C "$NPAIR") |"
echo
echo "Encoding inside apogee (\`-v\`): ${ENC_MS:-n/a} ms of CPU a frame. apogee's cores busy: $(busy anim.apogee) of $NPROC (CPU time / wall time / cores)."
echo
echo "## (b) 20 static 1600x1000 figures (bench/scenes/static20.ini)"
echo
echo "$NPAIR rounds as in (a). Warm: Mesa's shader cache in apogee's folder, filled; cold: an empty one each round."
echo
echo "| tool | wall (s) | CPU (s) | per figure (ms) | wall vs apogee | CPU vs apogee |"
echo "| --- | ---: | ---: | ---: | ---: | ---: |"
for row in "apogee, one process, cache warm:apogee" "apogee, one process, cache cold:apogee_cold" \
           "gnuplot, one process, one driver script:gnuplot" "matplotlib, one python process:mpl"; do
    IFS=: read -r label key <<<"$row"
    echo "| $label | ${PMW[static.$key]} | ${PMC[static.$key]} | $(awk -v t="${PMW[static.$key]}" 'BEGIN { printf "%.0f", t * 50 }') | $(pratio static apogee "$key" W "$NPAIR") | $(pratio static apogee "$key" C "$NPAIR") |"
done
echo
echo "## (c) encode floor: libpng alone on apogee's 300 frames"
echo
echo "| measurement | value |"
echo "| --- | ---: |"
echo "| pngwrite_file, RGB rows, one thread, best of 3 paired runs (s) | $ENC_S |"
echo "| pngwrite_file, RGBA bottom-up rows as apogee passes them, one thread (s) | $ENC_RGBA_S |"
echo "| encode floor = RGB time / nproc ($NPROC) (s) | $FLOOR |"
echo "| apogee, measured in the same pairs (s) | $A_PAIR |"
echo "| apogee / floor (paired) | $(ratio2 "$A_PAIR" "$FLOOR") |"
echo "| zlib level (SCENE_PNG_LEVEL_FRAMES${SCENE_LEVEL:+, png_level in the scene}) | $ENC_LEVEL |"
echo "| total PNG bytes, 300 frames, libpng (apogee's encoder before issue 14) | $(awk -v b="$ENC_BYTES" 'BEGIN { printf "%.1f MB (%.0f KB a frame)", b / 1e6, b / 300e3 }') |"
echo "| total PNG bytes, 300 frames, apogee (reused bands) | $(awk -v b="$ENC_APO_BYTES" 'BEGIN { printf "%.1f MB (%.0f KB a frame)", b / 1e6, b / 300e3 }') |"
echo "| apogee's bytes / libpng's | $(awk -v a="$ENC_APO_BYTES" -v b="$ENC_BYTES" 'BEGIN { printf "%.3f", a / b }') |"
echo
echo "## (d) apogee peak memory (GNU time -v, max RSS)"
echo
echo "| frames | max RSS (MiB, median of 3) | wall time (s, median of 3) |"
echo "| ---: | ---: | ---: |"
echo "| 300 | $(mib "$RSS300") | $W300 |"
echo "| 3000 | $(mib "$RSS3000") | $W3000 |"
echo "| ratio 3000/300 | $(ratio2 "$RSS3000" "$RSS300") | $(ratio2 "$W3000" "$W300") |"
echo
GL=${T[apogee_globe]}
echo "## (f) 300-frame 1600x1000 globe animation (task 11 defaults) against (a)"
echo
echo "| animation | wall time (s) | frames/s | frame rate / (a)'s |"
echo "| --- | ---: | ---: | ---: |"
echo "| (a) bouncing ball ($(runs_of apogee_anim)) | $A | $FPS_A | 1.00 |"
echo "| globe, task 11 ($(runs_of apogee_globe)) | $GL | $(awk -v t="$GL" 'BEGIN { printf "%.0f", 300 / t }') | $(ratio2 "$A" "$GL") |"
echo
ON=${T[apogee_one]}; SW=${T[apogee_sweep]}
echo "## (g) a 15-value overlay (task 2, theta = 10:80:5) against one value, 1600x1000"
echo
echo "| figure | wall time (s) | vs one value |"
echo "| --- | ---: | ---: |"
echo "| one value, theta = 45 ($(runs_of apogee_one)) | $ON | 1.00 |"
echo "| 15 values, overlay with colour bar ($(runs_of apogee_sweep)) | $SW | $(ratio2 "$SW" "$ON") |"
echo
echo "## (h) the 20 figures of (b) as vector files"
echo
echo "| tool and format | wall time (s) | per figure (ms) | vs its PNG | files (KiB) |"
echo "| --- | ---: | ---: | ---: | ---: |"
for row in "apogee PNG:apogee_static:apogee_static:apo_static" "apogee PDF:apogee_pdf:apogee_static:apo_pdf" \
           "apogee SVG:apogee_svg:apogee_static:apo_svg" "apogee EPS:apogee_eps:apogee_static:apo_eps" \
           "matplotlib PNG (Agg):mpl_static:mpl_static:mpl_static" "matplotlib PDF:mpl_pdf:mpl_static:mpl_pdf" \
           "matplotlib SVG:mpl_svg:mpl_static:mpl_svg" \
           "gnuplot PNG (pngcairo):gnuplot_static:gnuplot_static:gp_static" "gnuplot PDF (pdfcairo):gnuplot_pdf:gnuplot_static:gp_pdf"; do
    IFS=: read -r label key base dir <<<"$row"
    echo "| $label ($(runs_of "$key")) | ${T[$key]} | $(awk -v t="${T[$key]}" 'BEGIN { printf "%.0f", t * 50 }') | $(ratio2 "${T[$key]}" "${T[$base]}") | ${KB[$dir]} |"
done
echo
IF=${T[incr_first]}; IS=${T[incr_second]}; IM=${T[incr_make]}
echo "## (i) incremental runs: every shipped scene (${#SHIPPED[@]} files), first run and unchanged rerun"
echo
echo "| run | wall time (s) | vs the first |"
echo "| --- | ---: | ---: |"
echo "| apogee, into an empty folder (best of 3) | $IF | 1.00 |"
echo "| apogee again, nothing changed: every item up to date (best of 3) | $IS | $(ratio2 "$IS" "$IF") |"
echo "| make with apogee's --depfile, nothing changed (best of 3) | $IM | $(ratio2 "$IM" "$IF") |"
echo
echo "## (j) task 1 at dt = 1e-5 (301,831 steps) against dt = 0.02: a figure and 120 frames"
echo
echo "| dt | wall (s, median of $NPAIR) | CPU (s) | max RSS (MiB) |"
echo "| ---: | ---: | ---: | ---: |"
echo "| 0.02 | ${PMW[steps.coarse]} | ${PMC[steps.coarse]} | $(mib "$RSS_C") |"
echo "| 1e-5 | ${PMW[steps.fine]} | ${PMC[steps.fine]} | $(mib "$RSS_F") |"
echo "| ratio | $(pratio steps coarse fine W "$NPAIR") | $(pratio steps coarse fine C "$NPAIR") | $(ratio2 "$RSS_F" "$RSS_C") |"
echo
echo "## (k) start-up: what a run costs before it draws"
echo
echo "| run | wall (s, median of $NPAIR) | CPU (s) |"
echo "| --- | ---: | ---: |"
echo "| apogee --version (max RSS $(mib "$RSS_VER") MiB: no libLLVM) | ${PMW[start.version]} | ${PMC[start.version]} |"
echo "| apogee --check, one figure | ${PMW[start.check]} | ${PMC[start.check]} |"
echo "| one figure, shader cache cold | ${PMW[start.one_cold]} | ${PMC[start.one_cold]} |"
echo "| one figure, shader cache warm | ${PMW[start.one_warm]} | ${PMC[start.one_warm]} |"
echo "| the OSMesa floor (bench/osmesa_floor.c: open libOSMesa, a 1600x1000 context, one clear) | ${PMW[start.osmesa]} | ${PMC[start.osmesa]} |"
echo
echo "## Machine"
echo
echo "| what | value |"
echo "| --- | --- |"
echo "| CPU | $CPU |"
echo "| cores (nproc) | $NPROC |"
echo "| memory | $MEM |"
echo "| OS | $OS, Linux $KERNEL |"
echo "| load average at start, at the end | $LOAD; $(cut -d' ' -f1-3 /proc/loadavg) |"
echo "| apogee | $APOGEE_V |"
echo "| Mesa (apogee -v) | $MESA |"
echo "| gnuplot | $GNUPLOT_V |"
echo "| matplotlib | $MPL_V (numpy $NUMPY_V, Python $PY_V) |"
echo "| libpng, zlib | $LIBPNG_V, $ZLIB_V |"
echo "| compiler (encode_floor) | $CC_V |"
echo
echo "apogee -v on the 300 frames: \`${APOGEE_VLINE:-n/a}\`; \`${APOGEE_ELINE:-n/a}\`"
true
} >"$TMP/results.md"

cp "$TMP/results.md" "$B/results.md"

# The README's table: the headline numbers, between its bench markers.
{
echo "<!-- bench:begin (written by bench/run.sh: do not edit) -->"
echo "| work (1600x1000) | apogee | gnuplot pngcairo | matplotlib Agg |"
echo "| --- | ---: | ---: | ---: |"
echo "| 300 frames, task 8 | ${PMW[anim.apogee]} s | ${PMW[anim.gnuplot]} s ($(pratio anim apogee gnuplot W "$NPAIR")x) | ${PMW[anim.mpl]} s ($(pratio anim apogee mpl W "$NPAIR")x) |"
echo "| 20 figures, shader cache warm | ${PMW[static.apogee]} s | ${PMW[static.gnuplot]} s ($(pratio static apogee gnuplot W "$NPAIR")x) | ${PMW[static.mpl]} s ($(pratio static apogee mpl W "$NPAIR")x) |"
echo "| 20 figures, shader cache cold | ${PMW[static.apogee_cold]} s | ($(pratio static apogee_cold gnuplot W "$NPAIR")x) | ($(pratio static apogee_cold mpl W "$NPAIR")x) |"
echo "| one figure, a fresh process, warm / cold | ${PMW[start.one_warm]} / ${PMW[start.one_cold]} s | | |"
echo "| (OSMesa alone: open it, a context, one clear) | ${PMW[start.osmesa]} s | | |"
echo "| 300 frames of the globe, task 11 | ${T[apogee_globe]} s | | |"
echo
echo "Wall times, medians of $NPAIR paired rounds (the globe: best of 3); in brackets, the other tool's time over apogee's. Peak memory: $(mib "$RSS300") MiB for 300 frames, $(mib "$RSS3000") MiB for 3000. $DATE, on $CPU, $NPROC cores, $MEM; $MESA."
echo "<!-- bench:end -->"
} >"$TMP/readme_table.md"
if grep -q '^<!-- bench:begin' "$ROOT/README.md" && grep -q '^<!-- bench:end' "$ROOT/README.md"; then
    awk -v table="$TMP/readme_table.md" '
        /^<!-- bench:begin/ { while ((getline l < table) > 0) print l; skip = 1; next }
        /^<!-- bench:end/ { skip = 0; next }
        !skip { print }
    ' "$ROOT/README.md" >"$TMP/README.md" && cp "$TMP/README.md" "$ROOT/README.md"
    echo "bench: the table in README.md rewritten" >&2
fi
# The same tables on the terminal, each aligned, without the Markdown rules.
awk '
function isnum(c) { return c ~ /^-?[0-9][0-9.]*$/ || c == "n/a" }
function flush(   i, j, line, right) {
    for (j = 1; j <= maxc; j++) {
        numcol[j] = nr > 1
        for (i = 2; i <= nr; i++) if (!isnum(cell[i, j])) numcol[j] = 0
    }
    for (i = 1; i <= nr; i++) {
        line = ""
        for (j = 1; j <= nc[i]; j++)
            line = line sprintf(numcol[j] ? "  %*s" : "  %-*s", w[j], cell[i, j])
        sub(/ +$/, "", line)
        print line
    }
    nr = 0; maxc = 0; delete w; delete numcol
}
/^\| *---/ { next }
/^\|/ {
    n = split($0, f, "|"); nr++; nc[nr] = 0
    for (j = 2; j < n; j++) {
        c = f[j]; gsub(/^ +| +$/, "", c); gsub(/`/, "", c)
        cell[nr, j - 1] = c; nc[nr] = j - 1
        if (length(c) > w[j - 1]) w[j - 1] = length(c)
    }
    if (nc[nr] > maxc) maxc = nc[nr]
    next
}
{ if (nr) flush(); gsub(/^#+ /, ""); gsub(/`/, ""); print }
END { if (nr) flush() }
' "$TMP/results.md"
echo
echo "bench: written to bench/results.md" >&2
