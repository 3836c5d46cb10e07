#!/usr/bin/env bash
# Install what apogee needs to build, test and render, on Debian 12, as root.
# Does nothing (and needs no network) when everything is already there.
set -euo pipefail

packages=(
    build-essential meson ninja-build pkg-config python3   # build
    libosmesa6-dev libpng-dev libfreetype-dev libfontconfig-dev libinih-dev libcjson-dev
    libcairo2-dev                                          # PDF and EPS figures
    libegl-dev libegl-mesa0 libopengl-dev                  # -Dgl=egl (CI's sanitize build)
    fonts-dejavu-core                                      # the default font
    fonts-noto-cjk                                         # tests: the fallback for CJK text
    pngcheck ffmpeg                                        # tests (ffmpeg: --video)
    python3-numpy python3-pil                              # tests: decode and compare pixels
    python3-scipy python3-mpmath                           # tests: independent references
    poppler-utils librsvg2-bin ghostscript                 # tests: PDF, SVG, EPS to pixels
    texlive-latex-base                                     # tests: docs/latex with pdflatex
    man-db                                                 # tests: the manual page
    universal-ctags                                        # tests: function sizes (test_shape.py)
    chromium                                               # tests: --gallery in a browser
    parallel                                               # tests: --shard with GNU parallel
    clang libclang-rt-14-dev                               # tests/fuzz/ci.sh (libFuzzer, ASan)
)

missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
    echo "install-deps: all ${#packages[@]} packages are installed"
    exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
    echo "install-deps: run as root to install: ${missing[*]}" >&2
    exit 1
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
