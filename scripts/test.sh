#!/usr/bin/env bash
# Every test of the project: set-up (idempotent: packages, .venv, build), the
# ctest suite (C++ tests and the Python LCM integration tests, those using udpm
# inside their own network namespace), then pytest for the Python scripts.
set -euo pipefail
cd "$(dirname "$0")/.."

./scripts/setup.sh

echo "== ctest (build/)"
ctest --test-dir build --output-on-failure -j"$(nproc)"

echo "== pytest (test/python)"
.venv/bin/python -m pytest -q -p no:cacheprovider test/python
