"""The kinematics path over real udpm (in its own network namespace): images without a
pose plus ROBOT_STATE go into perception with its default config (CameraMatrixProvider). Good
frames give percepts; frames without a usable robot state (missing, stale, NaN) are rejected and
counted by reason in PERCEPTION_TIMING; garbage on ROBOT_STATE is counted and dropped; the process
keeps running and stops cleanly."""
import math
import time

import numpy as np
import pytest

from eeball.bus.lcmtypes import spl
from eeball.bus.process import Process, binary, wait_for
from eeball.imaging import field_frame, image_msg
from lcm_helpers import TEST_URL, Client

NO_POSE = ([0.0] * 9, [0.0] * 3)   # what a camera process without motion input sends
T0 = 1_700_000_000_000_000          # µs, the capture clock of images and states alike
FRAME = field_frame(320, 240)


def state_msg(utime, head_pitch=0.3, nan=False):
    m = spl().robot_state_t()
    m.utime = utime
    m.seq = utime // 10_000
    m.joints = [0.0] * 25
    m.joints[1] = math.nan if nan else head_pitch
    m.torso_roll, m.torso_pitch = 0.0, 0.02
    m.gyro = [0.0] * 3
    m.accelerometer = [0.0, 0.0, 9.81]
    m.support_foot = 2
    m.odometry_x = m.odometry_y = m.odometry_rotation = 0.0
    return m


def reasons(t):
    return dict(zip(t.reject_reasons, t.reject_counts))


@pytest.fixture
def stack(tmp_path):
    client = Client()
    client.subscribe("PERCEPTION_TIMING", spl().timing_t)
    client.subscribe("BALL_PERCEPT", spl().ball_percept_t)
    log = tmp_path / "perception.log"
    proc = Process([binary("perception"), "--url", TEST_URL], log_path=log)   # the default config
    # It answers once subscribed; before any robot state every frame is state_missing.
    frame_ids = iter(range(1, 1000))
    ok = wait_for(lambda: client.publish("CAMERA_TOP", image_msg(FRAME, frame_id=next(frame_ids), utime=T0 - 10**9,
                                                                 pose=NO_POSE))
                  or bool(client.messages("PERCEPTION_TIMING")), timeout=10, interval=0.2)
    assert ok, log.read_text()
    time.sleep(0.3)
    first = client.messages("PERCEPTION_TIMING")[0]
    assert reasons(first)["state_missing"] >= 1 and first.frames_processed == 0, reasons(first)
    assert not client.messages("BALL_PERCEPT")
    yield client, proc, log
    assert proc.stop() == 0, "perception did not exit cleanly on SIGTERM"
    client.close()


def test_states_match_images_and_bad_states_are_counted(stack):
    client, proc, log = stack
    n0 = len(client.messages("PERCEPTION_TIMING"))
    base = client.messages("PERCEPTION_TIMING")[-1]
    fid = iter(range(1000, 2000))
    sent = {"good": [], "state_missing": [], "state_stale": [], "state_invalid": []}

    def image(kind, utime, camera=0):
        frame_id = next(fid)
        channel = "CAMERA_TOP" if camera == 0 else "CAMERA_BOTTOM"
        client.publish(channel, image_msg(FRAME, frame_id=frame_id, camera=camera, utime=utime, pose=NO_POSE))
        sent[kind].append((camera, frame_id))
        time.sleep(0.15)   # one at a time through the queue: nothing dropped

    good = state_msg(T0).encode()
    garbage = [good[:30], good + b"\0", b"", bytes(len(good)), np.random.default_rng(5).bytes(len(good)),
               spl().timing_t().encode()]
    bad_support = state_msg(T0 + 5_000)
    bad_support.support_foot = 9
    garbage.append(bad_support.encode())
    for g in garbage:
        client.publish("ROBOT_STATE", g)

    t = T0
    for i in range(4):                        # states every 10 ms, the image between two of them
        client.publish("ROBOT_STATE", state_msg(t, head_pitch=0.2 + 0.02 * i))
        client.publish("ROBOT_STATE", state_msg(t + 10_000, head_pitch=0.21 + 0.02 * i))
        image("good", t + 4_000, camera=i % 2)
        t += 20_000
    client.publish("ROBOT_STATE", state_msg(t - 15_000))       # out of time order: counted, dropped
    image("state_stale", t + 200_000)                         # 200 ms after the newest state
    image("state_missing", T0 - 5_000_000)                    # before the oldest state kept
    t += 300_000
    client.publish("ROBOT_STATE", state_msg(t, nan=True))     # NaN head pitch
    client.publish("ROBOT_STATE", state_msg(t + 10_000))
    image("state_invalid", t + 5_000)
    t += 20_000
    for i in range(2):                        # and on it goes
        client.publish("ROBOT_STATE", state_msg(t))
        client.publish("ROBOT_STATE", state_msg(t + 10_000))
        image("good", t + 6_000)
        t += 20_000

    total = sum(len(v) for v in sent.values())
    assert wait_for(lambda: len(client.messages("PERCEPTION_TIMING")) >= n0 + total, timeout=10), log.read_text()
    time.sleep(0.3)
    last = client.messages("PERCEPTION_TIMING")[-1]
    r, r0 = reasons(last), reasons(base)
    assert proc.proc.poll() is None, log.read_text()
    for kind in ("state_missing", "state_stale", "state_invalid"):
        assert r[kind] - r0[kind] == len(sent[kind]), (kind, r, r0)
    assert last.frames_processed - base.frames_processed == len(sent["good"]), (last.frames_processed, r)
    assert last.frames_dropped == base.frames_dropped
    assert last.messages_rejected - base.messages_rejected == total - len(sent["good"])
    # the old reasons are still there, by name, untouched
    for kind in ("decode_failed", "bad_pose", "out_of_order", "module_error"):
        assert r[kind] == r0[kind] == 0, r
    assert last.robot_states_rejected - base.robot_states_rejected == len(garbage) + 1
    assert last.robot_states_received - base.robot_states_received == len(garbage) + 1 + 4 * 2 + 2 + 2 * 2
    # a percept for every good frame and for no rejected one
    percepts = {(p.camera, p.frame_id) for p in client.messages("BALL_PERCEPT")}
    assert set(sent["good"]) <= percepts, (sent["good"], percepts)
    for kind in ("state_missing", "state_stale", "state_invalid"):
        assert not set(sent[kind]) & percepts, kind
    text = log.read_text()
    assert "robot state rejected" in text and "no camera pose" in text, text
