#!/usr/bin/env bash
# scripts/test_embed.sh BUILD_DIR: topomatch's source tree embedded in a host project by
# add_subdirectory(... EXCLUDE_FROM_ALL) (tests/embed). The host configures with no build type and
# its own flags and C++ standard, which topomatch must leave alone; it builds and runs a C and a C++
# program against topomatch::topomatch and another pair against topomatch::topomatch_static, and
# nothing of topomatch's but its libraries may be built. Then the same host with
# BUILD_SHARED_LIBS=OFF: no shared library, and topomatch::topomatch is the static one.
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: $0 BUILD_DIR" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$1"
build=$(cd "$1" && pwd)
fail() { echo "embed test: FAIL: $*" >&2; exit 1; }
jobs=${TOPOMATCH_EMBED_JOBS:-$(nproc)}
# -O2 because a host without a build type gets no optimisation, and the describe step runs here.
host_flags="-O2 -DTOPOMATCH_EMBED_HOST_FLAG=1"

# configure DIR [cmake args]: the host, with its flags; prints the host's own findings.
configure() {
  local dir=$1; shift
  mkdir -p "$dir"
  cmake -S "$root/tests/embed" -B "$dir" -DCMAKE_C_FLAGS="$host_flags" -DCMAKE_CXX_FLAGS="$host_flags" "$@" \
    >"$dir/configure.log" 2>&1 || { cat "$dir/configure.log" >&2; fail "configure $*"; }
  grep '^-- embedding topomatch' "$dir/configure.log" || true
}

# Every regular file under DIR that is executable, except shared libraries.
executables() { find "$1" -type f -perm -u+x ! -name '*.so' ! -name '*.so.*' | sort; }

echo "== host with topomatch embedded (both libraries)"
host=$build/host
configure "$host"
grep -q '^CMAKE_BUILD_TYPE:STRING=$' "$host/CMakeCache.txt" ||
  fail "the host's CMAKE_BUILD_TYPE is no longer empty: $(grep '^CMAKE_BUILD_TYPE' "$host/CMakeCache.txt" || true)"
cmake --build "$host" -j"$jobs" >"$host/build.log" 2>&1 || { tail -n 40 "$host/build.log" >&2; fail "build"; }
for d in tests examples bench tools; do
  [ ! -e "$host/topomatch/$d" ] || fail "topomatch's $d/ was configured: $(ls "$host/topomatch/$d")"
done
built=$(executables "$host/topomatch")
[ -z "$built" ] || fail "programs of topomatch were built: $built"
[ -f "$host/topomatch/libtopomatch.a" ] && [ -f "$host/topomatch/libtopomatch.so" ] ||
  fail "libtopomatch.a and libtopomatch.so were not both built: $(ls "$host/topomatch")"
for p in host_c host_cpp host_c_static host_cpp_static; do
  "$host/$p"
done
# ldd's output is taken whole before grep reads it (see tests/install/run.sh).
for p in host_c host_cpp; do
  deps=$(ldd "$host/$p")
  grep -q "libtopomatch.so.[0-9]* => $host/topomatch/" <<<"$deps" || fail "$p does not load the embedded library: $deps"
done
for p in host_c_static host_cpp_static; do
  deps=$(ldd "$host/$p")
  if grep -q libtopomatch <<<"$deps"; then fail "$p loads libtopomatch.so"; fi
done

echo "== host with topomatch embedded, BUILD_SHARED_LIBS=OFF"
host=$build/host-static
configure "$host" -DBUILD_SHARED_LIBS=OFF -DTOPOMATCH_EMBED_STATIC_ONLY=ON
cmake --build "$host" -j"$jobs" --target host_c host_cpp >"$host/build.log" 2>&1 ||
  { tail -n 40 "$host/build.log" >&2; fail "build with BUILD_SHARED_LIBS=OFF"; }
[ -z "$(find "$host/topomatch" -name 'libtopomatch.so*')" ] || fail "a shared library was built with BUILD_SHARED_LIBS=OFF"
built=$(executables "$host/topomatch")
[ -z "$built" ] || fail "programs of topomatch were built: $built"
for p in host_c host_cpp; do
  "$host/$p"
  deps=$(ldd "$host/$p")
  if grep -q libtopomatch <<<"$deps"; then fail "$p loads libtopomatch.so with BUILD_SHARED_LIBS=OFF"; fi
done
echo "embed test: passed"
