#!/usr/bin/env bash
# scripts/fuzz_build.sh DIR: configures and builds fuzz/ (clang-14, libFuzzer) in DIR, writes the
# generated seed corpora to DIR/seeds/<target> and the source the binaries were built from to
# DIR/commit (the commit, "+uncommitted" when src/, include/ or the targets' sources differ from it;
# FUZZ_COMMIT outside a git tree). Used by fuzz.sh and fuzz_smoke.sh.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
dir=$1
if commit=$(git rev-parse --short=12 HEAD 2>/dev/null); then
  if [ -n "$(git status --porcelain -- src include "fuzz/*.cpp" "fuzz/*.h" fuzz/CMakeLists.txt)" ]; then commit="$commit+uncommitted"; fi
else
  commit=${FUZZ_COMMIT:-unknown}
fi
CC=clang-14 CXX=clang++-14 cmake -S fuzz -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$dir" -j"$(nproc)" >/dev/null
echo "$commit" >"$dir/commit"
rm -rf "$dir/seeds"
mkdir -p "$dir/seeds"
"$dir/make_corpus" "$dir/seeds" >/dev/null
