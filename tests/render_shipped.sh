#!/usr/bin/env bash
# The shipped scenes rendered once for every test that reads them (cli,
# shard, gallery, numerics): a custom_target in tests/meson.build,
# built by `meson test` before the tests that depend on it.
#
#   render_shipped.sh APOGEE OUT STAMP DEPFILE SCENES_DIR
#
# OUT is removed and rendered afresh (apogee -q -j 2 -o OUT SCENES_DIR/*.ini,
# as the tests ran it themselves; -j 2 is the "2 encoder threads" run of
# test_cli.sh); its files are then made read-only, so that a test that
# wrote into them instead of into a copy fails at once. The depfile makes
# the stamp depend on the scenes, the folder holding them (a scene added)
# and the fonts they use; the apogee binary is a dependency of the target.
set -euo pipefail
APOGEE=$1 OUT=$2 STAMP=$3 DEP=$4 SCENES=$5
# Under -Db_sanitize the options of the test setup 'sanitize' come as
# SHIPPED_{ASAN,LSAN,UBSAN}_OPTIONS and go before those in the environment
# (ci.sh's log_path), which win, as the test setup prepends them.
for v in ASAN LSAN UBSAN; do
    own=SHIPPED_${v}_OPTIONS cur=${v}_OPTIONS
    if [ -n "${!own:-}" ]; then export "$cur=${!own}${!cur:+:${!cur}}"; fi
done
if [ -e "$OUT" ]; then chmod -R u+w "$OUT"; rm -rf "$OUT"; fi
rm -f "$STAMP"
"$APOGEE" -q -j 2 --depfile "$DEP.apogee" -o "$OUT" "$SCENES"/*.ini
# apogee's depfile names OUT and its summaries as targets, one line, then
# a prerequisite a line; ninja wants the stamp as the target.
{
    printf '%s: \\\n' "${STAMP// /\\ }"
    sed -e '1d' -e 's/[^\\]$/& \\/' "$DEP.apogee"
    printf '  %s\n' "${SCENES// /\\ }"
} > "$DEP"
rm -f "$DEP.apogee"
find "$OUT" -type f -exec chmod a-w {} +
touch "$STAMP"
