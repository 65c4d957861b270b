#!/usr/bin/env bash
# Every test of the project: set-up (idempotent: packages, .venv, build), the
# ctest suite (C++ tests and the Python LCM integration tests, those using udpm
# inside their own network namespace), pytest for the Python package (test/python),
# the installed package with an out-of-tree consumer (test/consumer), the NAO V6
# build (no AVX anywhere) built with ASan + UBSan and the whole ctest suite on it,
# the AVX2 CNN and patch kernels' tests under ASan + UBSan in the clang fuzzer
# build, a short run of every fuzzer (in that same build), and the AArch64 (NEON)
# cross build with its ctest suite under qemu-user and the identity of its
# perception graph with the x86 build's (scripts/cross-test.sh). Four builds in all.
set -euo pipefail
cd "$(dirname "$0")/.."

# every stage's heading, with the minutes since the start (where CI's time goes)
stage() { printf '== %s [%dm%02ds]\n' "$*" $((SECONDS / 60)) $((SECONDS % 60)); }
trap 'stage done' EXIT

stage "set-up: packages, .venv, the default build (build/)"
./scripts/setup.sh

stage "ctest (build/)"
ctest --test-dir build --output-on-failure -j"$(nproc)"

stage "pytest (test/python)"
.venv/bin/python -m pytest -q -p no:cacheprovider -n 2 --dist loadfile --durations=10 test/python

stage "cmake --install and the out-of-tree consumer (test/consumer) on the installed prefix"
SITE=$(.venv/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"; stage done' EXIT
cmake --install build --prefix "$WORK/prefix" >/dev/null
cmake -S test/consumer -B "$WORK/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$WORK/prefix;$SITE" >/dev/null
ninja -C "$WORK/consumer" | { grep -vE '^\[[0-9]+/[0-9]+\]|^ninja: Entering' || true; }
.venv/bin/eeball-simulate --seed 11 --frames 20 --scenario static --out "$WORK/frames" --quiet
"$WORK/consumer/eeball_consumer" "$WORK/frames" config/models/test_vectors.bin
# the prefix holds what a robot needs, not the laboratory: no test vectors, records or decision files
leftovers=$(find "$WORK/prefix" \( -name 'test_vectors*' -o -name 'records' -o -name 'DECISION*' -o -name 'REPORT*' \
                                   -o -name 'experiments' -o -name '*_manifest.json' \) -print)
if [ -n "$leftovers" ]; then
  echo "install: the prefix holds files that are not for a robot:" >&2; echo "$leftovers" >&2; exit 1
fi
# the installed Python package with its bindings (eeball.native) imports away from the checkout
REPO=$PWD
PYDIR=$(.venv/bin/python -c 'import sys; print("lib/python%d.%d/site-packages" % sys.version_info[:2])')
(cd / && PYTHONPATH="$WORK/prefix/$PYDIR" "$REPO/.venv/bin/python" - "$WORK/prefix" <<'EOF'
import sys
import numpy as np
from eeball import native
assert native.extension_file.startswith(sys.argv[1]), native.extension_file
net = native.network(sys.argv[1] + "/share/eeball/config/models")
print("installed eeball.native:", native.extension_file, net.level, net.infer(np.zeros((2, 32, 32, 3), np.uint8))[1])
EOF
)
# an installed process runs from anywhere with the installed config and models
(cd / && "$WORK/prefix/bin/perception" --print-graph > "$WORK/graph.txt")
grep "module graph from $WORK/prefix/share/eeball/config/" "$WORK/graph.txt"
# two robots with different calibrations run from one installation (docs/configuration.md): each
# robot's overlay of the calibration and of the perception graph, chosen with --robot
DATA="$WORK/prefix/share/eeball/config"
mkdir -p "$DATA/robots/nao-a/robot" "$DATA/robots/nao-b/robot"
printf '[top]\npitch = 2.0\n' > "$DATA/robots/nao-a/robot/calibration.toml"
printf '[top]\npitch = -1.0\n' > "$DATA/robots/nao-b/robot/calibration.toml"
printf '[parameters.CameraMatrixProvider]\nmaxStateAgeUs = 25000\n' > "$DATA/robots/nao-b/perception.modules.toml"
echo '{"joints": {"HeadPitch": 0.1}}' > "$WORK/state.json"
A=$(cd / && "$WORK/prefix/bin/camera_matrix" --robot nao-a --state "$WORK/state.json" --json)
B=$(cd / && "$WORK/prefix/bin/camera_matrix" --robot nao-b --state "$WORK/state.json" --json)
[ -n "$A" ] && [ "$A" != "$B" ] || { echo "nao-a and nao-b gave the same camera matrix: $A" >&2; exit 1; }
(cd / && "$WORK/prefix/bin/perception" --robot nao-b --print-graph > "$WORK/graph_b.txt")
grep "param maxStateAgeUs = 25000 .*set in $DATA/robots/nao-b/perception.modules.toml:2:17" "$WORK/graph_b.txt"

stage "NAO V6 build under ASan + UBSan (build-nao-asan/: cmake/nao-v6.cmake, Silvermont, CNN levels scalar + sse42, -O1 -g1) and the whole ctest suite on it, build.no_avx included"
# The ROS 2 bridge is left out here: the NAO speaks LCM only, and the DDS libraries (not built with the
# sanitizers) hold allocations past exit that LeakSanitizer would report as the project's; the bridge's
# decoding is fuzzed under ASan in build-fuzz/, its tests run in build/.
BUILD_DIR=build-nao-asan CMAKE_ARGS="--toolchain cmake/nao-v6.cmake -DEEBALL_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEEBALL_ROS2=OFF -DEEBALL_ROS2_FASTDDS=OFF" \
  ./scripts/setup.sh
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir build-nao-asan --output-on-failure -j"$(nproc)"

stage "clang ASan + UBSan build with every CNN level (build-fuzz/): the AVX2 kernels' tests, then every fuzzer ${EEBALL_FUZZ_SECONDS:-10} s (./scripts/fuzz.sh for longer runs)"
./scripts/fuzz.sh --with-kernel-tests "${EEBALL_FUZZ_SECONDS:-10}"

stage "AArch64 cross build (build-aarch64/: cmake/aarch64-linux-gnu.cmake, CNN levels scalar + neon), its ctest suite under qemu-user, and the perception graph of build/ and build-aarch64/ on the same 240 simulator frames (./scripts/cross-test.sh aarch64)"
./scripts/cross-test.sh aarch64 --json
