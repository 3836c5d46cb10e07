#!/usr/bin/env bash
# The manual page (docs/apogee.1) is the same program as `apogee --help`:
# every long option, every key of every item and every task --help lists
# is in it, its version is `apogee -V`'s, and man(1) renders it without a
# warning. `meson install --destdir` installs bin/apogee (which runs) and
# share/man/man1/apogee.1 (which `man` finds through MANPATH).
set -u
APOGEE=${APOGEE:?}
ROOT=${SOURCE_ROOT:?}
BUILD=${BUILD_ROOT:?}
PAGE=$ROOT/docs/apogee.1
T=$(mktemp -d /tmp/apogee-man-XXXXXX)
trap 'rm -rf "$T"' EXIT
fail=0
ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fail=1; }
command -v man >/dev/null || { echo "FAIL: man is not installed (apt-get install man-db)"; exit 1; }

help=$("$APOGEE" --help)
# The page as text, with troff's escaped hyphens plain.
text=$(sed 's/\\-/-/g; s/\\f[BIRP]//g' "$PAGE")
for opt in $(grep -oE -- '--[a-z][a-z-]+' <<<"$help" | sort -u); do
    grep -qF -- "$opt" <<<"$text" && ok "option $opt" || bad "option $opt of --help is not in the page"
done
keys=$(sed -n '/^keys of every item:/,/^$/p' <<<"$help" | awk '/^  [a-z_]+ = / { print $1 }')
[ -n "$keys" ] || bad "no keys found in --help"
for k in $keys; do
    grep -qE "(^|[ (.])$k([ ,]|\$)" <<<"$text" && ok "key $k" || bad "key $k of --help is not in the page"
done
while read -r _ n name _; do
    name=${name//\'/}
    name=${name%:}
    grep -qE "^\.BR $n \" $name\"" "$PAGE" && ok "task $n $name" ||
        bad "task $n '$name' of --help is not in the page's TASKS"
done < <(grep "^task [0-9]* '" <<<"$help")
version=$("$APOGEE" -V | awk '{ print $2 }')
grep -q "^\.TH APOGEE 1 .*\"apogee $version\"" "$PAGE" && ok "the page is of version $version" ||
    bad "the page's .TH does not say apogee $version"
warn=$(MANWIDTH=80 man -l --warnings=all "$PAGE" 2>&1 >/dev/null)
[ -z "$warn" ] && ok "man renders the page without warnings" || bad "man warns: $warn"

# Installed, as a user would.
if meson install -C "$BUILD" --destdir "$T/dest" --no-rebuild >"$T/install.log" 2>&1; then
    ok "meson install --destdir"
else
    bad "meson install failed: $(tail -3 "$T/install.log")"
fi
bin=$(find "$T/dest" -path '*/bin/apogee' -type f | head -1)
page=$(find "$T/dest" -path '*/share/man/man1/apogee.1*' | head -1)
[ -n "$bin" ] && "$bin" -V | grep -q "^apogee $version" && ok "installed $bin runs" ||
    bad "no working bin/apogee under the destdir"
if [ -n "$page" ]; then
    out=$(MANPATH="${page%/man1/*}" MANWIDTH=80 man apogee 2>/dev/null)
    grep -q '^SYNOPSIS' <<<"$out" && grep -q 'SOURCE_DATE_EPOCH' <<<"$out" &&
        ok "man apogee finds the installed page" || bad "man apogee does not show the installed page"
else
    bad "no share/man/man1/apogee.1 under the destdir"
fi
exit $fail
