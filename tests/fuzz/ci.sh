#!/usr/bin/env bash
# CI checks beyond `meson test`, in fresh build folders under a temp folder
# (the repository is not modified):
#
#   tests/fuzz/ci.sh [fuzz] [sanitize]      (no argument: both, in that order)
#
# fuzz      builds the libFuzzer harnesses with clang (-Dfuzz=true) and runs
#           each for FUZZ_SECONDS (60) on a copy of its corpus, FUZZ_JOBS (2)
#           at a time; fails on any crash, timeout, leak, out-of-memory or
#           sanitizer report, and prints executions and cov/ft per harness.
# sanitize  builds everything with -Db_sanitize=address,undefined and the
#           other OpenGL context, -Dgl=egl (the quick start's build has
#           OSMesa where it exists), and runs the whole suite; fails on a
#           failing test or on any ASan, LSan or UBSan report, also one from
#           an apogee a test ran and whose stderr or exit status the test
#           does not look at. Then renders every shipped scene with both
#           contexts (that build and build/, when it exists) and fails unless
#           every file is byte-identical.
#
# Needs clang and libclang-rt-14-dev (tools/install-deps.sh). On failure the
# temp folder (logs, crash inputs in artifacts-*/) is kept and named.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
FUZZ_SECONDS=${FUZZ_SECONDS:-60}
FUZZ_JOBS=${FUZZ_JOBS:-2}
SUPP=$ROOT/tests/fuzz/lsan.supp

steps=("$@")
[ ${#steps[@]} -gt 0 ] || steps=(fuzz sanitize)
for s in "${steps[@]}"; do
    case $s in fuzz|sanitize) ;; *) echo "usage: $0 [fuzz] [sanitize]" >&2; exit 2 ;; esac
done

WORK=$(mktemp -d /tmp/apogee-ci-XXXXXX)
status=1
finish() {
    if [ $status -eq 0 ]; then rm -rf "$WORK"; else echo "ci.sh: FAILED; logs in $WORK" >&2; fi
}
trap finish EXIT
log() { printf '[ci %s] %s\n' "$(date +%T)" "$*"; }

# fuzz: harness name and its corpus folders (the first one receives new inputs).
fuzz_harnesses=(
    "fuzz_scene:$ROOT/tests/fuzz/corpus/scene:$ROOT/scenes"
    "fuzz_png:$ROOT/tests/fuzz/corpus/png"
    "fuzz_summary:$ROOT/tests/fuzz/corpus/summary"
)

run_fuzz() {
    local t0=$SECONDS b=$WORK/build-fuzz
    printf 'int LLVMFuzzerTestOneInput(const unsigned char *d, unsigned long n);\n%s\n' \
        'int LLVMFuzzerTestOneInput(const unsigned char *d, unsigned long n) { return 0; }' |
        clang -fsanitize=fuzzer,address,undefined -x c - -o "$WORK/probe" > "$WORK/probe.log" 2>&1 ||
        { cat "$WORK/probe.log"; echo "ci.sh: clang cannot link a libFuzzer program; run tools/install-deps.sh" >&2; return 1; }
    log "fuzz: building the harnesses with clang in $b"
    CC=clang meson setup "$b" "$ROOT" -Dfuzz=true -Dbuildtype=debugoptimized > "$WORK/fuzz-setup.log" 2>&1 ||
        { cat "$WORK/fuzz-setup.log"; return 1; }
    ninja -C "$b" tests/fuzz/fuzz_scene tests/fuzz/fuzz_png tests/fuzz/fuzz_summary > "$WORK/fuzz-build.log" 2>&1 ||
        { tail -n 50 "$WORK/fuzz-build.log"; return 1; }
    log "fuzz: built in $((SECONDS - t0)) s; running each harness for $FUZZ_SECONDS s, $FUZZ_JOBS at a time"
    local entry name dirs pids=() names=()
    for entry in "${fuzz_harnesses[@]}"; do
        IFS=: read -r name dirs <<< "$entry"
        local corpus=() d i=0
        for d in ${dirs//:/ }; do
            mkdir -p "$WORK/corpus-$name-$i"
            cp -r "$d"/. "$WORK/corpus-$name-$i"/
            corpus+=("$WORK/corpus-$name-$i")
            i=$((i + 1))
        done
        mkdir -p "$WORK/artifacts-$name"
        while [ "$(jobs -rp | wc -l)" -ge "$FUZZ_JOBS" ]; do wait -n || true; done
        ( cd "$WORK" || exit 1
          rc=0
          LSAN_OPTIONS=suppressions=$SUPP:print_suppressions=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
          "$b/tests/fuzz/$name" -max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=2048 \
              -print_final_stats=1 -artifact_prefix="$WORK/artifacts-$name/" "${corpus[@]}" \
              > "$WORK/$name.log" 2>&1 || rc=$?
          echo $rc > "$WORK/$name.rc" ) &
        pids+=($!)
        names+=("$name")
    done
    wait "${pids[@]}" || true
    local bad=0
    printf '%-12s %10s %8s %8s %8s %8s  %s\n' harness execs exec/s cov ft corpus result
    for name in "${names[@]}"; do
        local rc; rc=$(cat "$WORK/$name.rc" 2>/dev/null || echo 99)
        local execs eps cov ft corp result=ok
        execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$WORK/$name.log" | tail -n 1)
        eps=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$WORK/$name.log" | tail -n 1)
        local last; last=$(grep -E '^#[0-9]+' "$WORK/$name.log" | tail -n 1 || true)
        cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<< "$last")
        ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<< "$last")
        corp=$(sed -n 's/.* corp: \([0-9]*\).*/\1/p' <<< "$last")
        if [ "$rc" != 0 ] || grep -qE 'ERROR: (Address|Leak|Undefined)Sanitizer|runtime error:|==ERROR: libFuzzer' "$WORK/$name.log"; then
            result="FAILED (exit $rc)"
            bad=1
        fi
        printf '%-12s %10s %8s %8s %8s %8s  %s\n' "$name" "${execs:-?}" "${eps:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$result"
    done
    if [ $bad -ne 0 ]; then
        for name in "${names[@]}"; do
            if [ "$(cat "$WORK/$name.rc" 2>/dev/null || echo 99)" != 0 ]; then
                echo "---- $name: the end of $WORK/$name.log; crash inputs in $WORK/artifacts-$name/"
                grep -vE '^#[0-9]+|^MS: ' "$WORK/$name.log" | tail -n 60
            fi
        done
        return 1
    fi
    log "fuzz: passed in $((SECONDS - t0)) s"
}

run_sanitize() {
    local t0=$SECONDS b=$WORK/build-asan logs=$WORK/sanitizer-logs
    log "sanitize: building with -Db_sanitize=address,undefined in $b"
    # gcc's -fsanitize=undefined leaves out float-cast-overflow (a double
    # beyond INT_MAX converted to int); clang's includes it.
    meson setup "$b" "$ROOT" -Dgl=egl -Db_sanitize=address,undefined -Db_lundef=false \
        -Dc_args=-fsanitize=float-cast-overflow -Dc_link_args=-fsanitize=float-cast-overflow \
        > "$WORK/asan-setup.log" 2>&1 ||
        { cat "$WORK/asan-setup.log"; return 1; }
    ninja -C "$b" > "$WORK/asan-build.log" 2>&1 || { tail -n 50 "$WORK/asan-build.log"; return 1; }
    log "sanitize: built in $((SECONDS - t0)) s; running the suite"
    local t1=$SECONDS rc=0
    mkdir -p "$logs"
    # The test setup (tests/meson.build) sets detect_leaks, the suppressions
    # and halt_on_error; reports also go to files, so that one from a
    # subprocess whose stderr a test discards is seen too.
    ASAN_OPTIONS=log_path=$logs/asan UBSAN_OPTIONS=log_path=$logs/ubsan \
        meson test -C "$b" --print-errorlogs --num-processes 2 --timeout-multiplier 3 > "$WORK/asan-test.log" 2>&1 || rc=$?
    # Each test's result line once, then the counts.
    sed -n '/^Summary of Failures/q; /^ *[0-9]*\/[0-9]* /p' "$WORK/asan-test.log"
    sed -n '/^Ok: /,/^Timeout: /p' "$WORK/asan-test.log" | tr -s ' ' | paste -sd ' '
    local reports; reports=$( (grep -lE 'ERROR: |runtime error|^SUMMARY: ' -r "$logs" || true) | wc -l)
    if [ "$reports" -ne 0 ]; then
        echo "sanitize: sanitizer reports from $reports process(es):"
        grep -lE 'ERROR: |runtime error|^SUMMARY: ' -r "$logs" | xargs cat
    fi
    log "sanitize: the suite took $((SECONDS - t1)) s"
    if [ $rc -ne 0 ] || [ "$reports" -ne 0 ]; then
        [ $rc -eq 0 ] || sed -n '/^Summary of Failures/q; /^ *[0-9]*\/[0-9]* /!p' "$WORK/asan-test.log" | grep -v '^ninja: ' | tail -n 80 || true
        return 1
    fi
    if [ -x "$ROOT/build/apogee" ]; then
        local other
        other=$(grep -o "OpenGL context: [a-z]*" "$ROOT/build/meson-logs/meson-log.txt" 2>/dev/null |
                tail -n 1 || true)
        (cd "$ROOT" && LSAN_OPTIONS=suppressions=$SUPP:print_suppressions=0 \
            "$b/apogee" -q -o "$WORK/out-egl" scenes/*.ini &&
            build/apogee -q -o "$WORK/out-build" scenes/*.ini) > "$WORK/backends.log" 2>&1 ||
            { cat "$WORK/backends.log"; return 1; }
        if ! diff -r "$WORK/out-egl" "$WORK/out-build" > "$WORK/backends.diff"; then
            echo "sanitize: EGL and build/ (${other:-?}) differ:"; head -n 20 "$WORK/backends.diff"
            return 1
        fi
        log "sanitize: every shipped scene byte-identical from EGL and build/ (${other:-?})"
    fi
    log "sanitize: passed in $((SECONDS - t0)) s"
}

for s in "${steps[@]}"; do
    "run_$s"
done
status=0
log "all passed"
