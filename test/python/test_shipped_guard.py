"""Tools that write a model folder refuse the shipped networks' folder unless told --force:
eeball-make-random-model with no arguments changes nothing in config/models."""
import hashlib
import os
import subprocess
import sys
from pathlib import Path

import pytest

from eeball import paths
from eeball.training.shipped import is_shipped

ROOT = Path(__file__).resolve().parents[2]


def _digests(folder: Path) -> dict:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir()) if p.is_file()}


def _run(*args, cwd=ROOT, env=None):
    return subprocess.run([sys.executable, *args], cwd=cwd, capture_output=True, text=True, env=env, timeout=600)


def test_the_shipped_folder_is_recognised(tmp_path):
    assert is_shipped(paths.models_dir())
    assert not is_shipped(tmp_path)


@pytest.mark.parametrize("tool", [
    ["-m", "eeball.training.make_random_model"],
    ["-m", "eeball.training.export_model", "--keras", "config/models/ball_ee_cnn.keras"],
])
def test_no_arguments_change_nothing_in_config_models(tool):
    before = _digests(paths.models_dir())
    r = _run(*tool)
    assert r.returncode == 2, r.stderr
    assert "shipped networks" in r.stderr and "--force" in r.stderr
    assert _digests(paths.models_dir()) == before


def test_force_writes_where_it_is_told(tmp_path):
    pytest.importorskip("keras")
    # --force is honoured: a copy of the data root whose config/models is "shipped" gets replaced
    data = tmp_path / "data"
    (data / "config" / "models").mkdir(parents=True)
    (data / "config" / "models" / "ball_stage1.eenn").write_bytes(b"old")
    env = dict(os.environ, EEBALL_DATA_DIR=str(data))
    out = data / "config" / "models"
    refused = _run("-m", "eeball.training.make_random_model", "--out", str(out), "--no-peers", env=env)
    assert refused.returncode == 2 and (out / "ball_stage1.eenn").read_bytes() == b"old"
    forced = _run("-m", "eeball.training.make_random_model", "--out", str(out), "--no-peers", "--force", env=env)
    assert forced.returncode == 0, forced.stderr
    assert (out / "ball_stage1.eenn").read_bytes() != b"old" and (out / "ball_ee_cnn.keras").is_file()
