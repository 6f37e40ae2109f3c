#!/usr/bin/env bash
# scripts/setup.sh [--tests]: installs from Debian's packages, when missing, what topomatch needs.
#   (no argument)  building the library and the command-line tool, and running the demo
#                  (scripts/demo.sh): a C++17 compiler, CMake, Eigen, tinyobjloader and Assimp.
#   --tests        that plus what scripts/test.sh adds: GoogleTest, Google Benchmark, pkg-config
#                  (the install test), clang-14 with its runtimes (libFuzzer and the sanitizers),
#                  FLANN and lz4 (the prefilter build), xz-utils (the real-data archives), Python
#                  with numpy, POT, SciPy (the oracles), pytest, Dask distributed and venv (the pip
#                  test), cargo for the Rust binding, and chromium (headless, for the HTML report's
#                  screenshot test, tests/report/html_screenshot.sh).
# Runs apt-get as root (or through sudo); prints nothing and does nothing when every package is there.
set -euo pipefail
packages=(build-essential cmake libeigen3-dev libtinyobjloader-dev libassimp-dev)
case "${1:-}" in
  "") ;;
  --tests)
    packages+=(pkg-config libgtest-dev libgmock-dev libbenchmark-dev clang-14 libclang-rt-14-dev libflann-dev
               liblz4-dev xz-utils python3 python3-numpy python3-pot python3-scipy python3-pytest
               python3-distributed python3-venv chromium)
    # The Rust binding's tests need cargo: Debian's, unless a toolchain is already there (rustup's).
    command -v cargo >/dev/null || [ -x "$HOME/.cargo/bin/cargo" ] || packages+=(cargo)
    ;;
  *) echo "usage: $0 [--tests]" >&2; exit 2 ;;
esac
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
