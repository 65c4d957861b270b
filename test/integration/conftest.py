"""Shared fixtures for the integration tests (run by ctest, see CMakeLists.txt)."""
import os
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts"))
sys.path.insert(0, str(Path(__file__).resolve().parent))
os.environ.setdefault("EEBALL_BUILD_DIR", str(REPO / "build"))
