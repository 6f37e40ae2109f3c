#!/usr/bin/env bash
# Every test, in order: a Release build with the whole GoogleTest suite; the installed package,
# the Python and Rust bindings (scripts/test_bindings.sh); the source tree embedded in a host
# project (scripts/test_embed.sh); pip install of the Python package (scripts/test_pip.sh); the public header compiled as C99; the
# shared library's exported symbols; an AddressSanitizer + UndefinedBehaviorSanitizer build with
# the whole suite again, FLANN's prefilter compiled in so that its tests run too; a ThreadSanitizer
# build with every test that starts threads (their names say concurrent or thread, either case); a bounded libFuzzer run of every fuzz target plus the kept
# reproducers (scripts/fuzz_smoke.sh). Real meshes from ../shared/data are unpacked for the tests
# that use them (they skip with a message when the archives are absent).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/setup.sh --tests

if [ -x ../shared/data/unpack.sh ] || [ -f ../shared/data/unpack.sh ]; then
  sh ../shared/data/unpack.sh build/data >/dev/null
  export TOPOMATCH_DATA_DIR="$root/build/data"
else
  echo "test: ../shared/data not found; real-data tests will be skipped"
fi

echo "== Release build"
bash scripts/build.sh build/release -DCMAKE_BUILD_TYPE=Release
(cd build/release && ctest --output-on-failure -j2)
bash scripts/test_bindings.sh build/release
echo "== Embedded by add_subdirectory"
bash scripts/test_embed.sh build/embed
echo "== pip install ./bindings/python in a fresh venv, imported from outside the repository"
bash scripts/test_pip.sh build/pip

echo "== Public header as C99"
cc -std=c99 -pedantic -Wall -Wextra -Werror -Iinclude -c tests/c99/header_check.c -o build/release/header_check.o
cc -std=c99 -pedantic -Wall -Wextra -Werror -Iinclude tests/c99/header_check.c -Lbuild/release -ltopomatch \
   -Wl,-rpath,"$root/build/release" -o build/release/header_check
build/release/header_check

echo "== Exported symbols"
bad=$(nm -D --defined-only build/release/libtopomatch.so | awk '$2 ~ /[TDBRVW]/ {print $3}' | grep -v '^tm_' || true)
if [ -n "$bad" ]; then echo "symbols other than tm_* are exported:"; echo "$bad"; exit 1; fi
echo "only tm_* exported: $(nm -D --defined-only build/release/libtopomatch.so | awk '$2 ~ /T/' | wc -l) functions"

echo "== AddressSanitizer + UndefinedBehaviorSanitizer build"
bash scripts/build.sh build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTOPOMATCH_SANITIZE=ON -DTOPOMATCH_BUILD_BENCH=OFF \
   -DTOPOMATCH_WITH_FLANN=ON
(cd build/asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
   ctest --output-on-failure -j2)

echo "== ThreadSanitizer build: every test whose name says concurrent or thread(s/ed), either case"
tsan_start=$SECONDS
bash scripts/build.sh build/tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTOPOMATCH_SANITIZE=thread \
   -DTOPOMATCH_BUILD_BENCH=OFF -DTOPOMATCH_BUILD_EXAMPLES=OFF -DTOPOMATCH_BUILD_TOOLS=OFF
(cd build/tsan && TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 ctest --output-on-failure -j2 -R '[Cc]oncurrent|[Tt]hread')
echo "ThreadSanitizer build and tests: $((SECONDS - tsan_start)) s"

bash scripts/fuzz_smoke.sh  # libFuzzer targets (clang-14), 5 s each, plus every kept reproducer
echo "== All tests passed"
