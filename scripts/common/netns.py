"""Re-running a script inside its own network namespace (loopback only), so
that benchmark and soak traffic never reaches a real interface."""
from __future__ import annotations

import os
import subprocess
import sys

from common.lcmtypes import REPO_ROOT

NETNS = REPO_ROOT / "test" / "integration" / "in_netns.sh"


def ensure_private_network(argv=None) -> None:
    """Re-executes this Python script in a fresh network namespace unless it already runs in one.
    Set EEBALL_IN_NETNS=1 to skip (you then take care that nothing leaves the host)."""
    if os.environ.get("EEBALL_IN_NETNS") == "1":
        return
    args = [str(NETNS), sys.executable, *(argv if argv is not None else sys.argv)]
    sys.exit(subprocess.call(args))
