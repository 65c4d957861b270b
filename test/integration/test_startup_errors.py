"""Bad files: a missing, truncated, corrupt or mismatched model file and
config files with a syntax error, an unknown key, a wrong type or an out-of-range
value. The process must refuse to start with one clear message naming the file
and what was expected, exit non-zero, and never get as far as subscribing."""
import shutil
import subprocess

import pytest

from eeball import paths
from eeball.bus.process import binary

CONFIG = paths.config_dir() / "perception.modules.toml"
MODELS = paths.models_dir()


def run_perception(config_path):
    return subprocess.run([str(binary("perception")), "--config", str(config_path)], capture_output=True,
                          text=True, timeout=30, cwd=paths.root())


def config_with(tmp_path, old, new, name="perception.toml"):
    text = CONFIG.read_text()
    assert old in text
    path = tmp_path / name
    path.write_text(text.replace(old, new))
    return path


def expect_refusal(result, *fragments):
    assert result.returncode == 2, (result.returncode, result.stderr)
    assert "listening" not in result.stderr
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, result.stderr          # one clear message
    for f in fragments:
        assert f in lines[0], (f, lines[0])


def model_variant(tmp_path, name, transform):
    data = bytearray((MODELS / "ball_stage1.eenn").read_bytes())
    path = tmp_path / name
    path.write_bytes(bytes(transform(data)))
    return path


@pytest.mark.parametrize("case", ["missing", "truncated", "corrupt", "swapped"])
def test_bad_model_file(tmp_path, case):
    if case == "missing":
        model = tmp_path / "nothing.eenn"
        expect_msg = "cannot open"
    elif case == "truncated":
        model = model_variant(tmp_path, "trunc.eenn", lambda d: d[:100])
        expect_msg = ""
    elif case == "corrupt":
        def flip(d):
            d[len(d) // 2] ^= 0x5A
            return d
        model = model_variant(tmp_path, "corrupt.eenn", flip)
        expect_msg = ""
    else:  # the stage-2 file where stage 1 belongs
        model = tmp_path / "swapped.eenn"
        shutil.copy(MODELS / "ball_stage2.eenn", model)
        expect_msg = ""
    cfg = config_with(tmp_path, 'stage1Model = "config/models/ball_stage1.eenn"', f'stage1Model = "{model}"')
    r = run_perception(cfg)
    expect_refusal(r, str(model), expect_msg)


@pytest.mark.parametrize("case,old,new,fragments", [
    ("syntax", "queue_capacity = 4", "queue_capacity = = 4", (": syntax error",)),
    ("unknown_key", "useEarlyExit = true", "useEarlyExits = true",
     ("unknown parameter 'useEarlyExits' of module EarlyExitBallDetector",)),
    ("wrong_type", "useEarlyExit = true", 'useEarlyExit = "yes"', ("EarlyExitBallDetector.useEarlyExit must be true or false",)),
    ("out_of_range", "queue_capacity = 4", "queue_capacity = 0", ("process.queue_capacity must be in [1, 1000], got 0",)),
    ("unknown_process_key", "queue_capacity = 4", "queue_capacity = 4\nqueue_capcity = 5", ("unknown setting process.queue_capcity",)),
    ("unknown_module", 'BallPercept = "EarlyExitBallDetector"', 'BallPercept = "EarlyExitDetector"',
     ("unknown module 'EarlyExitDetector'",)),
])
def test_bad_config(tmp_path, case, old, new, fragments):
    cfg = config_with(tmp_path, old, new)
    r = run_perception(cfg)
    expect_refusal(r, str(cfg), *fragments)
    # the line number is named
    assert f"{cfg}:" in r.stderr


def test_missing_config(tmp_path):
    r = run_perception(tmp_path / "none.toml")
    expect_refusal(r, str(tmp_path / "none.toml"), "cannot open config file")


@pytest.mark.parametrize("text,fragment", [("[top]\npitch = 45.0\n", "top.pitch must be in [-20, 20]"),
                                           ("[top]\npitchh = 1.0\n", "unknown key top.pitchh"),
                                           (None, "cannot open config file")])
def test_bad_calibration_file(tmp_path, text, fragment):
    # the robot's camera calibration (CameraMatrixProvider, the default kinematics path)
    calib = tmp_path / "calibration.toml"
    if text is not None:
        calib.write_text(text)
    cfg = config_with(tmp_path, 'calibrationFile = "config/robot/calibration.toml"', f'calibrationFile = "{calib}"')
    expect_refusal(run_perception(cfg), str(calib), fragment)
