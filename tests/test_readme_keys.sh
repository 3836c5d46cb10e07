#!/usr/bin/env bash
# The README's task-key tables are `apogee --keys`, as tools/readme-keys.sh
# writes them between its two marker lines, and --help lists every task.
# Needs $APOGEE (the binary) and $SOURCE_ROOT; $README overrides the README
# checked (default: $SOURCE_ROOT/README.md).
set -u
APOGEE=${APOGEE:?set APOGEE to the apogee binary}
ROOT=${SOURCE_ROOT:?set SOURCE_ROOT to the source tree}
README=${README:-$ROOT/README.md}
T=$(mktemp -d /tmp/apogee-readme-keys-XXXXXX)
trap 'rm -rf "$T"' EXIT
pass=0 fail=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }

"$APOGEE" --keys > "$T/keys" 2> "$T/stderr"; rc=$?
[ $rc -eq 0 ] && [ ! -s "$T/stderr" ] && ok || bad "--keys: exit $rc, stderr: $(cat "$T/stderr")"
grep -q '^#### Task 1 `' "$T/keys" && ok || bad "--keys prints no task 1 heading"

fix="tools/readme-keys.sh '$APOGEE'"
[ "$README" = "$ROOT/README.md" ] || fix="$fix '$README'"
cp "$README" "$T/README.md"
if ! "$ROOT/tools/readme-keys.sh" "$APOGEE" "$T/README.md"; then
    bad "tools/readme-keys.sh could not rewrite a copy of $README"
elif ! diff -u --label "$README" --label "$APOGEE --keys" "$README" "$T/README.md" > "$T/diff"; then
    cat "$T/diff" >&2
    bad "the task keys in $README are not those of $APOGEE --keys; to fix it run:" \
        "(cd '$ROOT' && $fix)"
else
    ok
fi

"$APOGEE" --help > "$T/help"
tasks=$(sed -n 's/^#### Task \([0-9]*\) `\([^`]*\)`: .*/\1 \2/p' "$T/keys")
[ -n "$tasks" ] && ok || bad "no task headings in --keys"
while read -r number name; do
    [ -n "$number" ] || continue
    grep -qF "task $number '$name':" "$T/help" && ok || bad "--help does not list task $number '$name'"
done <<< "$tasks"

echo "readme-keys: $pass passed, $fail failed"
[ $fail -eq 0 ]
