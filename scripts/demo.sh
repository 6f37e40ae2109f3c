#!/usr/bin/env bash
# The main job: build, then run `topomatch demo` (synthetic creatures, or the meshes given).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"  # the demo's packages only; the tests' are scripts/setup.sh --tests
# Its own tree without tests and benchmarks (which need GoogleTest and Google Benchmark): in
# build/release, scripts/test.sh's tree, the cached OFF would then switch its tests off.
bash "$root/scripts/build.sh" "$root/build/demo-release" -DCMAKE_BUILD_TYPE=Release -DTOPOMATCH_BUILD_TESTS=OFF \
   -DTOPOMATCH_BUILD_BENCH=OFF >/dev/null
mkdir -p "$root/build/demo"
args=()
for a in "$@"; do args+=("$(cd "$(dirname "$a")" && pwd)/$(basename "$a")"); done
cd "$root/build/demo"
exec "$root/build/demo-release/tools/topomatch" demo "${args[@]}"
