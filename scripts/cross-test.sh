#!/usr/bin/env bash
# The AArch64 (NEON) cross build, tested under emulation (docs/arm64.md):
#
#   ./scripts/cross-test.sh aarch64 [--json] [--scenes N]
#
#  1. installs what it needs, idempotently: the cross compiler and qemu-user (apt), the default x86 build
#     and .venv (./scripts/setup.sh: the reference side of step 6, lcm-gen and the simulator);
#  2. Debian's arm64 packages of what the build links (OpenCV core/imgproc/imgcodecs/videoio, glib, Cyclone DDS
#     and Fast DDS for the ROS 2 bridge) and
#     their dependencies, downloaded by apt with its own state and extracted into build-aarch64/_deps
#     (nothing is installed on this machine: the arm64 OpenCV cannot sit beside the amd64 one), and
#     the arm64 LCM wheel from PyPI (liblcm, its CMake package);
#  3. builds build-aarch64/ (Release, cmake/aarch64-linux-gnu.cmake: CNN levels scalar + neon);
#  4. checks that every program and library there is an AArch64 ELF;
#  5. runs its ctest suite under qemu-user (the tests that need the build machine's Python talking LCM
#     to the target's programs in a network namespace are skipped, each named with its reason);
#  6. identity: the perception graph (run_perception --detail) of build/ (x86, best level: avx2 where the
#     CPU has it) and of build-aarch64/ (neon, under qemu) on the same simulator frames of both cameras:
#     the same candidates, the same decisions for every candidate, the same percepts, CNN outputs
#     within 1e-5.
# Exit 0 only when ctest has no failure and >= 60 passes, >= 200 frames were compared, nothing differs,
# and the aarch64 build ran the neon level. With --json the last stdout line is one JSON object.
# Timings under emulation mean nothing; only correctness is checked here.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD

usage() { echo "usage: scripts/cross-test.sh aarch64 [--json] [--scenes N]   (N scenes x 2 cameras, default 120)" >&2; exit 2; }
[ "${1:-}" = aarch64 ] || usage
shift
JSON=0
SCENES=120
while [ $# -gt 0 ]; do
  case $1 in
    --json) JSON=1 ;;
    --scenes) [ $# -ge 2 ] || usage; SCENES=$2; shift ;;
    -h|--help) usage ;;
    *) echo "cross-test: unknown argument $1" >&2; usage ;;
  esac
  shift
done
[[ $SCENES =~ ^[0-9]+$ ]] && [ "$SCENES" -ge 1 ] || { echo "cross-test: --scenes must be a positive integer" >&2; exit 2; }

BUILD=${CROSS_BUILD_DIR:-build-aarch64}
DEPS=$ROOT/$BUILD/_deps
TREE=$DEPS/debian-arm64
log() { printf '[cross-test] %s\n' "$*"; }
step_start=$SECONDS
step() { log "$* (+$((SECONDS - step_start)) s)"; }

# --- 1. host packages, the x86 build ------------------------------------------
HOST_PACKAGES=(g++-aarch64-linux-gnu qemu-user binutils cmake ninja-build unzip python3)
missing=()
for p in "${HOST_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  step "installing ${missing[*]}"
  [ "$(id -u)" = 0 ] || { echo "cross-test: need root to apt-get install ${missing[*]}" >&2; exit 1; }
  export DEBIAN_FRONTEND=noninteractive
  apt-get -o DPkg::Lock::Timeout=900 update -qq
  apt-get -o DPkg::Lock::Timeout=900 install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
step "the x86 build (./scripts/setup.sh)"
./scripts/setup.sh >/dev/null
PY=$ROOT/.venv/bin/python

# --- 2. arm64 libraries into build-aarch64/_deps -------------------------------
# what the build links (no dev package of its own: cmake/aarch64-debian/OpenCVConfig.cmake finds OpenCV), and
# the two DDS implementations of the ROS 2 bridge (their IDL compiler is the build machine's idlc)
ARM_PACKAGES=(libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev libglib2.0-0
              cyclonedds-dev libfastrtps-dev)
LCM_VERSION=$(sed -n 's/^lcm==\([0-9.]*\).*/\1/p' requirements.txt)
STAMP="${ARM_PACKAGES[*]} lcm $LCM_VERSION $( (cat /etc/apt/sources.list.d/*.sources /etc/apt/sources.list 2>/dev/null || true) | sha256sum | cut -c1-16)"
mkdir -p "$DEPS"
if [ "$(cat "$DEPS/.stamp" 2>/dev/null || true)" != "$STAMP" ]; then
  step "arm64 packages: ${ARM_PACKAGES[*]} and their dependencies (apt, own state in $BUILD/_deps/apt)"
  A=$DEPS/apt
  rm -rf "$TREE" "$A/lists"
  mkdir -p "$A/lists/partial" "$A/cache/archives/partial" "$A/etc/apt.conf.d" "$A/etc/preferences.d" "$TREE"
  : > "$A/status"
  # the machine's sources and keys; an empty package database of its own, architecture arm64 only
  APT_OPTS=(-o "Dir::State::Lists=$A/lists" -o "Dir::State::status=$A/status" -o "Dir::Cache=$A/cache"
            -o "Dir::Etc::Parts=$A/etc/apt.conf.d" -o "Dir::Etc::PreferencesParts=$A/etc/preferences.d"
            -o "Dir::Etc::Preferences=$A/etc/preferences" -o APT::Architecture=arm64 -o "APT::Architectures::=arm64"
            -o Debug::NoLocking=1 -o APT::Install-Recommends=0)
  apt-get "${APT_OPTS[@]}" update -qq
  apt-get "${APT_OPTS[@]}" install -y -qq --download-only "${ARM_PACKAGES[@]}" >/dev/null
  debs=("$A"/cache/archives/*.deb)
  step "extracting ${#debs[@]} packages into $BUILD/_deps/debian-arm64 (libraries and headers, no /usr/share)"
  for d in "${debs[@]}"; do
    dpkg-deb --fsys-tarfile "$d" | tar -x -C "$TREE" --exclude='./usr/share/*' --exclude='./etc/*' --exclude='./var/*' \
      --exclude='./usr/bin/*' --exclude='./usr/sbin/*' --exclude='./sbin/*' --exclude='./bin/*'
  done
  # some packages' CMake files name their libraries by absolute /usr paths (fastcdr, fastrtps): into the tree
  find "$TREE/usr/lib/aarch64-linux-gnu/cmake" -name '*.cmake' -exec sed -i -e "s#\"/usr/#\"$TREE/usr/#g" \
    -e "s#;/usr/#;$TREE/usr/#g" {} +
  # what the packages' maintainer scripts would do: the alternatives of libblas.so.3 / liblapack.so.3
  for alt in "$TREE"/usr/lib/aarch64-linux-gnu/{blas,lapack}/lib*.so.3; do
    [ -e "$alt" ] && ln -sfn "$(basename "$(dirname "$alt")")/$(basename "$alt")" "$TREE/usr/lib/aarch64-linux-gnu/$(basename "$alt")"
  done
  rm -rf "$A/cache/archives"/*.deb "$A/lists"
  step "LCM $LCM_VERSION for aarch64 (PyPI wheel)"
  rm -rf "$DEPS/wheel" "$DEPS/lcm"
  "$PY" -m pip download -q --no-deps --platform manylinux_2_28_aarch64 --only-binary=:all: "lcm==$LCM_VERSION" -d "$DEPS/wheel"
  unzip -q -o "$DEPS"/wheel/lcm-*.whl 'lib/*' 'include/*' 'bin/lcm-gen' -d "$DEPS/lcm"
  echo "$STAMP" > "$DEPS/.stamp"
fi

# --- 3. the cross build ------------------------------------------------------
# no Java (the lcm-spy jar is the x86 build's); the ROS 2 bridge and its Fast DDS peer on the tree's DDS libraries
step "configuring $BUILD"
cmake -S . -B "$BUILD" -G Ninja --toolchain cmake/aarch64-linux-gnu.cmake -DCMAKE_BUILD_TYPE=Release \
  -DEEBALL_AARCH64_DEPS="$TREE" -Dlcm_DIR="$DEPS/lcm/lib/lcm/cmake" -DEEBALL_HOST_LCM_GEN="$ROOT/.venv/bin/lcm-gen" \
  -DCMAKE_DISABLE_FIND_PACKAGE_Java=ON -DEEBALL_ROS2=ON -DEEBALL_ROS2_FASTDDS=ON >/dev/null
for program in ros2_bridge ros2_cdr_pipe; do
  grep -q "build bin/$program:" "$BUILD/build.ninja" || { echo "cross-test: $program is not configured (DDS not found in the tree)" >&2; exit 1; }
done
step "building $BUILD"
ninja -C "$BUILD" -j"$(nproc)" | { grep -vE '^\[[0-9]+/[0-9]+\]|^ninja: Entering' || true; }

# --- 4. every binary an AArch64 ELF ---------------------------------------------
step "ELF check"
test/check_elf_machine.sh readelf AArch64 "$BUILD"

# --- 5. ctest under qemu-user ---------------------------------------------------
step "ctest under qemu-user ($(qemu-aarch64 --version | head -1))"
JUNIT=$ROOT/$BUILD/cross-ctest.xml
rm -f "$JUNIT"
set +e
QEMU_LD_PREFIX=$TREE ctest --test-dir "$BUILD" -j"$(nproc)" --output-on-failure --output-junit "$JUNIT" > "$BUILD/cross-ctest.log" 2>&1
set -e
grep -E "tests passed|Test +#.*(Failed|Not Run|Exception|Timeout)|\*\*\*" "$BUILD/cross-ctest.log" || true

# --- 6. identity of the two builds' perception graph ----------------------------
IDT=$ROOT/$BUILD/_identity
SIM=$IDT/sim
if [ "$(grep -c . "$SIM/frames.jsonl" 2>/dev/null || echo 0)" -ne $((2 * SCENES)) ]; then
  step "simulator: $SCENES scenes x 2 cameras (seed 8402)"
  rm -rf "$SIM"
  "$PY" -m eeball.sim.simulate --seed 8402 --frames "$SCENES" --out "$SIM" --workers "$(nproc)" --quiet
fi
step "run_perception: x86 ($ROOT/build) and aarch64 under qemu"
build/bin/run_perception --sim "$SIM" --detail --quiet --out "$IDT/x86.jsonl"
QEMU_LD_PREFIX=$TREE qemu-aarch64 "$BUILD/bin/run_perception" --sim "$SIM" --detail --quiet --out "$IDT/aarch64.jsonl"

step "summary"
"$PY" - "$JUNIT" "$IDT/x86.jsonl" "$IDT/aarch64.jsonl" "$JSON" <<'EOF'
import json, sys
import xml.etree.ElementTree as ET

junit, x86_path, arm_path, want_json = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4] == "1"
passed, failed, skipped = [], [], []
for tc in ET.parse(junit).getroot().iter("testcase"):
    name, status = tc.get("name"), tc.get("status")
    if status == "run":
        passed.append(name)
    elif status == "fail":
        failed.append(name)
    else:  # disabled (cross_skipped) or notrun (the test's own skip code)
        sk = tc.find("skipped")
        msg = (sk.get("message") if sk is not None else "") or ""
        if status == "disabled":
            msg = "needs the build machine's Python driving the target's programs over LCM in a network namespace"
        elif msg.startswith("SKIP_RETURN_CODE"):  # the test's own reason: its last line of output
            out = [l for l in (tc.findtext("system-out") or "").splitlines() if l.strip()]
            msg = out[-1] if out else msg
        skipped.append((name, msg.strip().splitlines()[-1] if msg.strip() else status))
for name, why in skipped:
    print(f"skipped: {name}: {why}")
for name in failed:
    print(f"FAILED: {name}")


def read(path):
    lines = [json.loads(l) for l in open(path) if l.strip()]
    return lines[0]["level"], lines[1:]

lx, fx = read(x86_path)
la, fa = read(arm_path)
frames = min(len(fx), len(fa))
percept_mm = decision_mm = cand_mm = 0
cnn_diff = cand_diff = pos_diff = 0.0
for a, b in zip(fx, fa):
    ok_p = a.get("status") == b.get("status") and a.get("seen") == b.get("seen") and a.get("file") == b.get("file")
    if ok_p and a.get("status") not in (None, "unreadable"):
        for k in ("x", "y", "radius"):
            d = abs(a[k] - b[k])
            pos_diff = max(pos_diff, d)
            ok_p = ok_p and d <= 1e-3
        d = abs(a["confidence"] - b["confidence"])
        cnn_diff = max(cnn_diff, d)
        ok_p = ok_p and d <= 1e-5 and a["candidates"] == b["candidates"] and a["tried"] == b["tried"] \
            and a["early_exits"] == b["early_exits"]
    percept_mm += not ok_p
    ca, cb = a.get("cands", []), b.get("cands", [])
    ok_c = len(ca) == len(cb)
    for p, q in zip(ca, cb):
        for u, v in zip(p, q):
            cand_diff = max(cand_diff, abs(u - v))
            ok_c = ok_c and abs(u - v) <= 1e-4
    cand_mm += not ok_c
    da, db = a.get("decisions", []), b.get("decisions", [])
    ok_d = len(da) == len(db)
    for p, q in zip(da, db):
        ok_d = ok_d and p[0] == q[0]
        cnn_diff = max(cnn_diff, abs(p[1] - q[1]), abs(p[2] - q[2]))  # exit confidence, confidence
        pos_diff = max(pos_diff, abs(p[3] - q[3]), abs(p[4] - q[4]))
    decision_mm += not ok_d
frames_ok = len(fx) == len(fa)
if not frames_ok:
    percept_mm += abs(len(fx) - len(fa))
decisions = sum(len(a.get("decisions", [])) for a in fx)
print(f"identity: {frames} frames ({decisions} candidate decisions), x86 level {lx}, aarch64 level {la}: "
      f"{percept_mm} percept, {decision_mm} decision, {cand_mm} candidate mismatches; CNN outputs max |diff| "
      f"{cnn_diff:.3g}, candidate max |diff| {cand_diff:.3g} px, ball position max |diff| {pos_diff:.3g} px")
print(f"ctest: {len(passed)} passed, {len(failed)} failed, {len(skipped)} skipped")
result = {
    "ctest_passed": len(passed), "ctest_failed": len(failed), "ctest_skipped": len(skipped),
    "skipped": {n: w for n, w in skipped}, "failed": failed,
    "identity": {"frames": frames, "decisions": decisions, "percept_mismatches": percept_mm,
                 "decision_mismatches": decision_mm, "candidate_mismatches": cand_mm,
                 "cnn_max_abs_diff": cnn_diff, "candidate_max_abs_diff_px": cand_diff,
                 "ball_position_max_abs_diff_px": pos_diff, "reference_level": lx},
    "level": la,
}
ok = (not failed and len(passed) >= 60 and frames >= 200 and percept_mm == 0 and decision_mm == 0
      and cand_mm == 0 and cnn_diff <= 1e-5 and la == "neon")
print("cross-test: " + ("PASSED" if ok else "FAILED (needs: no ctest failure, >= 60 passed, >= 200 frames, "
                                           "no mismatch, CNN diff <= 1e-5, level neon)"))
if want_json:
    print(json.dumps(result, sort_keys=True))
sys.exit(0 if ok else 1)
EOF
