"""C++ <-> Python round trip of every LCM message type, and equal fingerprints
in C++, Python and Java (the jar lcm-spy decodes with)."""
import os
import random
import shutil
import struct
import subprocess
from pathlib import Path

import pytest

from eeball.bus.lcmtypes import spl
from eeball.paths import build_dir

TYPES = ["image_t", "ball_percept_t", "ball_candidate_t", "ball_candidates_t", "timing_t",
         "ball_model_t", "behaviour_status_t", "sim_ground_truth_t"]
BIN = build_dir() / "bin" / "message_roundtrip"

_INT_RANGES = {"int8_t": 7, "int16_t": 15, "int32_t": 31, "int64_t": 63}


def _value(typename, rng):
    if typename in _INT_RANGES:
        bits = _INT_RANGES[typename]
        return rng.randint(-(1 << bits), (1 << bits) - 1)
    if typename == "byte":
        return rng.randint(0, 255)
    if typename == "boolean":
        return rng.random() < 0.5
    if typename == "float":
        return struct.unpack("f", struct.pack("f", rng.uniform(-1e3, 1e3)))[0]  # exactly representable
    if typename == "double":
        return rng.uniform(-1e6, 1e6)
    if typename == "string":
        return "".join(rng.choice("abcXYZ_ 019äö") for _ in range(rng.randint(0, 12)))
    return fill(getattr(spl(), typename.split(".")[-1])(), rng)


def fill(msg, rng):
    """Every field of msg set to a random value; variable arrays get random lengths."""
    lengths = {}
    slots = list(zip(msg.__slots__, msg.__typenames__, msg.__dimensions__))
    for name, typename, dims in slots:  # the length fields first
        if any(isinstance(d, str) and d == name for _, _, ds in slots if ds for d in ds):
            lengths[name] = rng.randint(0, 5)
    for name, typename, dims in slots:
        if name in lengths:
            setattr(msg, name, lengths[name])
        elif dims is None:
            setattr(msg, name, _value(typename, rng))
        else:
            (d,) = dims
            n = lengths[d] if isinstance(d, str) else d
            values = [_value(typename, rng) for _ in range(n)]
            setattr(msg, name, bytes(values) if typename == "byte" else values)
    return msg


def same(a, b):
    if hasattr(a, "__slots__"):
        return all(same(getattr(a, s), getattr(b, s)) for s in a.__slots__)
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    return a == b


@pytest.fixture(scope="module")
def cxx():
    if not BIN.exists():
        pytest.fail(f"{BIN} not built: run ./scripts/setup.sh")
    return str(BIN)


def test_round_trip_every_type(tmp_path, cxx):
    rng = random.Random(7)
    src, back = tmp_path / "py", tmp_path / "cpp"
    src.mkdir()
    back.mkdir()
    for trial in range(20):
        originals = {}
        for t in TYPES:
            msg = fill(getattr(spl(), t)(), rng)
            originals[t] = msg
            (src / f"{t}.bin").write_bytes(msg.encode())
        subprocess.run([cxx, "echo", str(src), str(back)], check=True)
        for t in TYPES:
            data = (back / f"{t}.bin").read_bytes()
            assert data == (src / f"{t}.bin").read_bytes(), f"{t}: C++ re-encoding differs (trial {trial})"
            assert same(getattr(spl(), t).decode(data), originals[t]), t


def test_cpp_encoded_image_fields(tmp_path, cxx):
    path = tmp_path / "image.bin"
    subprocess.run([cxx, "image", str(path)], check=True)
    m = spl().image_t.decode(path.read_bytes())
    assert (m.utime, m.frame_id, m.camera) == (1700000000123456, 4242, spl().image_t.CAMERA_BOTTOM)
    assert (m.width, m.height, m.row_stride, m.pixel_format, m.size) == (4, 2, 8, spl().image_t.FORMAT_YUYV, 16)
    assert (m.fx, m.fy, m.cx, m.cy) == (281.5, 282.25, 160.0, 120.0)
    assert list(m.rotation) == pytest.approx([0.1 * i for i in range(9)])
    assert list(m.translation) == [0.05, -0.01, 0.47]
    assert m.data == bytes(i * 16 + 1 for i in range(16))


def _fingerprints(lines):
    return {name: int(fp) for name, fp in (line.split() for line in lines if line.strip())}


def test_fingerprints_equal_in_cpp_python_java(cxx):
    cpp = _fingerprints(subprocess.run([cxx, "fingerprints"], check=True, capture_output=True, text=True).stdout.splitlines())
    py = {t: struct.unpack(">q", getattr(spl(), t)._get_packed_fingerprint())[0] for t in TYPES}
    assert set(cpp) == set(TYPES)
    assert cpp == py
    java = shutil.which("java")
    jar = build_dir() / "lcmtypes" / "spl_types.jar"
    fp_jar = build_dir() / "test" / "fingerprints.jar"
    if java is None or not jar.exists() or not fp_jar.exists():
        pytest.fail("Java types jar not built (needs a JDK): lcm-spy could not decode the messages")
    import lcm as lcm_module
    lcm_jar = Path(lcm_module.__file__).resolve().parents[1] / "share" / "java" / "lcm.jar"
    cp = os.pathsep.join(str(p) for p in (fp_jar, jar, lcm_jar))
    out = subprocess.run([java, "-cp", cp, "Fingerprints", *TYPES], check=True, capture_output=True, text=True)
    assert _fingerprints(out.stdout.splitlines()) == cpp
