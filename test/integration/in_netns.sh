#!/usr/bin/env bash
# Runs a command in a fresh network namespace whose only interface is loopback,
# with multicast routed over it: LCM udpm traffic of a test never reaches a real
# interface (docs/architecture.md, "Processes"). Needs root (or user namespaces).
set -euo pipefail
if [ "${EEBALL_IN_NETNS:-}" = 1 ]; then
  exec "$@"
fi
exec unshare -n -- bash -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo && EEBALL_IN_NETNS=1 exec "$@"' bash "$@"
