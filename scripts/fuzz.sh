#!/usr/bin/env bash
# Runs every libFuzzer target for SECONDS each (default 60), starting from the
# committed seed corpora in fuzz/corpus/<target>; prints executions and the
# coverage reached. Builds them with clang in build-fuzz/ (ASan + UBSan, every CNN
# level up to AVX2; FUZZ_BUILD_DIR overrides the folder).
#
#   ./scripts/fuzz.sh [--with-kernel-tests] [SECONDS] [TARGET ...]
#
# --with-kernel-tests (what ./scripts/test.sh runs) also builds, in the same build, the tests of
# the SIMD code the NAO V6 sanitizer build (build-nao-asan/, no AVX) cannot hold: the CNN engine
# at every level (parity, kernels, API, model file), the patch extraction (AVX2 clone) and the
# detector and perception modules on top of them, and runs them (ctest) before the fuzzers.
set -euo pipefail
cd "$(dirname "$0")/.."
KERNEL_TESTS=0
if [ "${1:-}" = --with-kernel-tests ]; then KERNEL_TESTS=1; shift; fi
SECONDS_PER_TARGET=${1:-60}
shift || true
DIR=${FUZZ_BUILD_DIR:-build-fuzz}
# packages and .venv only: the fuzzers need no build/
SETUP_BUILD=0 ./scripts/setup.sh >/dev/null
SITE=$(.venv/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
if [ ! -f "$DIR/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$DIR" -G Ninja -DCMAKE_PREFIX_PATH="$SITE" -DEEBALL_FUZZ=ON \
    -DEEBALL_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
fi
cmake "$DIR" >/dev/null
TARGETS=("$@")
if [ ${#TARGETS[@]} -eq 0 ]; then
  for d in fuzz/corpus/*/; do TARGETS+=("$(basename "$d")"); done
fi
BUILD=("${TARGETS[@]/%/_fuzz}")
KERNEL_TEST_TARGETS=(cnn_parity_test cnn_kernel_test cnn_api_test cnn_model_file_test perception_patches_test
                     frame_bench perception_detector_test perception_modules_test)
KERNEL_TEST_REGEX='^(cnn\.(parity|kernels|api|model_file)|perception\.(patches|detector|modules))'
[ $KERNEL_TESTS = 1 ] && BUILD+=("${KERNEL_TEST_TARGETS[@]}")
ninja -C "$DIR" -j"$(nproc)" "${BUILD[@]}" | { grep -vE '^\[[0-9]+/[0-9]+\]|^ninja: Entering' || true; }
if [ $KERNEL_TESTS = 1 ]; then
  echo "-- the SIMD kernels' tests under ASan + UBSan ($DIR, levels: $(sed -nE 's/^EEBALL_CNN_MAX_LEVEL:STRING=//p' "$DIR/CMakeCache.txt") and below)"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ctest --test-dir "$DIR" --output-on-failure -j"$(nproc)" -R "$KERNEL_TEST_REGEX" --no-tests=error
fi
mkdir -p "$DIR/work"
status=0
printf '%-18s %10s %8s %8s %s\n' target execs cov ft result
for t in "${TARGETS[@]}"; do
  work=$DIR/work/$t
  rm -rf "$work" && mkdir -p "$work" && cp fuzz/corpus/"$t"/* "$work"/ 2>/dev/null || true
  log=$DIR/work/$t.log
  if "$DIR/bin/${t}_fuzz" "$work" -max_total_time="$SECONDS_PER_TARGET" -rss_limit_mb=2048 \
       -max_len=2000000 -artifact_prefix="$DIR/work/$t-" >"$log" 2>&1; then
    result=ok
  else
    result="CRASH (see $log)"
    status=1
  fi
  line=$(grep -E '^#[0-9]+.*(DONE|pulse|NEW|REDUCE|INITED)' "$log" | tail -1 || true)
  execs=$(sed -nE 's/^#([0-9]+).*/\1/p' <<<"$line")
  cov=$(sed -nE 's/.*cov: ([0-9]+).*/\1/p' <<<"$line")
  ft=$(sed -nE 's/.*ft: ([0-9]+).*/\1/p' <<<"$line")
  printf '%-18s %10s %8s %8s %s\n' "$t" "${execs:-?}" "${cov:-?}" "${ft:-?}" "$result"
done
exit $status
