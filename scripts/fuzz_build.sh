#!/usr/bin/env bash
# scripts/fuzz_build.sh DIR: configures and builds fuzz/ (clang-14, libFuzzer) in DIR and writes
# the generated seed corpora to DIR/seeds/<target>. Used by fuzz.sh and fuzz_smoke.sh.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
dir=$1
CC=clang-14 CXX=clang++-14 cmake -S fuzz -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$dir" -j"$(nproc)" >/dev/null
rm -rf "$dir/seeds"
mkdir -p "$dir/seeds"
"$dir/make_corpus" "$dir/seeds" >/dev/null
