#!/usr/bin/env bash
# check_elf_machine.sh READELF MACHINE BUILD_DIR [MIN]: fails if any program in BUILD_DIR/bin or any of
# the project's static libraries (each object in them) is not an ELF file for MACHINE (readelf's
# "Machine:" field, e.g. AArch64). Registered as ctest build.aarch64_elf in AArch64 builds; MIN is the
# least number of files that must have been checked (default 20: not a pass by accident).
set -euo pipefail
readelf=$1
machine=$2
build=$3
min=${4:-20}
files=()
while IFS= read -r f; do files+=("$f"); done < <(
  find "$build/bin" -maxdepth 1 -type f -perm -u+x; find "$build/src" -name 'libeeball_*.a' 2>/dev/null)
objects=0
for f in "${files[@]}"; do
  # an archive prints one header per object; every one must name the machine
  got=$("$readelf" -h "$f" 2>/dev/null | sed -n 's/^ *Machine: *//p' || true)
  if [ -z "$got" ] || grep -qv -x "$machine" <<<"$got"; then
    echo "$f: not an $machine ELF (readelf: ${got:-no ELF header})"
    exit 1
  fi
  objects=$((objects + $(wc -l <<<"$got")))
done
echo "${#files[@]} programs and libraries ($objects ELF headers), all $machine"
[ "${#files[@]}" -ge "$min" ]
