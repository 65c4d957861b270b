"""The shipped networks are not overwritten by accident: every tool that writes a model folder asks
here first. The folder the product loads its networks from (config/models of the data root), when it
holds them, is refused unless the caller passed --force."""
from __future__ import annotations

import sys
from pathlib import Path

from eeball import paths

SHIPPED_FILES = ("ball_stage1.eenn", "ball_stage2.eenn", "ball_ee_cnn.keras")


def is_shipped(folder: Path) -> bool:
    """folder is where the product loads its networks from and already holds them."""
    folder = Path(folder)
    try:
        same = folder.resolve() == paths.models_dir().resolve()
    except OSError:
        same = False
    return same and any((folder / f).exists() for f in SHIPPED_FILES)


def refuse_unless_forced(folder: Path, force: bool, tool: str) -> None:
    """Exit with status 2 and a message when folder holds the shipped networks and force is not set."""
    if force or not is_shipped(folder):
        return
    print(f"{tool}: {folder} holds the shipped networks; refusing to overwrite them "
          f"(write to another folder, or pass --force to replace the shipped networks)", file=sys.stderr)
    sys.exit(2)
