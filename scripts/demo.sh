#!/usr/bin/env bash
# The main job on an embedded default: starts the robot processes, streams
# camera images into them over LCM and prints what they report.
#
#   ./scripts/demo.sh [--duration SECONDS] [--host-network] [...]   (see .venv/bin/eeball-demo --help)
#
# By default everything runs in a private network namespace (loopback only), so
# no LCM traffic leaves this process tree; --host-network uses the host's
# loopback multicast instead (then lcm-spy / eeball-listen in another shell see it).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh >/dev/null
if [[ " $* " == *" --host-network "* ]] || [ "${EEBALL_IN_NETNS:-}" = 1 ]; then
  exec .venv/bin/eeball-demo "$@"
fi
if unshare -n true 2>/dev/null; then
  exec test/integration/in_netns.sh .venv/bin/eeball-demo "$@"
fi
echo "demo.sh: cannot create a network namespace (not root?): using the host network" >&2
exec .venv/bin/eeball-demo "$@"
