"""Access to the generated LCM Python types (package ``spl``).

The types are generated from ``messages/*.lcm`` by the CMake build into
``build/lcmtypes/spl``; ``./scripts/setup.sh`` installs that folder into the
environment as the package ``spl``, so every tool uses exactly the types the
C++ code was built with.
"""
from __future__ import annotations

import importlib

_spl = None


def spl():
    """Return the generated ``spl`` package (a clear error when it is not installed)."""
    global _spl
    if _spl is None:
        try:
            _spl = importlib.import_module("spl")
            _spl.image_t  # noqa: B018  (a stale or empty package is as bad as none)
        except (ImportError, AttributeError) as e:
            raise RuntimeError(
                "the generated LCM types (package 'spl') are not installed in this environment: "
                "run ./scripts/setup.sh (it builds them into build/lcmtypes/spl and installs them)") from e
    return _spl
