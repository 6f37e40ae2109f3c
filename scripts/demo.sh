#!/usr/bin/env bash
# The main job: build, then run `topomatch demo` (synthetic creatures, or the meshes given).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh" "$root/build/release" -DCMAKE_BUILD_TYPE=Release >/dev/null
mkdir -p "$root/build/demo"
args=()
for a in "$@"; do args+=("$(cd "$(dirname "$a")" && pwd)/$(basename "$a")"); done
cd "$root/build/demo"
exec "$root/build/release/examples/topomatch" demo "${args[@]}"
