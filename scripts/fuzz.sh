#!/usr/bin/env bash
# Runs every libFuzzer target for SECONDS each (default 60), starting from the
# committed seed corpora in fuzz/corpus/<target>; prints executions and the
# coverage reached. Builds them with clang in build-fuzz/ (ASan + UBSan).
#
#   ./scripts/fuzz.sh [SECONDS] [TARGET ...]
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET=${1:-60}
shift || true
./scripts/setup.sh >/dev/null
SITE=$(.venv/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
if [ ! -f build-fuzz/build.ninja ]; then
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_PREFIX_PATH="$SITE" -DEEBALL_FUZZ=ON \
    -DEEBALL_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
fi
cmake build-fuzz >/dev/null
TARGETS=("$@")
if [ ${#TARGETS[@]} -eq 0 ]; then
  for d in fuzz/corpus/*/; do TARGETS+=("$(basename "$d")"); done
fi
ninja -C build-fuzz -j"$(nproc)" "${TARGETS[@]/%/_fuzz}" | { grep -vE '^\[[0-9]+/[0-9]+\]|^ninja: Entering' || true; }
mkdir -p build-fuzz/work
status=0
printf '%-18s %10s %8s %8s %s\n' target execs cov ft result
for t in "${TARGETS[@]}"; do
  work=build-fuzz/work/$t
  rm -rf "$work" && mkdir -p "$work" && cp fuzz/corpus/"$t"/* "$work"/ 2>/dev/null || true
  log=build-fuzz/work/$t.log
  if build-fuzz/bin/${t}_fuzz "$work" -max_total_time="$SECONDS_PER_TARGET" -rss_limit_mb=2048 \
       -max_len=2000000 -artifact_prefix=build-fuzz/work/$t- >"$log" 2>&1; then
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
