#!/usr/bin/env bash
# Install what bench/run.sh needs besides apogee itself, on Debian 12, as root:
# gnuplot (its pngcairo terminal), matplotlib and numpy, and GNU time (peak RSS).
# Does nothing (and needs no network) when everything is already there.
# apogee's own build dependencies come from tools/install-deps.sh.
set -euo pipefail

packages=(
    gnuplot-nox          # gnuplot with the pngcairo terminal, no X11
    python3-matplotlib   # the Agg backend
    python3-numpy
    time                 # GNU /usr/bin/time -v for max RSS
)

missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
    echo "bench/install-deps: all ${#packages[@]} packages are installed"
    exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
    echo "bench/install-deps: run as root to install: ${missing[*]}" >&2
    exit 1
fi
echo "bench/install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
