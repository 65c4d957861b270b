#!/usr/bin/env bash
# Every test of the project: set-up (idempotent: packages, .venv, build), the
# ctest suite (C++ tests and the Python LCM integration tests, those using udpm
# inside their own network namespace), pytest for the Python package (test/python),
# the installed package with an out-of-tree consumer (test/consumer), the NAO V6
# build (no AVX anywhere) with its ctest suite, the ctest suite built with
# ASan + UBSan, and a short run of every fuzzer.
set -euo pipefail
cd "$(dirname "$0")/.."

./scripts/setup.sh

echo "== ctest (build/)"
ctest --test-dir build --output-on-failure -j"$(nproc)"

echo "== pytest (test/python)"
.venv/bin/python -m pytest -q -p no:cacheprovider test/python

echo "== cmake --install and the out-of-tree consumer (test/consumer) on the installed prefix"
SITE=$(.venv/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cmake --install build --prefix "$WORK/prefix" >/dev/null
cmake -S test/consumer -B "$WORK/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$WORK/prefix;$SITE" >/dev/null
ninja -C "$WORK/consumer" | { grep -vE '^\[[0-9]+/[0-9]+\]|^ninja: Entering' || true; }
.venv/bin/eeball-simulate --seed 11 --frames 20 --scenario static --out "$WORK/frames" --quiet
"$WORK/consumer/eeball_consumer" "$WORK/frames"
# an installed process runs from anywhere with the installed config and models
(cd / && "$WORK/prefix/bin/perception" --print-graph > "$WORK/graph.txt")
grep "module graph from $WORK/prefix/share/eeball/config/" "$WORK/graph.txt"

echo "== NAO V6 build (cmake/nao-v6.cmake: Silvermont, CNN levels scalar + sse42) and its ctest suite (build-nao/)"
BUILD_DIR=build-nao CMAKE_ARGS="--toolchain cmake/nao-v6.cmake" ./scripts/setup.sh
ctest --test-dir build-nao --output-on-failure -j"$(nproc)"

echo "== ctest under ASan + UBSan (build-asan/)"
BUILD_DIR=build-asan CMAKE_ARGS="-DEEBALL_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo" ./scripts/setup.sh
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)"

echo "== fuzzers, ${EEBALL_FUZZ_SECONDS:-10} s each (./scripts/fuzz.sh for longer runs)"
./scripts/fuzz.sh "${EEBALL_FUZZ_SECONDS:-10}"
