#!/usr/bin/env bash
# scripts/build.sh BUILD_DIR [cmake args...]: configure and build one tree.
set -euo pipefail
dir=$1; shift
cmake -S "$(dirname "$0")/.." -B "$dir" "$@" >/dev/null
cmake --build "$dir" -j"$(nproc)"
