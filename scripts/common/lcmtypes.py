"""Access to the generated LCM Python types (package ``spl``).

The types are generated from ``messages/*.lcm`` by the CMake build into
``build/lcmtypes/spl``; this module puts that folder on ``sys.path`` so that
every script uses exactly the types the C++ code was built with.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]
DEFAULT_LCM_URL = "udpm://239.255.76.67:7667?ttl=0"


def build_dir() -> Path:
    return Path(os.environ.get("EEBALL_BUILD_DIR", REPO_ROOT / "build"))


def ensure_on_path() -> Path:
    types_dir = build_dir() / "lcmtypes"
    if not (types_dir / "spl" / "image_t.py").exists():
        raise RuntimeError(
            f"generated LCM types not found in {types_dir}/spl: run ./scripts/setup.sh "
            "(or set EEBALL_BUILD_DIR to a configured build folder)")
    if str(types_dir) not in sys.path:
        sys.path.insert(0, str(types_dir))
    return types_dir


def spl():
    """Return the generated ``spl`` package."""
    ensure_on_path()
    import spl as _spl  # noqa: PLC0415  (imported after the path is set)
    return _spl
