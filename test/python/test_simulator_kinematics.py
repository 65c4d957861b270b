"""The simulator's robot body: NAO V6 kinematics (eeball.sim.kinematics) against hand values and
the C++ chain (build/bin/camera_matrix), the motion model, and ROBOT_STATE as it is published."""
from __future__ import annotations

import json
import math
import subprocess

import numpy as np
import pytest

from eeball import paths
from eeball.sim import kinematics as K
from eeball.sim.motion import DT_US, body_to_state
from eeball.sim.scenarios import Scenario

D = K.NAO_V6
LEG = D.hip_offset_z + D.thigh_length + D.tibia_length + D.foot_height   # 0.33309: straight legs


def pose(state, camera):
    R, t = K.camera_to_ground(state, camera)
    return np.asarray(R), np.asarray(t)


def down_tilt(R) -> float:
    """Angle of the optical axis below the horizon (deg)."""
    return math.degrees(math.asin(-R[2, 0]))


def state(**joints) -> K.RobotState:
    s = K.RobotState()
    for name, v in joints.items():
        s.joints[K.J[name]] = v
    return s


# ----------------------------------------------------------------------------- hand values

def test_zero_posture():
    s = K.RobotState()
    R, t = pose(s, K.CAMERA_TOP)
    assert t == pytest.approx([0.05871, 0.0, 0.5232], abs=1e-4)
    assert t[2] == pytest.approx(LEG + D.neck_offset_z + 0.06364, abs=1e-9)
    assert down_tilt(R) == pytest.approx(math.degrees(0.0209), abs=1e-9)
    Rb, tb = pose(s, K.CAMERA_BOTTOM)
    assert tb == pytest.approx([0.05071, 0.0, 0.4773], abs=1e-4)
    assert down_tilt(Rb) == pytest.approx(math.degrees(0.6929), abs=1e-9)
    assert np.allclose(R @ R.T, np.eye(3)) and np.linalg.det(R) == pytest.approx(1.0)


def test_head_turned_and_tilted():
    # HeadYaw +90 deg: the camera looks left, its offset turns with it
    R, t = pose(state(HeadYaw=math.pi / 2), K.CAMERA_TOP)
    assert t == pytest.approx([0.0, 0.05871, 0.52323], abs=1e-6)
    assert R[:, 0] == pytest.approx([0.0, math.cos(0.0209), -math.sin(0.0209)], abs=1e-9)
    # HeadPitch p (+ looks down): the offset rotates about the neck's y axis
    p = 0.3
    R, t = pose(state(HeadPitch=p), K.CAMERA_TOP)
    neck = LEG + D.neck_offset_z
    assert t == pytest.approx([0.05871 * math.cos(p) + 0.06364 * math.sin(p), 0.0,
                               neck - 0.05871 * math.sin(p) + 0.06364 * math.cos(p)], abs=1e-9)
    assert down_tilt(R) == pytest.approx(math.degrees(p + 0.0209), abs=1e-9)


def test_knees_bent_and_support_foot():
    a = 0.45     # hip pitch -a, knee 2a, ankle -a: the sole flat below the hip
    bent = {f"{side}{j}": v for side in "LR" for j, v in (("HipPitch", -a), ("KneePitch", 2 * a), ("AnklePitch", -a))}
    s = state(**bent)
    h = D.hip_offset_z + math.cos(a) * (D.thigh_length + D.tibia_length) + D.foot_height
    assert K.torso_height(s) == pytest.approx(h, abs=1e-9)
    assert pose(s, K.CAMERA_TOP)[1][2] == pytest.approx(h + D.neck_offset_z + 0.06364, abs=1e-9)
    # only the left knee bent: the left sole is higher, the right one carries the robot
    s = state(LHipPitch=-a, LKneePitch=2 * a, LAnklePitch=-a)
    hl, hr = K.sole_heights(s)
    assert hl == pytest.approx(h) and hr == pytest.approx(LEG)
    s.support_foot = K.SUPPORT_BOTH
    assert K.torso_height(s) == pytest.approx(LEG)
    s.support_foot = K.SUPPORT_LEFT
    assert K.torso_height(s) == pytest.approx(h)
    # HipYawPitch turns each leg about its own 45-degree axis; the soles stay below the hips
    # to first order (a pure rotation about an axis through the hip)
    R, t = K.sole_in_torso(state(LHipYawPitch=0.2), True)
    assert np.linalg.norm(t - [0.0, D.hip_offset_y, -D.hip_offset_z]) == pytest.approx(LEG - D.hip_offset_z)


def test_torso_tilted_by_the_imu():
    p = math.radians(10.0)
    s = K.RobotState(torso_pitch=p)
    R, t = pose(s, K.CAMERA_TOP)
    h = LEG * math.cos(p)                      # the soles at (0, +-y, -LEG) in the torso
    cam = np.array([0.05871, 0.0, D.neck_offset_z + 0.06364])
    assert t == pytest.approx([cam[0] * math.cos(p) + cam[2] * math.sin(p), 0.0,
                               h - cam[0] * math.sin(p) + cam[2] * math.cos(p)], abs=1e-9)
    assert down_tilt(R) == pytest.approx(math.degrees(p + 0.0209), abs=1e-9)
    r = math.radians(5.0)                      # + roll lifts the left (y > 0) side: the right sole is lower
    s = K.RobotState(torso_roll=r)
    hl, hr = K.sole_heights(s)
    assert hl == pytest.approx(LEG * math.cos(r) - D.hip_offset_y * math.sin(r), abs=1e-9)
    assert hr == pytest.approx(LEG * math.cos(r) + D.hip_offset_y * math.sin(r), abs=1e-9)
    assert K.torso_height(s) == pytest.approx(hr)


# ----------------------------------------------------------------------------- the C++ chain

def random_posture(rng) -> dict:
    joints = {"HeadYaw": rng.uniform(-2.0, 2.0), "HeadPitch": rng.uniform(-0.67, 0.51),
              "LHipYawPitch": rng.uniform(-0.5, 0.3)}
    for side in "LR":
        a = rng.uniform(0.0, 0.8)
        joints |= {f"{side}HipRoll": rng.uniform(-0.2, 0.2), f"{side}HipPitch": -a + rng.uniform(-0.3, 0.3),
                   f"{side}KneePitch": 2 * a, f"{side}AnklePitch": -a + rng.uniform(-0.2, 0.2),
                   f"{side}AnkleRoll": rng.uniform(-0.2, 0.2)}
    return {"joints": joints, "imu": {"roll": rng.uniform(-0.1, 0.1), "pitch": rng.uniform(-0.15, 0.25)},
            "support": ["left", "right", "both"][int(rng.integers(0, 3))]}


def test_matches_the_cpp_camera_matrix(tmp_path):
    exe = paths.bin_dir() / "camera_matrix"
    if not exe.exists():
        pytest.skip(f"{exe} not built (the C++ kinematics CLI); run ./scripts/setup.sh")
    rng = np.random.default_rng(16)
    postures = [{"joints": {}, "imu": {}}] + [random_posture(rng) for _ in range(25)]
    worst_t = worst_r = 0.0
    for i, p in enumerate(postures):
        f = tmp_path / f"state{i}.json"
        f.write_text(json.dumps(p))
        r = subprocess.run([str(exe), "--state", str(f), "--json"], capture_output=True, text=True, timeout=30)
        assert r.returncode == 0, r.stderr
        cpp = json.loads(r.stdout)
        s = K.RobotState.from_dict(p)
        for cam, name in ((K.CAMERA_TOP, "top"), (K.CAMERA_BOTTOM, "bottom")):
            R, t = pose(s, cam)
            Rc, tc = np.array(cpp[name]["rotation"]), np.array(cpp[name]["translation"])
            worst_t = max(worst_t, float(np.linalg.norm(t - tc)))
            cos = (np.trace(R.T @ Rc) - 1) / 2
            worst_r = max(worst_r, math.degrees(math.acos(min(1.0, max(-1.0, cos)))))
    assert worst_t <= 0.002 and worst_r <= 0.1, (worst_t, worst_r)


# ----------------------------------------------------------------------------- motion model and scenarios

def test_rendered_pose_is_the_kinematics_of_the_published_states():
    sc = Scenario("walk_rolling", seed=3, rate=30.0)
    published = []
    for tick in range(90):
        states = sc.robot_states(tick, delay_us=12_000)
        published += states
        u = sc.frame_utime(tick)
        before = [s for s in published if s.utime <= u]
        after = [s for s in published if s.utime > u]
        assert before and after, "both states around the capture time are out before the frame"
        a, b = before[-1], after[0]
        assert b.utime - a.utime == DT_US
        scene = sc.scene_at(tick)
        mine = K.interpolate(a, b, u)
        for cam in (K.CAMERA_TOP, K.CAMERA_BOTTOM):
            R0, t0 = pose(scene.body, cam)
            R1, t1 = pose(mine, cam)
            assert np.allclose(R0, R1, atol=1e-12) and np.allclose(t0, t1, atol=1e-12)
    utimes = [s.utime for s in published]
    assert utimes == list(range(0, utimes[-1] + 1, DT_US))        # 100 Hz, none twice, none missing
    # the states are what robot_state_t carries (float32)
    assert np.array_equal(published[5].joints, published[5].joints.astype(np.float32))


def test_walk_rolling_walks_with_a_gait_imu_sway_and_drifting_odometry():
    sc = Scenario("walk_rolling", seed=5, rate=30.0)
    knots = [sc.knot(n) for n in range(2000)]                  # 20 s
    walking = [k for k in knots if k.walking]
    standing = [k for k in knots if not k.walking]
    assert len(walking) > 500 and len(standing) > 300
    sup = [k.state.support_foot for k in walking[100:]]
    switches = sum(1 for x, y in zip(sup, sup[1:]) if x != y)
    assert switches >= 0.9 * len(sup) / 50 * 1                  # a support change every 0.5 s (2 Hz steps)
    assert set(sup) == {K.SUPPORT_LEFT, K.SUPPORT_RIGHT}
    assert all(k.state.support_foot == K.SUPPORT_BOTH for k in standing)
    full = [k for k in walking if k.gait == 1.0]
    rolls = np.degrees([k.state.torso_roll for k in full])
    assert 1.0 <= (rolls.max() - rolls.min()) / 2 <= 3.0       # IMU roll sway while walking
    h = np.array([K.torso_height(k.state) for k in full])
    assert 0.002 < h.max() - h.min() < 0.02                     # the torso bobs by a few mm
    steps = [abs(h[i + 1] - h[i]) for i in range(len(full) - 1) if full[i + 1].index == full[i].index + 1]
    assert max(steps) < 0.003                                   # continuous through support changes
    # joint noise ~0.2 deg on a standing robot's legs
    knee = np.degrees([k.state.joints[K.J["LKneePitch"]] for k in standing[:150]])
    assert 0.1 <= np.std(knee) <= 0.3
    # head within the NAO's ranges
    yaw = [k.state.joints[K.HEAD_YAW] for k in knots]
    pitch = [k.state.joints[K.HEAD_PITCH] for k in knots]
    assert max(map(abs, yaw)) < math.radians(119.6)
    assert math.radians(-38.6) < min(pitch) and max(pitch) < math.radians(29.6)
    # odometry measures the true motion with a few % error and a slow rotation drift
    p0, p1 = knots[0].pose, knots[-1].pose
    true_dist = sum(math.hypot(b.pose[0] - a.pose[0], b.pose[1] - a.pose[1]) for a, b in zip(knots, knots[1:]))
    s0, s1 = knots[0].state, knots[-1].state
    odo_dist = sum(math.hypot(b.state.odometry_x - a.state.odometry_x, b.state.odometry_y - a.state.odometry_y)
                   for a, b in zip(knots, knots[1:]))
    assert true_dist > 1.0
    assert 0.01 < abs(odo_dist / true_dist - 1) < 0.08
    drift = math.remainder((s1.odometry_rotation - s0.odometry_rotation) - (p1[2] - p0[2]), 2 * math.pi)
    assert 0.002 < abs(drift) < math.radians(20.0)


def test_scenarios_are_deterministic_and_the_random_scene_gets_a_state():
    a = Scenario("walk_rolling", seed=2).scene_at(200)
    b = Scenario("walk_rolling", seed=2)
    b.scene_at(300)
    b = b.scene_at(200)
    assert a.robot_pose == b.robot_pose and np.array_equal(a.body.joints, b.body.joints)
    r = Scenario("random", seed=2)
    assert not isinstance(r.scene_at(4).body, K.RobotState)        # files: the dataset's BodyPose
    s = r.scene_at(4, random_states=True).body
    assert isinstance(s, K.RobotState)
    body = r.scene_at(4).body
    R, t = pose(body_to_state(body), K.CAMERA_TOP)
    assert t[2] == pytest.approx(body.torso_height + 0.19, abs=0.02)
    states = r.robot_states(4, 12_000)
    assert states and all(np.array_equal(x.joints, s.joints) for x in states)


# ----------------------------------------------------------------------------- ROBOT_STATE on the bus

class FakeLCM:
    sent: list = []

    def __init__(self, url):
        FakeLCM.sent = []

    def publish(self, channel, data):
        FakeLCM.sent.append((channel, data))


def _spl():
    from eeball.bus import lcmtypes
    try:
        spl = lcmtypes.spl()
    except RuntimeError as e:
        pytest.skip(str(e))
    if not hasattr(spl, "robot_state_t"):
        pytest.skip("the installed LCM types have no robot_state_t (./scripts/setup.sh)")
    return spl


def _publish(monkeypatch, *extra):
    lcm = pytest.importorskip("lcm")
    monkeypatch.setattr(lcm, "LCM", FakeLCM)
    from eeball.sim import simulate
    assert simulate.main(["--publish", "--url", "memq://", "--cameras", "bottom", "--scenario", "walk_rolling",
                          "--seed", "4", "--quiet", *extra]) == 0
    return list(FakeLCM.sent)


def test_published_states_give_each_image_its_pose(monkeypatch):
    spl = _spl()
    sent = _publish(monkeypatch, "--frames", "8", "--pose-in-image")
    states, checked = [], 0
    for channel, data in sent:
        if channel == "ROBOT_STATE":
            m = spl.robot_state_t.decode(data)
            states.append(m)
        elif channel == "CAMERA_BOTTOM":
            img = spl.image_t.decode(data)
            a = [s for s in states if s.utime <= img.utime][-1]
            b = [s for s in states if s.utime > img.utime][0]     # published before the image
            st = K.interpolate(*(K.RobotState(utime=m.utime, joints=np.array(m.joints, float), torso_roll=m.torso_roll,
                                              torso_pitch=m.torso_pitch, support_foot=m.support_foot)
                                 for m in (a, b)), img.utime)
            R, t = pose(st, K.CAMERA_BOTTOM)
            assert np.allclose(np.array(img.rotation).reshape(3, 3), R, atol=1e-9)
            assert np.allclose(img.translation, t, atol=1e-9)
            checked += 1
    assert checked == 8
    assert [s.seq for s in states] == list(range(len(states)))
    # 10 ms apart; when rendering falls behind, the timeline jumps forward between two frames' states
    gaps = [b.utime - a.utime for a, b in zip(states, states[1:])]
    assert min(gaps) == DT_US and all(g >= DT_US for g in gaps)
    sent = _publish(monkeypatch, "--frames", "2")                  # default: no pose in the image
    imgs = [spl.image_t.decode(d) for c, d in sent if c == "CAMERA_BOTTOM"]
    assert len(imgs) == 2 and all(list(i.rotation) == [0.0] * 9 and list(i.translation) == [0.0] * 3 for i in imgs)
