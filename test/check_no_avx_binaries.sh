#!/usr/bin/env bash
# check_no_avx_binaries.sh OBJDUMP BUILD_DIR: fails if any program in BUILD_DIR/bin or any of the
# project's static libraries contains an AVX (VEX/EVEX) instruction, i.e. something the NAO V6's
# Atom could not execute. Registered as ctest build.no_avx in builds without the AVX2 level.
set -euo pipefail
objdump=$1
build=$2
files=()
while IFS= read -r f; do files+=("$f"); done < <(
  find "$build/bin" -maxdepth 1 -type f -perm -u+x; find "$build/src" -name 'libeeball_*.a')
sse=0
for f in "${files[@]}"; do
  dis=$("$objdump" -d --no-show-raw-insn "$f")
  bad=$(grep -m3 -E $'\t(v[a-z0-9]+[ \t]|[a-z0-9]+[ \t].*%[yz]mm)' <<<"$dis" || true)
  if [ -n "$bad" ]; then
    echo "$f: AVX instructions, e.g.:"
    echo "$bad"
    exit 1
  fi
  sse=$((sse + $(grep -c -E $'\t(mulps|addps)' <<<"$dis" || true)))
done
echo "${#files[@]} programs and libraries, no AVX/VEX instruction, $sse SSE mulps/addps"
# not a pass by accident: the programs and the engine's SSE kernels must have been there
[ "${#files[@]}" -ge 20 ] && [ "$sse" -ge 100 ]
