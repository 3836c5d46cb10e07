#!/usr/bin/env bash
# The work budget, measured: every input of the fuzz corpus and every
# shipped scene either renders within 10 s and 1 GB (wall time and peak
# RSS, from /usr/bin/time) or is refused at validation (exit 2), and a
# refusal costs at most 0.1 s and 100 MB (it is estimated, not run).
#
#   bench/corpus_budget.sh [BUILD_DIR] [INPUT ...]
#
# Default inputs: tests/fuzz/corpus/scene/* and scenes/*.ini. Prints one
# line an input and a verdict; exits 1 when any input breaks the budget.
set -uo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift || true
apogee=$build/apogee
[ -x "$apogee" ] || { echo "corpus_budget: no $apogee (build first)" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "corpus_budget: needs /usr/bin/time (apt-get install time)" >&2; exit 2; }
inputs=("$@")
[ ${#inputs[@]} -gt 0 ] || inputs=(tests/fuzz/corpus/scene/* scenes/*.ini)

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
broke=0 refused=0 rendered=0 worst_s=0 worst_mb=0 worst_rs=0 worst_rmb=0
printf '%-48s %4s %8s %8s\n' input exit seconds MB
for f in "${inputs[@]}"; do
    # Each input is copied under a fixed stem, so odd file names cannot
    # clash with each other's output folders.
    cp -- "$f" "$out/input.ini"
    rm -rf "$out/o"
    /usr/bin/time -f '%e %M' -o "$out/time" timeout 60 "$apogee" -q -o "$out/o" "$out/input.ini" \
        > /dev/null 2>&1
    rc=$?
    read -r s kb < <(tail -n 1 "$out/time")
    mb=$((kb / 1024))
    verdict=""
    if [ $rc -eq 2 ]; then
        refused=$((refused + 1))
        if awk -v s="$s" 'BEGIN { exit !(s > 0.1) }' || [ "$mb" -gt 100 ]; then
            verdict="  DEAR REFUSAL"
            broke=$((broke + 1))
        fi
        awk -v s="$s" -v w="$worst_rs" 'BEGIN { exit !(s > w) }' && worst_rs=$s
        [ "$mb" -gt "$worst_rmb" ] && worst_rmb=$mb
    else
        rendered=$((rendered + 1))
        if awk -v s="$s" 'BEGIN { exit !(s >= 10) }' || [ "$mb" -ge 1024 ]; then
            verdict="  OVER BUDGET"
            broke=$((broke + 1))
        fi
        awk -v s="$s" -v w="$worst_s" 'BEGIN { exit !(s > w) }' && worst_s=$s
        [ "$mb" -gt "$worst_mb" ] && worst_mb=$mb
    fi
    name=$f; [ ${#name} -gt 48 ] && name=...${name: -45}
    printf '%-48s %4d %8s %8d%s\n' "$name" "$rc" "$s" "$mb" "$verdict"
done
echo "corpus_budget: ${#inputs[@]} inputs: $rendered rendered (slowest ${worst_s} s, largest ${worst_mb} MB), $refused refused at validation (slowest ${worst_rs} s, largest ${worst_rmb} MB), $broke over the budget of 10 s and 1 GB, or of 0.1 s and 100 MB for a refusal"
[ $broke -eq 0 ]
