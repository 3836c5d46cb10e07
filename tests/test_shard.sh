#!/usr/bin/env bash
# Sharded runs (issue 13, part 5): --shard K/N renders a deterministic 1/N
# of the work (whole figures; an animation's frames in contiguous ranges),
# each shard into OUT/SCENE.shard-K-of-N/ with summary.shard-K-of-N.json,
# and the last shard to finish (or --merge OUT) joins them into the folder
# an unsharded run writes, byte for byte: every file and summary.json. Run
# as users run them: one after another, 4 at once under GNU parallel, as a
# Slurm job array would (SLURM_ARRAY_TASK_ID), and on "machines" of their
# own whose folders are copied together and joined with --merge.
set -u
APOGEE=${APOGEE:?}
ROOT=${SOURCE_ROOT:?}
T=$(mktemp -d /tmp/apogee-shard-XXXXXX)
trap 'rm -rf "$T"' EXIT
fail=0
ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fail=1; }
cd "$T" || exit 1

cp "$ROOT"/scenes/*.ini .
# Under the sanitizers (CI's second pass, several times slower) the
# shipped scenes are cut to three; the normal pass runs them all.
if [ -n "${ASAN_OPTIONS:-}" ]; then
    rm -f $(ls "$ROOT"/scenes/*.ini | xargs -n1 basename | grep -vx 'task2.ini\|task8.ini\|sweeps.ini')
fi
cat >long.ini <<'INI'
; a 1000-frame animation, to be spread over every shard
[animation flight]
task = analytic
dpi = 72
width = 96
height = 72
frames = 1000
[figure still]
task = analytic
dpi = 72
width = 96
height = 72
INI
scenes=(*.ini)
# The unsharded run: the shipped scenes' from tests/render_shipped.sh when
# meson gives it (SHIPPED_OUT: the same apogee on the same scenes, and a
# scene's files do not depend on the path it is given by, test_stable.sh),
# linked in scene by scene, and long.ini's here.
if [ -n "${SHIPPED_OUT:-}" ] && [ -d "$SHIPPED_OUT" ]; then
    mkdir ref
    for s in "${scenes[@]}"; do
        [ "$s" = long.ini ] && continue
        if [ -d "$SHIPPED_OUT/${s%.ini}" ]; then ln -s "$SHIPPED_OUT/${s%.ini}" "ref/${s%.ini}"
        else bad "$SHIPPED_OUT has no ${s%.ini}"; fi
    done
    "$APOGEE" -q -o ref long.ini || bad "the unsharded run of long.ini failed"
else
    "$APOGEE" -q -o ref "${scenes[@]}" || bad "the unsharded run failed"
fi

same() { # same REF OUT WHAT
    if diff -r "$1" "$2" >"$T/diff.txt" 2>&1; then ok "$3: byte-identical to the unsharded run"
    else bad "$3 differs: $(head -5 "$T/diff.txt" | tr '\n' ' ')"; fi
}

# The concurrent and multi-machine cases, and N = 1, 2 and 3, on three
# scenes of them; N = 7 on them all.
few=(long.ini task2.ini sweeps.ini)
"$APOGEE" -q -o reff "${few[@]}" || bad "the unsharded run of ${few[*]} failed"

# The 7 shards run with one encoder thread, the unsharded runs with two:
# that the thread count changes no byte is checked here too, on every
# shipped scene. And the 7 shards draw every frame whole
# (APOGEE_WHOLE_FRAMES=1), the unsharded run only where frames changed
# (src/pipeline_frames.c): that this changes no byte either.
for n in 1 2 3 7; do
    whole=()
    if [ "$n" = 7 ]; then set -- ref -j1 "${scenes[@]}"; whole=(env APOGEE_WHOLE_FRAMES=1)
    else set -- reff -j2 "${few[@]}"; fi
    base=$1 jobs=$2; shift 2
    for ((k = 1; k <= n; k++)); do
        "${whole[@]}" "$APOGEE" -q $jobs -o "s$n" --shard "$k/$n" "$@" || bad "--shard $k/$n failed"
        if [ "$k" -lt "$n" ] && [ "$n" -gt 1 ]; then
            [ -f "s$n/long.shard-$k-of-$n/summary.shard-$k-of-$n.json" ] ||
                bad "--shard $k/$n wrote no s$n/long.shard-$k-of-$n/summary.shard-$k-of-$n.json"
        fi
    done
    same "$base" "s$n" "--shard K/$n $jobs over $# scenes, one after another"
    left=$(ls -d "s$n"/*.shard-* 2>/dev/null | wc -l)
    [ "$left" = 0 ] && ok "N=$n: the shard folders are gone once joined" || bad "N=$n: $left shard folders left"
done

# The frames of the 1000-frame animation are spread evenly, contiguously.
for ((k = 1; k <= 7; k++)); do "$APOGEE" -q -o part --shard "$k/7" long.ini ||
    bad "long.ini --shard $k/7"; [ "$k" = 6 ] && cp -r part part6; done
/usr/bin/python3 - part6 <<'PYEOF' && ok "the 1000 frames go to the shards in contiguous, balanced ranges" || bad "frame ranges"
import json, os, sys
d = sys.argv[1]
ranges = []
for k in range(1, 7):
    p = json.load(open(os.path.join(d, "long.shard-%d-of-7" % k, "summary.shard-%d-of-7.json" % k)))
    r = p["ranges"].get("flight")
    frames = sorted(os.listdir(os.path.join(d, "long.shard-%d-of-7" % k, "flight")))
    assert frames == ["frame_%05d.png" % i for i in range(*r)], (k, r, frames[:3])
    ranges.append(r)
for a, b in zip(ranges, ranges[1:]):
    assert a[1] == b[0], ranges
sizes = [b - a for a, b in ranges]
assert max(sizes) - min(sizes) <= 2 and 1000 - ranges[-1][1] >= 100, ranges
PYEOF

# Four shards at once under GNU parallel: they finish together, one joins.
if command -v parallel >/dev/null; then
    parallel --will-cite -j4 "$APOGEE" -q -o par --shard {}/4 "${few[@]}" ::: 1 2 3 4 ||
        bad "GNU parallel: a shard failed"
    same reff par "GNU parallel, 4 shards at once"
else
    bad "GNU parallel is not installed (tools/install-deps.sh installs it)"
fi

# A Slurm job array: every task sees its SLURM_ARRAY_TASK_ID (1..3 here).
for id in 1 2 3; do
    SLURM_ARRAY_TASK_ID=$id bash -c '"$0" -q -o slurm --shard "$SLURM_ARRAY_TASK_ID/3" "${@}"' \
        "$APOGEE" "${few[@]}" &
done
wait
same reff slurm "a Slurm-like array of 3 tasks at once"

# Machines without a shared folder: each its own OUT; the folders are
# copied together and joined with --merge.
for k in 1 2 3; do "$APOGEE" -q -o "m$k" --shard "$k/3" "${few[@]}" || bad "machine $k"; done
/usr/bin/python3 - reff m1 m2 m3 <<'PYEOF' && ok "the union of the 3 shards' files is the unsharded run's files, byte for byte" || bad "the union of the shards' files"
import hashlib, os, re, sys
def files(root, shard):
    out = {}
    for d, _, names in os.walk(root):
        for n in names:
            p = os.path.join(d, n)
            rel = os.path.relpath(p, root).split(os.sep)
            if shard:
                if n.startswith("summary.shard-"):
                    continue
                rel[0] = re.sub(r"\.shard-\d+-of-\d+$", "", rel[0])
            elif n == "summary.json":
                continue
            key = "/".join(rel)
            assert key not in out, "two shards wrote " + key
            out[key] = hashlib.sha256(open(p, "rb").read()).hexdigest()
    return out
ref = files(sys.argv[1], False)
union = {}
for m in sys.argv[2:]:
    for k, v in files(m, True).items():
        assert k not in union, "two shards wrote " + k
        union[k] = v
assert union == ref, (len(union), len(ref), sorted(set(union) ^ set(ref))[:5])
PYEOF
mkdir joined
for k in 1 2 3; do cp -r "m$k"/*.shard-"$k"-of-3 joined/; done
out=$("$APOGEE" --merge joined 2>&1) || bad "--merge failed: $out"
grep -q 'joined/long: joined 3 shards' <<<"$out" && ok "--merge says what it joined" ||
    bad "--merge printed: $out"
same reff joined "--merge of shard folders copied from 3 machines"
echo x >joined/notes.txt

# A missing shard: --merge says which set is not complete and exits 1.
mkdir half && cp -r m1/long.shard-1-of-3 half/
out=$("$APOGEE" --merge half 2>&1) && bad "--merge with a shard missing exited 0"
grep -q 'half/long: not every one of its 3 shards has finished' <<<"$out" &&
    ok "--merge with a shard missing names the scene" || bad "--merge, a shard missing: $out"
[ -e half/long ] && bad "--merge with a shard missing made half/long"
# Shards of different scenes do not join: the last shard, finding a
# leftover of another version, leaves it for the shard that replaces it;
# --merge says why.
cp -r m2/long.shard-2-of-3 half/
sed -i 's/^frames = 1000$/frames = 999/' long.ini
"$APOGEE" -q -o half --shard 3/3 long.ini 2>"$T/err.txt" && [ ! -e half/long ] &&
    ok "a shard finding a leftover shard of another version does not join it" ||
    bad "a shard beside a leftover: $(cat "$T/err.txt")"
"$APOGEE" --merge half 2>"$T/err.txt" && bad "--merge of mixed versions exited 0"
grep -q 'not shards of one run' "$T/err.txt" && [ ! -e half/long ] &&
    ok "--merge refuses shards of two versions of a scene" || bad "mixed shards: $(cat "$T/err.txt")"
sed -i 's/^frames = 999$/frames = 1000/' long.ini

# A shard folder copied short (a frame lost) or damaged is refused, not
# joined and then taken as up to date.
rm -rf short && mkdir short && for k in 1 2 3; do cp -r "m$k"/long.shard-"$k"-of-3 short/; done
victim=$(find short -path '*/long.shard-*/flight/frame_*.png' | sort | tail -1)
[ -n "$victim" ] && rm "$victim" || bad "no frame of flight in the shards of the 3 machines"
"$APOGEE" --merge short 2>"$T/err.txt" && bad "--merge of a shard copied short exited 0"
grep -q "flight: missing, or not what its shard wrote" "$T/err.txt" && [ ! -e short/long ] &&
    ok "a shard folder missing a frame is refused" || bad "short copy: $(cat "$T/err.txt")"

# Shards whose font file differs (another machine) do not join.
cp "$(fc-match -f '%{file}' 'DejaVu Sans')" f.ttf
printf '[animation g]\ntask = analytic\ndpi = 72\nwidth = 96\nheight = 72\nframes = 20\nfont = %s/f.ttf\n' "$T" >font.ini
"$APOGEE" -q -o fa --shard 1/2 font.ini && printf '\0\0\0\0' >>f.ttf &&
    "$APOGEE" -q -o fb --shard 2/2 font.ini || bad "font shards failed"
rm -rf fj && mkdir fj && cp -r fa/font.shard-1-of-2 fb/font.shard-2-of-2 fj/
"$APOGEE" --merge fj 2>"$T/err.txt" && bad "--merge of shards with two font files exited 0"
grep -q 'rendered item g from other inputs' "$T/err.txt" && ok "shards rendered with two font files are refused" ||
    bad "font mix: $(cat "$T/err.txt")"

# Hostile parts (edited, truncated, or from something else): a message and
# exit 1, never a crash, and nothing read or written outside the folders.
"$APOGEE" -q -o hsrc/a --shard 1/2 long.ini && "$APOGEE" -q -o hsrc/b --shard 2/2 long.ini ||
    bad "hostile: the two shards failed"
for mut in 'files=["../../../etc/passwd"]' 'order=["../x"]' 'ranges={"flight":["a",null]}' \
           'items=5' 'sha256=[]' 'files=[1,2]' 'frames=-1' 'plan=null' 'truncate'; do
    rm -rf h && mkdir h && cp -r hsrc/a/* hsrc/b/* h/
    /usr/bin/python3 - "$mut" h <<'PYEOF'
import glob, json, sys
mut, d = sys.argv[1], sys.argv[2]
for p in glob.glob(d + "/long.shard-*/summary.shard-*.json"):
    if mut == "truncate":
        t = open(p).read(); open(p, "w").write(t[: len(t) // 2]); continue
    k, v = mut.split("=", 1); v = json.loads(v)
    j = json.load(open(p))
    if k in ("order", "ranges", "items", "plan"):
        j[k] = v
    else:
        for it in j["items"]:
            it[k] = v
    json.dump(j, open(p, "w"))
PYEOF
    out=$("$APOGEE" --merge h 2>&1); rc=$?
    { [ "$rc" = 1 ] && grep -q 'apogee: --merge' <<<"$out" && [ ! -e h/long ]; } ||
        bad "hostile part ($mut): exit $rc, $out"
done
ok "hostile parts (../ names, wrong types, broken ranges, truncated JSON): exit 1 with a message, nothing joined"

# After a sharded run an unsharded one finds everything up to date.
out=$("$APOGEE" -v -o s3 long.ini 2>&1)
[ "$(grep -c ': up to date$' <<<"$out")" = 2 ] && ok "after the join, an unsharded run is up to date" ||
    bad "after the join: $out"

# Bad --shard values.
for v in 0/3 4/3 3 a/b 1/0 -1/2 1/100001; do
    "$APOGEE" -q -o bad --shard "$v" long.ini 2>/dev/null; rc=$?
    [ "$rc" = 2 ] || bad "--shard $v exits $rc, not 2"
done
ok "--shard refuses 0/3, 4/3, 3, a/b, 1/0, -1/2, 1/100001"

# --video: the joining shard assembles the joined frames.
if command -v ffmpeg >/dev/null; then
    printf '[animation f]\ntask = analytic\nwidth = 160\nheight = 120\nframes = 30\n' >v.ini
    for k in 1 2; do "$APOGEE" -q -o vid --video --shard "$k/2" v.ini || bad "--video --shard $k/2"; done
    [ -s vid/v/f.mp4 ] && /usr/bin/python3 -c '
import json; e = json.load(open("vid/v/summary.json"))["items"][0]
assert e["files"] == ["f", "f.mp4"] and len(e["sha256"]["f.mp4"]) == 64, e["files"]' &&
        ok "--video with shards: the join assembles f.mp4 from all 30 frames" || bad "--video with shards"
fi

[ "$fail" = 0 ] && echo "shard: all passed"
exit "$fail"
