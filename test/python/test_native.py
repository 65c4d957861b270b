"""eeball.native, the bindings of the C++ code: the same outputs as the C++ tools on the same inputs
(cnn_infer, extract_candidates, camera_matrix), the simulator's own Python versions (YUYV packer,
kinematics) against them, and a clear Python exception for bad input."""
from __future__ import annotations

import json
import math
import subprocess

import numpy as np
import pytest

from eeball import native, paths
from eeball.native import frames as NF

MODELS = paths.models_dir()


def tool(name):
    exe = paths.bin_dir() / name
    assert exe.is_file(), f"{exe} not built: ./scripts/setup.sh builds it"
    return exe


@pytest.fixture(scope="module")
def sim_folder(tmp_path_factory):
    out = tmp_path_factory.mktemp("native_sim")
    r = subprocess.run([str(paths.root() / ".venv" / "bin" / "eeball-simulate"), "--seed", "23", "--frames", "6",
                        "--out", str(out), "--quiet"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return out


@pytest.fixture(scope="module")
def cpp_candidates(sim_folder, tmp_path_factory):
    out = tmp_path_factory.mktemp("native_cand")
    r = subprocess.run([str(tool("extract_candidates")), "--sim", str(sim_folder), "--out", str(out), "--quiet"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    records = [json.loads(line) for line in (out / "candidates.jsonl").read_text().splitlines() if line.strip()]
    return records, np.fromfile(out / "patches.u8", np.uint8).reshape(-1, 32, 32, 3)


# ----------------------------------------------------------------------------- CNN engine

def test_network_matches_cnn_infer_bit_for_bit(tmp_path, cpp_candidates):
    rng = np.random.default_rng(3)
    patches = np.concatenate([cpp_candidates[1], rng.integers(0, 256, (64, 32, 32, 3), dtype=np.uint8)])
    net = native.network(MODELS)
    for level in native.cnn_levels():
        pin, pout = tmp_path / "p.u8", tmp_path / "o.f32"
        patches.tofile(pin)
        r = subprocess.run([str(tool("cnn_infer")), str(MODELS / "ball_stage1.eenn"), str(MODELS / "ball_stage2.eenn"),
                            str(pin), str(pout), "--level", level], capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stderr
        cpp = np.fromfile(pout, np.float32).reshape(-1, 4)
        info = json.loads(r.stdout.strip().splitlines()[-1])
        e, c, xy = net.with_level(level).infer(patches)
        assert e.dtype == np.float32 and c.shape == (len(patches),) and xy.shape == (len(patches), 2)
        np.testing.assert_array_equal(np.column_stack([e, c, xy]), cpp, err_msg=level)
        assert net.exit_threshold == pytest.approx(info["exit_threshold"], rel=1e-7)
        assert net.accept_threshold == pytest.approx(info["accept_threshold"], rel=1e-7)
    assert net.level == native.best_cnn_level() and "scalar" in native.cnn_levels()


def test_network_full_pass_and_timing():
    rng = np.random.default_rng(4)
    patches = rng.integers(0, 256, (20, 32, 32, 3), dtype=np.uint8)
    net = native.network(MODELS, "scalar")
    c, xy = net.full(patches)
    _, c2, xy2 = net.infer(patches)
    # the full pass is the same network without the exit head (its own summation order)
    np.testing.assert_allclose(c, c2, atol=1e-5)
    np.testing.assert_allclose(xy, xy2, atol=1e-3)
    t = net.time_stages(patches, repeat=2)
    assert t["n"] == 20 and t["level"] == "scalar" and t["repeat"] == 2
    assert t["stage1_us"] > 0 and t["stage2_us"] > 0 and t["full_us"] > 0
    # a non-contiguous view gives the same result as its copy
    view = np.ascontiguousarray(patches[:, :, ::-1])[:, :, ::-1]
    np.testing.assert_array_equal(net.infer(patches[::2])[1], net.infer(np.ascontiguousarray(patches[::2]))[1])
    np.testing.assert_array_equal(net.infer(view)[1], c2)
    assert net.infer(np.zeros((0, 32, 32, 3), np.uint8))[0].shape == (0,)


def test_network_bad_input_raises():
    net = native.network(MODELS)
    with pytest.raises(TypeError, match="dtype uint8"):
        net.infer(np.zeros((2, 32, 32, 3), np.float32))
    with pytest.raises(ValueError, match=r"\(N, 32, 32, 3\).*\(2, 32, 32\)"):
        net.infer(np.zeros((2, 32, 32), np.uint8))
    with pytest.raises(ValueError, match="shape"):
        net.infer(np.zeros((2, 16, 16, 3), np.uint8))
    with pytest.raises(TypeError, match="numpy array"):
        net.infer([[1, 2, 3]])
    with pytest.raises(ValueError, match="repeat"):
        net.time_stages(np.zeros((1, 32, 32, 3), np.uint8), repeat=0)
    with pytest.raises(ValueError, match="unknown CNN level"):
        native.network(MODELS, "neon9")
    with pytest.raises(native.ModelError, match="nothing.eenn"):
        native.BallNetwork("/nonexistent/nothing.eenn", str(MODELS / "ball_stage2.eenn"))
    with pytest.raises(native.ModelError):  # stage 2 given as stage 1
        native.BallNetwork(str(MODELS / "ball_stage2.eenn"), str(MODELS / "ball_stage2.eenn"))


# ----------------------------------------------------------------------------- images and patches

def test_yuyv_of_the_simulator_matches_the_cpp_conversion():
    """The simulator keeps its own YUYV packer (eeball.sim.yuv, it publishes images): the same bytes."""
    from eeball.sim import yuv
    rng = np.random.default_rng(5)
    rgb = rng.integers(0, 256, (48, 64, 3), dtype=np.uint8)
    ours = native.Image.from_bgr(np.ascontiguousarray(rgb[..., ::-1]))
    assert (ours.width, ours.height) == (64, 48)
    np.testing.assert_array_equal(ours.yuyv.reshape(-1), yuv.rgb_to_yuyv(rgb).reshape(-1))
    np.testing.assert_array_equal(native.Image.from_yuyv(ours.yuyv).yuyv, ours.yuyv)
    assert ours.rgb().shape == (48, 64, 3)


def test_image_bad_input_raises(tmp_path):
    with pytest.raises(ValueError, match="even"):
        native.Image.from_bgr(np.zeros((4, 5, 3), np.uint8))
    with pytest.raises(TypeError, match="dtype uint8"):
        native.Image.from_bgr(np.zeros((4, 4, 3), np.float64))
    with pytest.raises(ValueError, match=r"\(H, W, 3\)"):
        native.Image.from_bgr(np.zeros((4, 4), np.uint8))
    with pytest.raises(ValueError, match="cannot read"):
        native.Image.read(str(tmp_path / "missing.png"))


def test_patch_extractor_matches_extract_candidates(sim_folder, cpp_candidates):
    records, patches = cpp_candidates
    ex = native.PatchExtractor()
    checked = 0
    for rec in records:
        if not rec["candidates"]:
            continue
        img = native.Image.read(rec["file"])
        boxes = np.array([c["box"] for c in rec["candidates"]])
        np.testing.assert_array_equal(ex.boxes([[c["x"], c["y"], c["radius"]] for c in rec["candidates"]]), boxes)
        cut = ex.cut(img, boxes)
        np.testing.assert_array_equal(cut, patches[[c["patch"] for c in rec["candidates"]]])
        checked += len(boxes)
    assert checked > 20
    # the rounding of the boxes: side round(3 r) >= 6, origin round(centre - side / 2), halves away from 0
    assert ex.box(100.0, 50.0, 10.0) == (85, 35, 30)
    assert ex.box(10.2, 10.2, 1.0) == (7, 7, 6)
    assert ex.box(-3.0, 4.0, 5.0) == (-11, -4, 15)


def test_patch_extractor_fills_outside_and_rejects_bad_boxes():
    bgr = np.zeros((40, 60, 3), np.uint8)
    bgr[:, :, 1] = 200
    img = native.Image.from_bgr(bgr)
    ex = native.PatchExtractor(fill_value=128)
    p = ex.cut(img, [[-32, -32, 64], [5, 5, 32]])
    assert p.shape == (2, 32, 32, 3) and p.dtype == np.uint8
    assert (np.abs(p[0, :15, :15].astype(int) - 128) <= 1).all()       # outside: neutral grey
    assert (np.abs(p[1, ..., 1].astype(int) - 200) <= 2).all()
    with pytest.raises(ValueError, match="whole pixels"):
        ex.cut(img, [[0.5, 0, 32]])
    with pytest.raises(ValueError, match=r"\(K, 3\)"):
        ex.cut(img, [[0, 0]])
    with pytest.raises(ValueError, match="side"):
        ex.cut(img, [[0, 0, 0]])
    with pytest.raises(ValueError, match="patch_scale"):
        native.PatchExtractor(patch_scale=0.1)


# ----------------------------------------------------------------------------- candidate stage

def test_candidate_stage_matches_extract_candidates(sim_folder, cpp_candidates):
    records, patches = cpp_candidates
    ours, our_patches, summary = NF.candidates_of_folder(sim_folder)
    assert len(ours) == len(records) == summary["frames"] == 12
    np.testing.assert_array_equal(our_patches, patches)
    keys = ("file", "frame_id", "utime", "camera", "width", "height", "pose_valid", "field_color",
            "field_boundary_valid", "raw_count", "patch_offset", "candidates", "ground_truth")
    for a, b in zip(ours, records):
        assert {k: a[k] for k in keys} == {k: b[k] for k in keys}
    assert summary["candidates"] == len(patches) > 0


def test_candidate_stage_config_and_pose(sim_folder, tmp_path):
    fr = NF.read_sim_frames(sim_folder, limit=1)[0]
    img = native.Image.read(fr["file"])
    stage = native.CandidateStage()
    r = stage.run(img, fr)
    assert r["pose_valid"] and r["patches"].shape == (len(r["candidates"]), 32, 32, 3)
    # no pose: no candidates from the scan lines' ball size, the frame is still processed
    nopose = stage.run(img, {k: v for k, v in fr.items() if k not in ("rotation", "translation")})
    assert not nopose["pose_valid"]
    cfg = tmp_path / "c.toml"
    cfg.write_text("[parameters.BallCandidateProvider]\nmaxCandidates = 2\n")
    assert len(native.CandidateStage(str(cfg)).run(img, fr)["candidates"]) <= 2
    cfg.write_text("[parameters.BallCandidateProvider]\nnoSuchParameter = 2\n")
    with pytest.raises(Exception, match="noSuchParameter"):
        native.CandidateStage(str(cfg))
    with pytest.raises(ValueError, match="repeat"):
        stage.run(img, fr, 0)


# ----------------------------------------------------------------------------- kinematics

def random_state(rng):
    j = rng.uniform(-0.3, 0.3, len(native.JOINT_NAMES))
    return native.RobotState(j, torso_roll=rng.uniform(-0.1, 0.1), torso_pitch=rng.uniform(-0.15, 0.25),
                             support=["left", "right", "both"][int(rng.integers(0, 3))])


def test_kinematics_matches_camera_matrix_and_the_simulator(tmp_path):
    from eeball.sim import kinematics as K
    rng = np.random.default_rng(16)
    worst = 0.0
    for i in range(12):
        s = random_state(rng)
        named = {"joints": {n: float(v) for n, v in zip(native.JOINT_NAMES, s.joints) if n in K.J},
                 "imu": {"roll": s.torso_roll, "pitch": s.torso_pitch}, "support": s.support}
        f = tmp_path / f"s{i}.json"
        f.write_text(json.dumps(named))
        r = subprocess.run([str(tool("camera_matrix")), "--state", str(f), "--json"], capture_output=True, text=True,
                           timeout=30)
        assert r.returncode == 0, r.stderr
        cpp = json.loads(r.stdout)
        state = native.RobotState.from_json(named)
        sim_state = K.RobotState.from_dict(named)
        for cam, name in ((0, "top"), (1, "bottom")):
            R, t = native.camera_to_ground(state, name)
            np.testing.assert_allclose(R, cpp[name]["rotation"], atol=1e-9)
            np.testing.assert_allclose(t, cpp[name]["translation"], atol=1e-9)
            # the simulator's own chain (it renders the frames): within 2 mm and 0.1 degree
            Rs, ts = K.camera_to_ground(sim_state, cam)
            worst = max(worst, float(np.linalg.norm(np.asarray(ts) - t)))
            cos = (np.trace(np.asarray(Rs).T @ R) - 1) / 2
            assert math.degrees(math.acos(min(1.0, max(-1.0, cos)))) <= 0.1
    assert worst <= 0.002


def test_robot_state_decode_and_bad_input():
    from eeball.bus.lcmtypes import spl
    m = spl().robot_state_t()
    m.utime, m.joints = 1_000_000, [0.1] * len(native.JOINT_NAMES)
    m.support_foot = m.SUPPORT_LEFT
    s = native.RobotState.decode(m.encode())
    assert s.utime == 1_000_000 and s.support == "left" and s.finite()
    assert s.joints == pytest.approx([0.1] * 25)
    with pytest.raises(ValueError, match="bytes"):
        native.RobotState.decode(m.encode()[:-1])
    with pytest.raises(ValueError, match="joints"):
        native.RobotState(np.zeros(24))
    with pytest.raises(ValueError, match="support"):
        native.RobotState(support="neither")
    with pytest.raises(ValueError, match="camera"):
        native.camera_to_ground(native.RobotState(), "side")
    with pytest.raises(RuntimeError, match="unknown joint"):
        native.RobotState.from_json({"joints": {"Tail": 1.0}})
    nan = native.RobotState(np.full(25, math.nan))
    assert not nan.finite()


def test_robot_state_decode_follows_the_processes_rule():
    from eeball.bus.lcmtypes import spl
    m = spl().robot_state_t()
    m.support_foot = m.SUPPORT_BOTH
    m.utime = 0
    with pytest.raises(ValueError, match="implausible"):
        native.RobotState.decode(m.encode())
    m.utime, m.odometry_x = 5, 2e4
    with pytest.raises(ValueError, match="implausible"):
        native.RobotState.decode(m.encode())
    m.odometry_x, m.torso_pitch = 0.0, math.inf
    assert not native.RobotState.decode(m.encode()).finite()   # kept, and invalid
    m.torso_pitch, m.support_foot = 0.0, 7
    with pytest.raises(ValueError, match="support_foot"):
        native.RobotState.decode(m.encode())


def test_candidate_stage_on_nv12_files_matches_extract_candidates(tmp_path):
    """A simulator folder of raw NV12 files (eeball-simulate --pixel-format nv12): the same records
    and patches as extract_candidates."""
    sim = tmp_path / "sim"
    r = subprocess.run([str(paths.root() / ".venv" / "bin" / "eeball-simulate"), "--seed", "24", "--frames", "3",
                        "--out", str(sim), "--pixel-format", "nv12", "--quiet"], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "cand"
    r = subprocess.run([str(tool("extract_candidates")), "--sim", str(sim), "--out", str(out), "--quiet"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    records = [json.loads(line) for line in (out / "candidates.jsonl").read_text().splitlines() if line.strip()]
    patches = np.fromfile(out / "patches.u8", np.uint8).reshape(-1, 32, 32, 3)
    ours, our_patches, _ = NF.candidates_of_folder(sim)
    assert len(ours) == len(records) == 6 and len(patches) > 0
    assert native.Image.load(NF.read_sim_frames(sim, 1)[0]).layout == "nv12"
    np.testing.assert_array_equal(our_patches, patches)
    for a, b in zip(ours, records):
        assert (a["candidates"], a["pose_valid"], a["field_color"]) == (b["candidates"], b["pose_valid"], b["field_color"])
    with pytest.raises(ValueError, match="cannot load"):
        native.Image.load({"file": str(sim / "nothing.nv12"), "pixel_format": "nv12", "width": 64, "height": 48})


def test_one_ball_specification():
    """config/ball.toml is the ball's one home: the simulator and the C++ modules' defaults."""
    import re
    import tomllib
    from eeball.sim.objects import BALL_RADIUS
    with open(paths.config_dir() / "ball.toml", "rb") as f:
        radius = tomllib.load(f)["radius"]
    assert BALL_RADIUS == radius
    found = [float(v) for v in re.findall(r"ballRadius\W+([0-9.]+)", native.CandidateStage().describe())]
    assert len(found) == 2 and found == pytest.approx([radius, radius], rel=1e-6), found  # scan lines, candidates


def test_nv12_image_cuts_as_its_yuyv_twin():
    """An NV12 image (the Booster K1's layout) and a YUYV image of the same luma and one chroma give the
    same patches; bad planes raise."""
    rng = np.random.default_rng(8)
    y = rng.integers(16, 235, (48, 64), dtype=np.uint8)
    uv = np.empty((24, 32, 2), np.uint8)
    uv[..., 0], uv[..., 1] = 100, 150
    yuyv = np.empty((48, 64, 2), np.uint8)
    yuyv[..., 0] = y
    yuyv[:, 0::2, 1], yuyv[:, 1::2, 1] = 100, 150
    nv = native.Image.from_nv12(y, uv)
    assert nv.layout == "nv12" and (nv.width, nv.height) == (64, 48)
    np.testing.assert_array_equal(nv.yuyv, yuyv)
    ex = native.PatchExtractor()
    boxes = [[-8, -8, 40], [10, 5, 20], [30, 20, 64]]
    np.testing.assert_array_equal(ex.cut(nv, boxes), ex.cut(native.Image.from_yuyv(yuyv), boxes))
    with pytest.raises(ValueError, match="even"):
        native.Image.from_nv12(np.zeros((5, 4), np.uint8), np.zeros((2, 2, 2), np.uint8))
    with pytest.raises(ValueError, match=r"\(H / 2, W / 2, 2\)"):
        native.Image.from_nv12(y, np.zeros((24, 32), np.uint8))
