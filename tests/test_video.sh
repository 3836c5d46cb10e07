#!/usr/bin/env bash
# Videos: --video and the video, keep_frames and crf keys. ffmpeg makes
# them, ffprobe counts their frames and reads their codec and duration,
# and a GIF's frame is compared with its PNG by PSNR.
# Skipped (exit 77) where ffmpeg or ffprobe is not installed.
set -u
APOGEE=${APOGEE:?}
ROOT=${SOURCE_ROOT:?}
command -v ffmpeg > /dev/null && command -v ffprobe > /dev/null || { echo "no ffmpeg: skipped"; exit 77; }
T=$(mktemp -d /tmp/apogee-video-XXXXXX)
trap 'rm -rf "$T"' EXIT
pass=0 fail=0
ok() { pass=$((pass+1)); }
bad() { fail=$((fail+1)); echo "FAIL: $*"; }
probe() { ffprobe -v error -select_streams v:0 -show_entries "stream=$1" -of csv=p=0 "$2"; }
frames() { ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames \
    -of csv=p=0 "$1"; }
# json FILE CODE [ARG...]: CODE runs with the file's JSON as d, ARGs in sys.argv[2:].
json() { local f=$1 code=$2; shift 2; python3 -c "import json, sys; d = json.load(open(sys.argv[1])); $code" "$f" "$@"; }

"$APOGEE" -q --video --only bounce -o "$T" "$ROOT/tests/scenes/anim.ini" || { echo "FAIL: apogee --video"; exit 1; }
n=$(frames "$T/anim/bounce.mp4")
info=$(probe codec_name,pix_fmt,r_frame_rate "$T/anim/bounce.mp4")
[ "$n" = 12 ] && ok || bad "$n frames in the video, expected 12"
[ "$info" = "h264,yuv420p,24/1" ] && ok || bad "stream $info"
grep -q '"bounce.mp4"' "$T/anim/summary.json" && ok || bad "summary lacks the video"
[ -z "$(find "$T" -name '.*tmp*')" ] && ok || bad "temporary files left"
# Without ffmpeg on PATH: refused at validation (exit 2, --check too) with
# a message saying what to install, and nothing rendered.
mkdir "$T/bin"; for p in bash; do ln -s "$(command -v $p)" "$T/bin/$p"; done
PATH="$T/bin" "$APOGEE" --video --only bounce -o "$T/noff" "$ROOT/tests/scenes/anim.ini" > /dev/null 2> "$T/err"; rc=$?
PATH="$T/bin" "$APOGEE" --check --video --only bounce -o "$T/noff" "$ROOT/tests/scenes/anim.ini" > /dev/null 2>&1; rc2=$?
[ $rc -eq 2 ] && [ $rc2 -eq 2 ] && grep -q "video: ffmpeg is not on PATH (apt-get install ffmpeg)" "$T/err" && [ ! -e "$T/noff" ] &&
    ok || bad "no-ffmpeg case: rc=$rc $(cat "$T/err")"

# The video keys (tests/scenes/video.ini).
V="$ROOT/tests/scenes/video.ini"
O="$T/v/video"
"$APOGEE" -q -o "$T/v" --only gif --only webm --only only --only fine --only coarse \
    --only two-seconds "$V" 2> "$T/err" || { echo "FAIL: video keys: $(cat "$T/err")"; exit 1; }
[ "$(probe codec_name "$O/gif.gif")" = gif ] && [ "$(frames "$O/gif.gif")" = 9 ] && ok ||
    bad "video = gif: $(probe codec_name "$O/gif.gif"), $(frames "$O/gif.gif") frames, expected gif, 9"
[ "$(probe codec_name,pix_fmt "$O/webm.webm")" = vp9,yuv420p ] && [ "$(frames "$O/webm.webm")" = 10 ] &&
    ok || bad "video = webm: $(probe codec_name,pix_fmt "$O/webm.webm"), $(frames "$O/webm.webm") frames"
# A GIF frame is its PNG in the palette: no visible difference (PSNR).
ffmpeg -nostdin -loglevel error -i "$O/gif.gif" -vf 'select=eq(n\,4)' -frames:v 1 -update 1 "$T/g4.png"
db=$(ffmpeg -nostdin -i "$T/g4.png" -i "$O/gif/frame_00004.png" \
    -lavfi '[0:v]format=rgb24[a];[1:v]format=rgb24[b];[a][b]psnr' -f null - 2>&1 |
    sed -n 's/.*average:\([0-9.]*\|inf\).*/\1/p')
python3 -c "import sys; v = sys.argv[1]; sys.exit(0 if v == 'inf' or float(v) > 40 else 1)" "${db:-0}" &&
    ok || bad "the GIF's frame 4 is ${db:-?} dB from its PNG, expected > 40"
# keep_frames = no: the videos alone, in the folder and in summary.json.
[ ! -e "$O/only" ] && [ -s "$O/only.mp4" ] && [ -s "$O/only.gif" ] && [ "$(frames "$O/only.mp4")" = 6 ] &&
    json "$O/summary.json" '
e = [i for i in d["items"] if i["name"] == "only"][0]
assert e["files"] == ["only.mp4", "only.gif"], e["files"]
assert sorted(e["sha256"]) == ["only.gif", "only.mp4"], e["sha256"]' && ok ||
    bad "keep_frames = no: $(ls "$O")"
[ "$(stat -c %s "$O/coarse.mp4")" -lt "$(stat -c %s "$O/fine.mp4")" ] && ok ||
    bad "crf 40 gives $(stat -c %s "$O/coarse.mp4") bytes, not fewer than crf 12's $(stat -c %s "$O/fine.mp4")"
[ "$(frames "$O/two-seconds.mp4")" = 48 ] && ok ||
    bad "duration = 2 at 24 fps: $(frames "$O/two-seconds.mp4") frames in the MP4, expected 48"
[ -z "$(find "$T/v" -name '.*tmp*' -o -name '*palette*')" ] && ok || bad "temporary files left: $(find "$T/v")"
# Unchanged, everything is up to date (the videos too).
out=$("$APOGEE" -v -o "$T/v" --only gif --only webm --only only --only fine --only coarse \
    --only two-seconds "$V" 2>&1)
[ "$(grep -c ': up to date$' <<<"$out")" = 6 ] && ok || bad "the rerun is not up to date: $out"

# ffmpeg failing, or killed: exit 1, and the previous run's folder as it was.
snap() { (cd "$T/v" && find . -type f | sort | xargs sha256sum); }
before=$(snap)
mkdir "$T/fake"
for how in 'exit 1' 'kill -9 $$'; do
    printf '#!/bin/sh\n%s\n' "$how" > "$T/fake/ffmpeg"; chmod +x "$T/fake/ffmpeg"
    PATH="$T/fake:$PATH" "$APOGEE" --force -o "$T/v" --only gif --only only "$V" > /dev/null 2> "$T/err"; rc=$?
    [ $rc = 1 ] && grep -q "gif.gif: ffmpeg" "$T/err" && grep -q "is left as it was" "$T/err" &&
        [ "$(snap)" = "$before" ] && [ -z "$(ls -A "$T/v" | grep -v '^video$')" ] && ok ||
        bad "ffmpeg '$how': rc=$rc, $(cat "$T/err")"
done

# ffmpeg that hangs (issue 24, point 6): ended after the stall limit
# (APOGEE_FFMPEG_STALL, 2 s here; 60 s by default), exit 1, the previous
# run's folder as it was, no process left.
printf '#!/bin/sh\nexec sleep 1000\n' > "$T/fake/ffmpeg"; chmod +x "$T/fake/ffmpeg"
APOGEE_FFMPEG_STALL=2 PATH="$T/fake:$PATH" "$APOGEE" --force -o "$T/v" --only gif --only only "$V" \
    > /dev/null 2> "$T/err"; rc=$?
[ $rc = 1 ] && grep -q "ffmpeg made no progress for 2 s and was stopped" "$T/err" &&
    grep -q "is left as it was" "$T/err" && [ "$(snap)" = "$before" ] &&
    ! pgrep -f "sleep 1000" > /dev/null && ok || bad "ffmpeg that hangs: rc=$rc, $(cat "$T/err")"

# keep_frames = no without a video keeps the frames, with a warning
# (--strict: exit 1); video = none makes none, even with --video.
"$APOGEE" -o "$T/k" --only kept "$V" > /dev/null 2> "$T/err"; rc=$?
[ $rc = 0 ] && grep -q "video.ini:[0-9]*: \[animation kept\] warning: keep_frames = no needs a video" "$T/err" &&
    [ "$(ls "$T/k/video/kept" | wc -l)" = 3 ] && ok || bad "keep_frames without a video: rc=$rc $(cat "$T/err")"
"$APOGEE" -q --strict -o "$T/k2" --only kept "$V" 2> /dev/null && bad "--strict passes the keep_frames warning" || ok
"$APOGEE" -q --video -o "$T/k" --only none "$V" && [ ! -e "$T/k/video/none.mp4" ] && [ -d "$T/k/video/none" ] &&
    ok || bad "video = none with --video: $(ls "$T/k/video")"
# A scene's video key without ffmpeg: the key's line, exit 2; no video
# asked for: no ffmpeg needed.
PATH="$T/bin" "$APOGEE" --check --only gif "$V" > /dev/null 2> "$T/err"; rc=$?
[ $rc = 2 ] && grep -q "video.ini:11: \[animation gif\] video: ffmpeg is not on PATH (apt-get install ffmpeg)" "$T/err" &&
    ok || bad "video key without ffmpeg: rc=$rc $(cat "$T/err")"
PATH="$T/bin" "$APOGEE" -q --video --only none -o "$T/n2" "$V" && ok || bad "video = none needs ffmpeg"
printf '[animation a]\ntask = simple\nframes = 2\nvideo = webm, mp4\ncrf = 60\n' > "$T/crf.ini"
"$APOGEE" --check "$T/crf.ini" 2> "$T/err"; rc=$?
[ $rc = 2 ] && grep -q "crf.ini:1: \[animation a\] crf: 60 is more than 51" "$T/err" && ok ||
    bad "crf 60 for an mp4: rc=$rc $(cat "$T/err")"

# speed = 1: the video lasts the flight, to within a frame.
if "$APOGEE" -q -o "$T/s" --only real-time "$V" 2> "$T/err"; then
    d=$(probe duration "$T/s/video/real-time.mp4")
    json "$T/s/video/summary.json" '
e = [i for i in d["items"] if i["name"] == "real-time"][0]
T, v = e["quantities"]["T"], float(sys.argv[2])
assert abs(v - T) <= 1 / 24 + 1e-9, (v, T)' "$d" && ok || bad "speed = 1: the MP4 lasts $d s, not the flight's T"
else
    bad "speed = 1: $(cat "$T/err")"
fi

# Shards: the join makes the videos and drops the frames as one run does,
# byte for byte.
cat > "$T/sh.ini" <<'EOF'
[scene]
width = 320
height = 200
dpi = 40
[animation a]
task = bounce
frames = 12
video = gif, webm
keep_frames = no
[animation b]
task = analytic
frames = 9
fps = 12
video = mp4
crf = 30
EOF
"$APOGEE" -q -o "$T/one" "$T/sh.ini" && for k in 1 2 3; do "$APOGEE" -q -o "$T/three" --shard "$k/3" "$T/sh.ini" || exit 1; done &&
    [ "$(cd "$T/one/sh" && find . -type f | sort | xargs sha256sum)" = "$(cd "$T/three/sh" && find . -type f | sort | xargs sha256sum)" ] &&
    [ ! -e "$T/three/sh/a" ] && [ -s "$T/three/sh/a.gif" ] && ok || bad "shards: $(ls -R "$T/three")"

echo "test_video: $pass passed, $fail failed"
[ $fail -eq 0 ]
