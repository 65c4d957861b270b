#!/usr/bin/env bash
# Plays a log's camera channels into a fresh perception process and checks that
# the percepts are identical to the recorded ones: ./scripts/replay.sh LOG [--json]
set -euo pipefail
cd "$(dirname "$0")/.."
exec .venv/bin/eeball-replay "$@"
