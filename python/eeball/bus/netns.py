"""Re-running a tool inside its own network namespace (loopback only), so
that benchmark and soak traffic never reaches a real interface."""
from __future__ import annotations

import os
import subprocess
import sys

from eeball import paths


def ensure_private_network(module: str, argv=None) -> None:
    """Re-executes ``python -m module ARGV`` in a fresh network namespace unless this
    process already runs in one (argv: the tool's arguments, default ``sys.argv[1:]``).
    Set EEBALL_IN_NETNS=1 to skip (you then take care that nothing leaves the host)."""
    if os.environ.get("EEBALL_IN_NETNS") == "1":
        return
    args = [str(paths.netns_script()), sys.executable, "-m", module,
            *(argv if argv is not None else sys.argv[1:])]
    sys.exit(subprocess.call(args))
