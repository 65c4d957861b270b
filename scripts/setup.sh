#!/usr/bin/env bash
# Idempotent set-up on a fresh Debian machine (as root): system packages, the
# Python .venv and the build in build/. A second run only re-checks and does
# an incremental (no-op) build.
#
#   ./scripts/setup.sh            # default build (Release; every CNN level, chosen at run time)
#   BUILD_DIR=build-asan CMAKE_ARGS="-DEEBALL_SANITIZE=ON" ./scripts/setup.sh
#   BUILD_DIR=build-nao CMAKE_ARGS="--toolchain cmake/nao-v6.cmake" ./scripts/setup.sh   # NAO V6, no AVX
#   SETUP_BUILD=0 ./scripts/setup.sh   # packages and .venv only (scripts/fuzz.sh: its own build)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
BUILD_DIR=${BUILD_DIR:-build}
CMAKE_ARGS=${CMAKE_ARGS:-}

log() { printf '[setup] %s\n' "$*"; }

# --- 1. System packages: only what is missing -------------------------------
APT_PACKAGES=(cmake ninja-build g++ pkg-config libopencv-dev libeigen3-dev libglib2.0-0
              libglib2.0-dev libtomlplusplus-dev nlohmann-json3-dev libcli11-dev default-jdk-headless
              iproute2 util-linux clang libclang-rt-14-dev python3-venv python3-dev
              cyclonedds-dev cyclonedds-tools libfastrtps-dev)   # the ROS 2 bridge and its Fast DDS peer
missing=()
for p in "${APT_PACKAGES[@]}"; do
  # A JDK or a Python venv module that came with the machine (not from apt) is fine too.
  [ "$p" = default-jdk-headless ] && command -v javac >/dev/null 2>&1 && continue
  [ "$p" = python3-venv ] && python3 -m venv --help >/dev/null 2>&1 && continue
  # the Python headers eeball.native is built against: those of the python3 that makes .venv
  [ "$p" = python3-dev ] && python3 -c 'import os, sysconfig, sys; sys.exit(not os.path.isfile(os.path.join(sysconfig.get_paths()["include"], "Python.h")))' 2>/dev/null && continue
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  log "installing system packages: ${missing[*]}"
  if [ "$(id -u)" != 0 ]; then
    echo "setup.sh: need root to apt-get install ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
else
  log "system packages: all present"
fi

# --- 2. Python environment ---------------------------------------------------
if [ ! -x .venv/bin/python ]; then
  log "creating .venv"
  python3 -m venv .venv
fi
REQ_HASH=$(sha256sum requirements.txt | cut -d' ' -f1)
if [ "$(cat .venv/.requirements.sha256 2>/dev/null || true)" != "$REQ_HASH" ]; then
  log "installing requirements.txt into .venv"
  .venv/bin/python -m pip install -q --upgrade pip
  .venv/bin/python -m pip install -q -r requirements.txt
  echo "$REQ_HASH" > .venv/.requirements.sha256
else
  log ".venv: up to date"
fi
# The project's Python package (python/eeball, pyproject.toml), editable: code changes need no
# re-install, a changed pyproject.toml (entry points) does. Its dependencies are requirements.txt.
PKG_HASH=$(sha256sum pyproject.toml | cut -d' ' -f1)
PKG_AT=$(.venv/bin/python -c 'import eeball, pathlib; print(pathlib.Path(eeball.__file__).resolve().parent)' 2>/dev/null || true)
if [ "$(cat .venv/.eeball.sha256 2>/dev/null || true)" != "$PKG_HASH" ] || [ "$PKG_AT" != "$ROOT/python/eeball" ]; then
  log "installing the eeball package into .venv (editable)"
  .venv/bin/python -m pip install -q --no-deps --no-build-isolation -e .
  echo "$PKG_HASH" > .venv/.eeball.sha256
else
  log "eeball package: up to date"
fi

if [ "${SETUP_BUILD:-1}" = 0 ]; then
  log "done: packages and .venv (SETUP_BUILD=0: no build)"
  exit 0
fi

# --- 3. Configure and build ---------------------------------------------------
SITE=$(.venv/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  log "configuring $BUILD_DIR"
  # shellcheck disable=SC2086
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_PREFIX_PATH="$SITE" $CMAKE_ARGS >/dev/null
fi
cmake "$BUILD_DIR" >/dev/null
log "building $BUILD_DIR"
# progress lines hidden; errors and warnings shown; the pipeline fails if ninja does
ninja -C "$BUILD_DIR" -j"$(nproc)" | { grep -vE '^\[[0-9]+/[0-9]+\]|^ninja: Entering' || true; }
log "done: binaries in $ROOT/$BUILD_DIR/bin, LCM types in $ROOT/$BUILD_DIR/lcmtypes"

# --- 4. Generated LCM Python types: the installed package `spl` ---------------
# The build generates spl/ from messages/*.lcm into $BUILD_DIR/lcmtypes; a small pyproject next
# to it makes it a package, installed (copied) into .venv, again whenever the generated sources change.
SPL_SRC="$BUILD_DIR/lcmtypes"
SPL_HASH=$(cat "$SPL_SRC"/spl/*.py | sha256sum | cut -d' ' -f1)
if [ "$(cat .venv/.spl.sha256 2>/dev/null || true)" != "$SPL_HASH" ] || ! .venv/bin/python -c 'import spl.image_t' 2>/dev/null; then
  log "installing the generated LCM types (package spl) into .venv"
  cat > "$SPL_SRC/pyproject.toml" <<'EOF'
# written by scripts/setup.sh: the generated LCM Python types as an installable package
[build-system]
requires = ["setuptools>=70.1"]
build-backend = "setuptools.build_meta"

[project]
name = "eeball-spl-types"
version = "0.0.0"
description = "LCM Python types of the eeball messages (generated from messages/*.lcm)"

[tool.setuptools]
packages = ["spl"]
EOF
  .venv/bin/python -m pip install -q --no-deps --no-build-isolation --force-reinstall "$SPL_SRC"
  echo "$SPL_HASH" > .venv/.spl.sha256
else
  log "LCM types (package spl): up to date"
fi
