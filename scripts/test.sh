#!/usr/bin/env bash
# Every test of the project: set-up (idempotent: packages, .venv, build), the
# ctest suite (C++ tests and the Python LCM integration tests, those using udpm
# inside their own network namespace), the same ctest suite built with
# ASan + UBSan, pytest for the Python package (test/python), and a short run of every fuzzer.
set -euo pipefail
cd "$(dirname "$0")/.."

./scripts/setup.sh

echo "== ctest (build/)"
ctest --test-dir build --output-on-failure -j"$(nproc)"

echo "== pytest (test/python)"
.venv/bin/python -m pytest -q -p no:cacheprovider test/python

echo "== ctest under ASan + UBSan (build-asan/)"
BUILD_DIR=build-asan CMAKE_ARGS="-DEEBALL_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo" ./scripts/setup.sh
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)"

echo "== fuzzers, ${EEBALL_FUZZ_SECONDS:-10} s each (./scripts/fuzz.sh for longer runs)"
./scripts/fuzz.sh "${EEBALL_FUZZ_SECONDS:-10}"
