"""Tests of the scene simulator (eeball.sim, eeball-simulate)."""
from __future__ import annotations

import json
import math
import subprocess
import sys

import cv2
import numpy as np
import pytest

from eeball import sim
from eeball.sim import yuv
from eeball.sim.camera import (BOTTOM_CAMERA_TILT, CAMERA_BOTTOM, CAMERA_TOP, TOP_CAMERA_TILT, BodyPose,
                               make_view)
from eeball.sim.objects import BALL_RADIUS, Robot, ball_pattern
from eeball.sim.render import Renderer
from eeball.sim.scenarios import Scenario
from eeball.sim.scene import Ball, Scene

RENDER = Renderer()


def scene(ball=None, robots=(), pose=(-2.0, 0.5, 0.0), pitch_deg=15.0, yaw_deg=0.0):
    s = Scene(robot_pose=pose, body=BodyPose(head_pitch=math.radians(pitch_deg),
                                             head_yaw=math.radians(yaw_deg)))
    s.ball = ball
    s.robots = list(robots)
    return s


def at(pose, x, y):
    """Robot-relative (x, y) -> field coordinates."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return pose[0] + c * x - s * y, pose[1] + s * x + c * y


def clean(s, camera=CAMERA_TOP):
    return RENDER.render(s, camera, np.random.default_rng(0), clean=True)


def project(fields, p_robot):
    """The contract's projection (messages/image_t.lcm), from the image_t fields only."""
    R = np.array(fields["rotation"]).reshape(3, 3)
    t = np.array(fields["translation"])
    x, y, z = R.T @ (np.asarray(p_robot) - t)
    return fields["cx"] - fields["fx"] * y / x, fields["cy"] - fields["fy"] * z / x


# ----------------------------------------------------------------------------- geometry

def test_intrinsics_from_opening_angles():
    for cam, (w, h) in ((CAMERA_TOP, (640, 480)), (CAMERA_BOTTOM, (320, 240))):
        f = make_view(BodyPose(), cam).image_fields()
        assert (f["width"], f["height"], f["cx"], f["cy"]) == (w, h, w / 2, h / 2)
        assert 2 * math.degrees(math.atan(w / 2 / f["fx"])) == pytest.approx(56.3, abs=1e-6)
        assert 2 * math.degrees(math.atan(h / 2 / f["fy"])) == pytest.approx(43.7, abs=1e-6)


def test_camera_pose_kinematics():
    body = BodyPose(torso_height=0.31)
    top, bot = make_view(body, CAMERA_TOP), make_view(body, CAMERA_BOTTOM)
    assert 0.45 < top.t[2] < 0.52
    assert top.t[2] - bot.t[2] == pytest.approx(0.0459, abs=1e-3)
    # optical axes tilted down by the camera tilts (head pitch 0)
    for v, tilt in ((top, TOP_CAMERA_TILT), (bot, BOTTOM_CAMERA_TILT)):
        axis = v.R[:, 0]
        assert math.asin(-axis[2]) == pytest.approx(tilt, abs=1e-9)
    # rotation is orthonormal, yaw turns the view left
    yawed = make_view(BodyPose(head_yaw=0.5), CAMERA_TOP)
    assert np.allclose(yawed.R.T @ yawed.R, np.eye(3))
    assert math.atan2(yawed.R[1, 0], yawed.R[0, 0]) == pytest.approx(0.5)


def test_ground_point_projection_matches_contract_and_back_projection():
    body = BodyPose(torso_height=0.3, torso_pitch=0.05, torso_roll=-0.02, head_yaw=0.3,
                    head_pitch=0.25)
    v = make_view(body, CAMERA_TOP, robot_pose=(1.0, -0.5, 0.7))
    p = np.array([1.7, 0.6, 0.0])
    u, w = v.project_robot(p)
    assert (u, w) == pytest.approx(project(v.image_fields(), p), abs=1e-9)
    assert 0 <= u < 640 and 0 <= w < 480
    assert v.pixel_to_ground_robot(u, w) == pytest.approx(p, abs=1e-9)
    # a point straight ahead at camera height lies on the row the camera tilt predicts
    v0 = make_view(BodyPose(), CAMERA_TOP)
    q = v0.t + np.array([3.0, 0.0, 0.0])
    uq, vq = v0.project_robot(q)
    assert uq == pytest.approx(320.0, abs=1e-6)
    assert vq == pytest.approx(240 - v0.intr.fy * math.tan(TOP_CAMERA_TILT), abs=1e-6)  # above centre


def test_rendered_field_line_lies_where_projected():
    """The halfway line (x = 0) seen from 1 m behind it: bright where the model projects it."""
    s = scene(pose=(-1.0, 0.2, 0.0), pitch_deg=20.0)
    f = clean(s)
    grey = cv2.cvtColor(f.rgb, cv2.COLOR_RGB2GRAY).astype(float)
    hits = 0
    for y in np.linspace(-0.6, 0.6, 9):
        u, v = project(f.fields, np.array([1.0, y - 0.2, 0.0]))
        if not (5 <= u < 635 and 15 <= v < 465):
            continue
        i, j = int(u), int(v)
        on = grey[j, i]
        off = max(grey[j - 25, i], grey[j + 25, i])
        assert on > off + 40, (u, v, on, off)
        hits += 1
    assert hits >= 5


def test_rendered_ball_centre_equals_ground_truth():
    """Centroid of the rendered ball (image difference with and without it, flat light so
    that both edges have the same contrast) = the projected 3D centre, within 0.5 px.
    (Close to the camera and far off-axis the silhouette centroid moves away from the
    projected centre by perspective; these positions keep that below 0.1 px.)"""
    pose = (-2.0, 0.5, 0.0)
    for cam, (bx, by) in ((CAMERA_TOP, (1.8, 0.35)), (CAMERA_TOP, (3.5, -0.8)),
                          (CAMERA_BOTTOM, (0.36, -0.03))):
        shots = []
        for ball in (Ball(*at(pose, bx, by)), None):
            s = scene(ball, pose=pose)
            s.lighting.ambient, s.lighting.diffuse = 1.0, 0.0
            shots.append(clean(s, cam))
        with_ball, without = shots
        diff = np.abs(with_ball.rgb.astype(int) - without.rgb.astype(int)).sum(2)
        mask = diff > 30
        jj, ii = np.nonzero(mask)
        centroid = (ii.mean() + 0.5, jj.mean() + 0.5)   # pixel centres
        gt = with_ball.gt
        assert gt["ball_visible"] and gt["visibility"] == 1.0 and not gt["concealed"]
        assert centroid[0] == pytest.approx(gt["center"][0], abs=0.5)
        assert centroid[1] == pytest.approx(gt["center"][1], abs=0.5)
        # radius: the silhouette area (the renderer's coverage; the thresholded mask is
        # a little larger because of the anti-aliased rim)
        assert math.sqrt(with_ball.ball_alpha.sum() / math.pi) == pytest.approx(gt["radius"], rel=0.06)
        assert math.sqrt(mask.sum() / math.pi) == pytest.approx(gt["radius"], rel=0.08, abs=1.2)
        # the ground truth's ball position relative to the robot
        assert gt["ball_robot"] == pytest.approx([bx, by], abs=1e-9)
        x0, y0, x1, y1 = gt["bbox"]
        assert ii.min() >= math.floor(x0) - 1 and ii.max() <= math.ceil(x1) + 1
        assert jj.min() >= math.floor(y0) - 1 and jj.max() <= math.ceil(y1) + 1
        assert ii.min() <= x0 + 1.5 and ii.max() >= x1 - 2.5


def test_ball_pattern_is_truncated_icosahedron():
    rng = np.random.default_rng(1)
    p = rng.standard_normal((100_000, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    frac = ball_pattern(p).mean()
    assert 0.25 < frac < 0.31          # 12 pentagons cover ~28 % of a football
    from eeball.sim.objects import PENTAGON_CENTRES
    assert ball_pattern(PENTAGON_CENTRES).all()
        # hexagon centres (the icosahedron's face centres) are white
    from eeball.sim.objects import _icosahedron
    v = _icosahedron()
    faces = [(i, j, k) for i in range(12) for j in range(i + 1, 12) for k in range(j + 1, 12)
             if min(v[i] @ v[j], v[j] @ v[k], v[i] @ v[k]) > 0.4]
    assert len(faces) == 20
    centres = np.array([v[list(f)].sum(0) for f in faces])
    centres /= np.linalg.norm(centres, axis=1, keepdims=True)
    assert not ball_pattern(centres).any()


# ----------------------------------------------------------------------------- labels

def test_visibility_fully_visible_and_no_ball():
    pose = (-2.0, 0.5, 0.0)
    f = clean(scene(Ball(*at(pose, 2.0, 0.0)), pose=pose))
    g = f.gt
    assert g["ball_in_scene"] and g["ball_visible"] and g["visibility"] == 1.0 and not g["concealed"]
    n = clean(scene(None, pose=pose)).gt
    assert not n["ball_in_scene"] and not n["ball_visible"] and n["visibility"] == 0.0


def test_visibility_cut_by_image_border():
    pose = (-2.0, 0.5, 0.0)
    v = make_view(BodyPose(head_pitch=math.radians(15.0)), CAMERA_TOP, pose)
    # the ground point whose ball centre projects onto the left image border (u = 0)
    d = v.pixel_ray_cam(0.0, 300.0) @ v.R_f.T
    s_ = -(v.t_f[2] - BALL_RADIUS) / d[2]
    bx, by = (v.t_f + s_ * d)[:2]
    g = clean(scene(Ball(bx, by), pose=pose)).gt
    assert g["center"][0] == pytest.approx(0.0, abs=1e-6)
    assert g["bbox"][0] < 0 < g["bbox"][2]
    assert g["ball_visible"] and not g["concealed"]
    assert g["visibility"] == 0.5
    assert g["visible_fraction"] == pytest.approx(0.5, abs=0.06)


def test_concealed_behind_robot():
    pose = (-2.0, 0.5, 0.0)
    ball = lambda by: Ball(*at(pose, 2.0, by))  # noqa: E731
    robot = Robot(*at(pose, 1.2, 0.0), math.pi, "red", 1)
    half = clean(scene(ball(0.23), [robot], pose=pose)).gt
    assert half["ball_visible"] and half["concealed"]
    assert 0.25 <= half["visibility"] <= 0.75
    assert 0.2 < half["visible_fraction"] < 0.8
    free = clean(scene(ball(0.6), [robot], pose=pose)).gt
    assert free["ball_visible"] and not free["concealed"] and free["visibility"] == 1.0
    # fully behind a fallen robot lying across the view: not visible, but concealed
    fallen = Robot(*at(pose, 1.2, 0.2), math.pi / 2, "blue", 2, fallen=1)
    hidden = clean(scene(Ball(*at(pose, 1.3, 0.0)), [fallen], pose=pose, pitch_deg=10)).gt
    assert hidden["ball_in_scene"] and hidden["concealed"] and not hidden["ball_visible"]
    assert hidden["visibility"] == 0.0


def test_ball_behind_camera():
    pose = (0.0, 0.0, 0.0)
    g = clean(scene(Ball(-1.0, 0.0), pose=pose)).gt
    assert g["ball_in_scene"] and not g["ball_visible"] and not g["ball_in_front"]
    assert g["ball_robot"] == pytest.approx([-1.0, 0.0])


# ----------------------------------------------------------------------------- determinism / IO

def test_determinism_per_seed():
    a = sim.render_frame(11, 4, CAMERA_BOTTOM)
    sim.render_frame(12, 4, CAMERA_BOTTOM)      # something else in between
    b = sim.render_frame(11, 4, CAMERA_BOTTOM)
    assert np.array_equal(a[0], b[0]) and a[1] == b[1] and a[2] == b[2]
    c = sim.render_frame(11, 5, CAMERA_BOTTOM)
    d = sim.render_frame(12, 4, CAMERA_BOTTOM)
    assert not np.array_equal(a[0], c[0]) and not np.array_equal(a[0], d[0])


def test_files_prefix_and_format(tmp_path):
    from eeball.sim import simulate
    short, long_ = tmp_path / "a", tmp_path / "b"
    assert simulate.main(["--seed", "7", "--frames", "2", "--out", str(short), "--quiet",
                          "--cameras", "bottom"]) == 0
    assert simulate.main(["--seed", "7", "--frames", "3", "--out", str(long_), "--quiet",
                          "--cameras", "bottom"]) == 0
    meta = json.loads((long_ / "meta.json").read_text())
    assert meta["format"] == "eeball-sim-v1" and meta["seed"] == 7 and meta["frames"] == 3
    assert meta["cameras"] == ["bottom"]
    la = (short / "frames.jsonl").read_text().splitlines()
    lb = (long_ / "frames.jsonl").read_text().splitlines()
    assert len(la) == 2 and len(lb) == 3 and lb[:2] == la
    for line in lb:
        rec = json.loads(line)
        for k in ("file", "frame_id", "utime", "camera", "width", "height", "fx", "fy", "cx", "cy",
                  "rotation", "translation", "ground_truth"):
            assert k in rec
        assert len(rec["rotation"]) == 9 and len(rec["translation"]) == 3 and rec["camera"] == 1
        for k in ("ball_in_scene", "ball_visible", "center", "radius", "bbox", "visibility",
                  "concealed", "ball_robot", "ball_velocity", "robot_pose"):
            assert k in rec["ground_truth"]
        assert rec["ground_truth"]["visibility"] in (0, 0.25, 0.5, 0.75, 1.0)
        a = cv2.imread(str(long_ / rec["file"]))
        assert a.shape == (240, 320, 3)
        if rec["frame_id"] < 2:
            assert np.array_equal(a, cv2.imread(str(short / rec["file"])))
    # parallel workers write the same
    par = tmp_path / "p"
    assert simulate.main(["--seed", "7", "--frames", "3", "--out", str(par), "--quiet",
                          "--cameras", "bottom", "--workers", "2"]) == 0
    assert (par / "frames.jsonl").read_text().splitlines() == lb
    # --start gives the same frame as the full run
    off = tmp_path / "c"
    assert simulate.main(["--seed", "7", "--frames", "1", "--start", "2", "--out", str(off),
                          "--quiet", "--cameras", "bottom"]) == 0
    assert (off / "frames.jsonl").read_text().splitlines() == lb[2:]
    # the PNG is the API's image
    rgb, fields, gt = sim.render_frame(7, 1, CAMERA_BOTTOM)
    png = cv2.cvtColor(cv2.imread(str(long_ / "images/000001_bottom.png")), cv2.COLOR_BGR2RGB)
    assert np.array_equal(rgb, png)


def test_yuyv_round_trip():
    # the contract: full-range BT.601 YCbCr as in JPEG (U = Cb, V = Cr)
    px = np.array([[[255, 255, 255], [255, 255, 255], [0, 0, 0], [0, 0, 0]]], np.uint8)
    p = yuv.rgb_to_yuyv(px)
    assert p.tolist() == [[255, 128, 255, 128, 0, 128, 0, 128]]
    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 256, (8, 16, 3)).astype(np.uint8)
    p = yuv.rgb_to_yuyv(rgb).astype(float).reshape(8, 8, 4)
    r, g, b = [rgb[..., k].astype(float) for k in range(3)]
    Y = 0.299 * r + 0.587 * g + 0.114 * b
    U = 128 + 0.564 * (b - Y)          # JPEG Cb (the contract)
    V = 128 + 0.713 * (r - Y)          # JPEG Cr
    assert np.abs(p[..., 0] - Y[:, 0::2]).max() <= 0.51 and np.abs(p[..., 2] - Y[:, 1::2]).max() <= 0.51
    U, V = np.clip(U, 0, 255), np.clip(V, 0, 255)
    assert np.abs(p[..., 1] - (U[:, 0::2] + U[:, 1::2]) / 2).max() <= 1.5
    full = cv2.cvtColor(rgb, cv2.COLOR_RGB2YCrCb).astype(int)        # exact pair rounding (Y, Cr, Cb)
    assert (p[..., 1] == (full[:, 0::2, 2] + full[:, 1::2, 2] + 1) // 2).all()
    assert (p[..., 3] == (full[:, 0::2, 1] + full[:, 1::2, 1] + 1) // 2).all()
    assert np.abs(p[..., 3] - (V[:, 0::2] + V[:, 1::2]) / 2).max() <= 1.5
    # a frame as delivered: the PNG RGB re-packs to the camera's YUYV up to rounding
    f = sim.render_frame_full(3, 2, CAMERA_TOP)
    assert f.yuyv.shape == (480, 1280)
    assert np.array_equal(f.rgb, yuv.yuyv_to_rgb(f.yuyv))
    again = yuv.rgb_to_yuyv(f.rgb).astype(int)
    err = np.abs(again - f.yuyv.astype(int))
    # (out-of-gamut YUYV, where chroma noise meets near-black objects or strong casts, cannot
    # round-trip exactly: about 0.5-1 % of the values of a frame with black objects in view)
    assert np.mean(err <= 1) > 0.985 and err.mean() < 0.3
    # chroma is shared by each pixel pair
    assert np.array_equal(f.rgb.shape, (480, 640, 3))
    back = cv2.cvtColor(f.rgb, yuv.ENCODE).astype(int)
    assert np.abs(back[:, 0::2, 1] - back[:, 1::2, 1]).mean() < 1.5


# ----------------------------------------------------------------------------- scenarios / LCM

def test_lost_and_found_scenario():
    sc = Scenario("lost_and_found", seed=2, rate=10.0)
    seen = {}
    for t in (2.0, 9.0, 18.0):
        s = sc.scene_at(int(t * 10))
        seen[t] = RENDER.render(s, CAMERA_TOP, np.random.default_rng(0), clean=True).gt["ball_visible"]
    assert seen == {2.0: True, 9.0: False, 18.0: True}
    nb = Scenario("no_ball", seed=2).scene_at(5)
    assert nb.ball is None
    roll = Scenario("rolling", seed=2, rate=10.0)
    p0 = roll.scene_at(0).ball
    x0 = (p0.x, p0.y)
    moved = [roll.scene_at(k).ball for k in (15, 30)]
    assert any(math.hypot(b.x - x0[0], b.y - x0[1]) > 0.05 for b in moved)
    # deterministic and independent of the order of queries
    assert Scenario("rolling", seed=2, rate=10.0).scene_at(30).ball.x == moved[1].x


def _spl():
    from eeball.bus import lcmtypes
    try:
        return lcmtypes.spl()
    except RuntimeError as e:
        pytest.skip(str(e))


def test_lcm_messages_memq():
    lcm = pytest.importorskip("lcm")
    spl = _spl()
    from eeball.sim import simulate
    f = sim.render_frame_full(5, 0, CAMERA_BOTTOM)
    img, gt = simulate.make_messages(spl, f, CAMERA_BOTTOM, 17, 123456, "random")
    lc = lcm.LCM("memq://")
    got = {}
    lc.subscribe("CAMERA_BOTTOM", lambda ch, data: got.__setitem__(ch, spl.image_t.decode(data)))
    lc.subscribe("SIM_GROUND_TRUTH", lambda ch, data: got.__setitem__(ch, spl.sim_ground_truth_t.decode(data)))
    lc.publish("CAMERA_BOTTOM", img.encode())
    lc.publish("SIM_GROUND_TRUTH", gt.encode())
    for _ in range(2):
        lc.handle_timeout(100)
    im, g = got["CAMERA_BOTTOM"], got["SIM_GROUND_TRUTH"]
    assert im.pixel_format == spl.image_t.FORMAT_YUYV and im.row_stride == 640 and im.size == 320 * 240 * 2
    assert (im.frame_id, im.camera, g.frame_id, g.camera) == (17, 1, 17, 1)
    assert np.array_equal(yuv.yuyv_to_rgb(im.data, 320, 240), f.rgb)
    assert list(im.rotation) == pytest.approx(f.fields["rotation"])
    assert g.visibility == f.gt["visibility"] and g.scenario == "random"
    assert g.visible_fraction == pytest.approx(f.gt["visible_fraction"], abs=1e-6)  # float32 in the message


def test_publish_cli_stops_after_frames():
    _spl()
    r = subprocess.run([sys.executable, "-m", "eeball.sim.simulate", "--publish", "--url",
                        "memq://", "--frames", "3", "--cameras", "bottom", "--pool", "2",
                        "--rate", "60", "--json", "--quiet", "--scenario", "static"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout.strip().splitlines()[-1])
    assert out["ticks"] == 3 and out["messages"] == 3 and out["scenario"] == "static"


def test_a_ray_parallel_to_a_net_is_not_drawn_and_gives_no_nan():
    """A pixel whose ray is parallel to a goal net's plane (dn = 0) once gave t = inf, then NaN in the
    net's alpha and NaN pixels; it is now a ray that misses the plane (t = -1, not drawn)."""
    import numpy as np
    from eeball.sim.render import _ray_plane_t
    n = (0.0, 1.0, 0.0)                        # plane y = 2 seen from the origin: num = 2
    DX, DY, DZ = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0])
    with np.errstate(all="raise"):
        t = _ray_plane_t(DX, DY, DZ, n, 2.0)
    assert list(t) == [-1.0, 2.0, -1.0]
    assert list(_ray_plane_t(np.zeros(1), np.zeros(1), np.zeros(1), n, 0.0)) == [-1.0]   # 0 / 0
