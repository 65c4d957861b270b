"""The ball model back into perception over real udpm (in its own network namespace): a BALL_MODEL puts the
predicted ball's box first in the next image's candidates (BALL_CANDIDATES), at the projection of the model
with that image's camera matrix; without a model, or with a model whose ball was unseen too long, there is
no such box; a BALL_MODEL that does not decode is reported and counted, and the next frame is processed."""
import time

import numpy as np
import pytest

from eeball import paths
from eeball.bus.lcmtypes import spl
from eeball.bus.process import Process, binary, wait_for
from eeball.imaging import field_frame, image_msg, intrinsics, pitched_pose
from lcm_helpers import TEST_URL, Client

T0 = 5_000_000_000  # µs


def project(pose, x, y, z=0.05):
    """Image position of a robot-frame point (messages/image_t.lcm conventions)."""
    rot, trans = pose
    r = np.array(rot).reshape(3, 3)
    p = r.T @ (np.array([x, y, z]) - np.array(trans))
    fx, fy, cx, cy = intrinsics(640, 480)
    return cx - fx * p[1] / p[0], cy - fy * p[2] / p[0]


def model_msg(x, y, utime, last_seen):
    m = spl().ball_model_t()
    m.utime, m.frame_id, m.camera = utime, 1, 0
    m.valid, m.lost = True, False
    m.position, m.velocity = [x, y], [0.0, 0.0]
    m.covariance = list(np.diag([1e-3, 1e-3, 1e-2, 1e-2]).reshape(-1))
    m.last_seen_utime = last_seen
    m.percepts_accepted, m.percepts_rejected = 5, 0
    return m


@pytest.fixture
def stack(tmp_path):
    client = Client()
    client.subscribe("BALL_CANDIDATES", spl().ball_candidates_t)
    client.subscribe("PERCEPTION_TIMING", spl().timing_t)
    proc = Process([binary("perception"), "--config", str(paths.pose_in_image_config()), "--url", TEST_URL],
                   log_path=tmp_path / "perception.log")
    ids = iter(range(100, 200))
    ok = wait_for(lambda: client.publish("CAMERA_TOP", image_msg(field_frame(), frame_id=next(ids), utime=T0)) or
                  bool(client.messages("PERCEPTION_TIMING")), timeout=10, interval=0.2)
    assert ok, (tmp_path / "perception.log").read_text()
    yield client, proc, tmp_path / "perception.log"
    assert proc.stop() == 0
    client.close()


def candidates_of(client, frame_id, timeout=5.0):
    got = []
    wait_for(lambda: bool(got.extend(m for m in client.messages("BALL_CANDIDATES") if m.frame_id == frame_id) or got),
             timeout=timeout, interval=0.05)
    return got[0] if got else None


def test_the_model_puts_its_ball_first(stack):
    client, proc, log = stack
    pose = pitched_pose()
    u, v = project(pose, 1.6, 0.2)
    assert 0 <= u < 640 and 0 <= v < 480

    # no model yet: the plain field has no candidate there
    client.publish("CAMERA_TOP", image_msg(field_frame(), frame_id=1000, utime=T0 + 100_000, pose=pose))
    c = candidates_of(client, 1000)
    assert c is not None
    assert not any(abs(k.center_x - u) < 3 and abs(k.center_y - v) < 3 for k in c.candidates)

    # a model 33 ms older than the next image (the ball lies still): its box comes first
    client.publish("BALL_MODEL", model_msg(1.6, 0.2, T0 + 167_000, T0 + 167_000))
    time.sleep(0.3)
    client.publish("CAMERA_TOP", image_msg(field_frame(), frame_id=1001, utime=T0 + 200_000, pose=pose))
    c = candidates_of(client, 1001)
    assert c is not None and c.count >= 1
    assert abs(c.candidates[0].center_x - u) < 0.5 and abs(c.candidates[0].center_y - v) < 0.5

    # unseen for 3 s: no prediction any more
    client.publish("CAMERA_TOP", image_msg(field_frame(), frame_id=1002, utime=T0 + 3_200_000, pose=pose))
    c = candidates_of(client, 1002)
    assert c is not None
    assert not any(abs(k.center_x - u) < 3 and abs(k.center_y - v) < 3 for k in c.candidates)

    # a broken BALL_MODEL is reported and counted; the next frame is processed
    client.lc.publish("BALL_MODEL", b"\x00\x01garbage")
    time.sleep(0.3)
    client.publish("CAMERA_TOP", image_msg(field_frame(), frame_id=1003, utime=T0 + 3_300_000, pose=pose))
    assert candidates_of(client, 1003) is not None
    assert proc.alive()
    assert wait_for(lambda: "ball model rejected (1 so far)" in log.read_text(), timeout=3)
