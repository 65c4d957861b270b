"""Where the project's files are: the repository root (configs, shipped models, data,
reports) and the CMake build folder (binaries, generated LCM types).

- root: ``$EEBALL_ROOT``; else the checkout this package is installed from (editable
  install: ``python/eeball`` inside the repository); else the current directory.
- data root (``config/``: process configs and shipped models): ``$EEBALL_DATA_DIR``, as for
  the C++ processes; else, for the package cmake --install put into ``<prefix>/lib/pythonX.Y/
  site-packages``, ``<prefix>/share/eeball``; else the root.
- build dir: ``$EEBALL_BUILD_DIR``; else ``<root>/build``.

Everything is looked up on each call, so the environment variables may change at run time.
"""
from __future__ import annotations

import os
from pathlib import Path

_PACKAGE_ROOT = Path(__file__).resolve().parents[2]   # <repo>/python/eeball/paths.py -> <repo>
# cmake --install: <prefix>/lib/pythonX.Y/site-packages/eeball/paths.py, the data in <prefix>/share/eeball
_UP = Path(__file__).resolve().parents
_INSTALLED_DATA = _UP[4] / "share" / "eeball" if len(_UP) > 4 else None


def _is_checkout(path: Path) -> bool:
    return (path / "pyproject.toml").is_file() and (path / "python" / "eeball").is_dir()


def root() -> Path:
    """The repository root (or whatever folder ``EEBALL_ROOT`` names)."""
    env = os.environ.get("EEBALL_ROOT")
    if env:
        return Path(env).resolve()
    if _is_checkout(_PACKAGE_ROOT):
        return _PACKAGE_ROOT
    return Path.cwd()


def build_dir() -> Path:
    """The CMake build folder: ``$EEBALL_BUILD_DIR``, default ``<root>/build``."""
    env = os.environ.get("EEBALL_BUILD_DIR")
    return Path(env).resolve() if env else root() / "build"


def bin_dir() -> Path:
    """The built process and tool binaries."""
    return build_dir() / "bin"


class NotBuilt(RuntimeError):
    """A program of the build is missing."""


def binary(name: str) -> Path:
    """The built program ``name`` in ``bin_dir()``: the one place the Python package looks for the
    C++ programs (another build folder: ``$EEBALL_BUILD_DIR``). NotBuilt says how to build it."""
    path = bin_dir() / name
    if not path.is_file():
        raise NotBuilt(f"{path} not built: run ./scripts/setup.sh (or: ninja -C {build_dir()} {name}; "
                       f"another build folder: EEBALL_BUILD_DIR)")
    return path


def data_root() -> Path:
    """The folder holding ``config/``: ``$EEBALL_DATA_DIR`` (the C++ processes read the same
    variable), else the root."""
    env = os.environ.get("EEBALL_DATA_DIR")
    if env:
        return Path(env).resolve()
    if not _is_checkout(_PACKAGE_ROOT) and _INSTALLED_DATA is not None and (_INSTALLED_DATA / "config").is_dir():
        return _INSTALLED_DATA  # the package installed by cmake --install, beside its config
    return root()


def config_dir() -> Path:
    """The default process configs (``perception.modules.toml``, ...)."""
    return data_root() / "config"


def pose_in_image_config() -> Path:
    """The perception config that takes each image's camera pose from ``image_t`` (logs and tests whose
    images carry their pose) instead of computing it from ``ROBOT_STATE`` (the default config)."""
    return config_dir() / "perception.pose_in_image.modules.toml"


def models_dir() -> Path:
    """The shipped networks (``config/models``)."""
    return config_dir() / "models"


def reports_dir() -> Path:
    """Reports of the demo, the benchmarks and replays (``reports/``, not in git)."""
    return root() / "reports"


def netns_script() -> Path:
    """The wrapper that runs a command in a private network namespace (loopback only)."""
    return root() / "test" / "integration" / "in_netns.sh"
