#!/usr/bin/env bash
# scripts/test_bindings.sh BUILD_DIR: the ways users meet topomatch, against one built tree:
#   1. the installed package (tests/install/run.sh: CMake and pkg-config consumers),
#   2. the Python binding's pytest suite (system python3, Debian's pytest; numpy and plain paths),
#      with the check that its ctypes declarations and the Rust ones match include/topomatch.h,
#   3. the Rust crate's cargo test (offline: it has no dependencies), against that tree and once
#      more building the library itself from the repository (what it does when none is installed).
# examples/embed.c is a ctest of the build (example_embed), so the build's own ctest runs it.
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: $0 BUILD_DIR" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "$1" && pwd)
[ -f "$build/libtopomatch.so" ] || { echo "test_bindings: no libtopomatch.so in $build" >&2; exit 1; }

echo "== Installed package"
bash "$root/tests/install/run.sh" "$build"

echo "== Python binding"
python=/usr/bin/python3
[ -x "$python" ] || python=python3
(cd "$root/bindings/python" && TOPOMATCH_LIBRARY="$build" PYTHONDONTWRITEBYTECODE=1 \
   "$python" -m pytest -q -p no:cacheprovider tests)
# Once more as on a machine without numpy (plain sequences in and out).
(cd "$root/bindings/python" && TOPOMATCH_LIBRARY="$build" TOPOMATCH_NUMPY=0 PYTHONDONTWRITEBYTECODE=1 \
   "$python" -m pytest -q -p no:cacheprovider tests/test_topomatch.py tests/test_index.py)

echo "== Rust crate"
cargo=$(command -v cargo || true)
[ -n "$cargo" ] || [ ! -x "$HOME/.cargo/bin/cargo" ] || cargo=$HOME/.cargo/bin/cargo
[ -n "$cargo" ] || { echo "test_bindings: cargo not found (scripts/setup.sh --tests installs Debian's)" >&2; exit 1; }
(cd "$root/bindings/rust" && TOPOMATCH_LIB_DIR="$build" CARGO_TARGET_DIR="$build/cargo" \
   "$cargo" test --offline --quiet)
echo "== Rust crate, building the library itself (as with no library installed)"
(cd "$root/bindings/rust" && env -u TOPOMATCH_LIB_DIR TOPOMATCH_BUILD_FROM_SOURCE=1 \
   CARGO_TARGET_DIR="$build/cargo-from-source" "$cargo" test --offline --quiet)
rm -f "$root/bindings/rust/Cargo.lock"  # written by cargo; not kept (its format depends on cargo's version)
echo "== Bindings and package: all passed"
