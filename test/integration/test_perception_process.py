"""The perception process over real udpm (in its own network namespace): good
and malformed images go in, the counters in PERCEPTION_TIMING come back, and
every message is accounted for with the right reason."""
import math
import time

import numpy as np
import pytest

from eeball import paths
from eeball.imaging import field_frame, image_msg, pitched_pose
from eeball.bus.lcmtypes import spl
from eeball.bus.process import Process, binary, wait_for
from lcm_helpers import TEST_URL, Client


@pytest.fixture
def stack(tmp_path):
    client = Client()
    client.subscribe("PERCEPTION_TIMING", spl().timing_t)
    client.subscribe("BALL_PERCEPT", spl().ball_percept_t)
    proc = Process([binary("perception"), "--config", str(paths.pose_in_image_config()), "--url", TEST_URL], log_path=tmp_path / "perception.log")
    # wait until it answers: the first good frame produces a timing record
    frame_ids = iter(range(1000, 2000))
    ok = wait_for(lambda: client.publish("CAMERA_TOP", image_msg(field_frame(), frame_id=next(frame_ids))) or
                  bool(client.messages("PERCEPTION_TIMING")), timeout=10, interval=0.2)
    assert ok, (tmp_path / "perception.log").read_text()
    time.sleep(0.3)
    yield client, proc, tmp_path / "perception.log"
    assert proc.stop() == 0, "perception did not exit cleanly on SIGTERM"
    client.close()


def reasons(t):
    return dict(zip(t.reject_reasons, t.reject_counts))


def test_good_and_malformed_images_are_counted(stack):
    client, proc, log = stack
    base = client.messages("PERCEPTION_TIMING")[-1]
    good = image_msg(field_frame(), frame_id=5000)

    bad = []
    bad.append(("decode_failed", good.encode()[:1000]))                       # truncated
    bad.append(("decode_failed", spl().timing_t().encode()))                  # another type on the channel
    m = image_msg(field_frame(), frame_id=5001); m.size -= 2; m.data = m.data[:-2]
    bad.append(("size_mismatch", m.encode()))                                 # size != stride * height
    m = image_msg(field_frame(), frame_id=5002); m.row_stride = 100
    bad.append(("bad_stride", m.encode()))
    m = image_msg(field_frame(), frame_id=5003); m.width = 0
    bad.append(("bad_dimensions", m.encode()))
    m = image_msg(field_frame(), frame_id=5004); m.width = m.height = 100000
    bad.append(("bad_dimensions", m.encode()))
    m = image_msg(field_frame(), frame_id=5005); m.pixel_format = 42
    bad.append(("unknown_format", m.encode()))
    m = image_msg(field_frame(), frame_id=5006); m.rotation = [math.nan] + list(m.rotation[1:])
    bad.append(("bad_pose", m.encode()))
    m = image_msg(field_frame(), frame_id=5007, fx=math.inf)
    bad.append(("bad_intrinsics", m.encode()))
    m = image_msg(field_frame(), frame_id=5008, camera=1)                     # bottom image on the top channel
    bad.append(("camera_mismatch", m.encode()))
    bad.append(("decode_failed", good.encode() + b"\0" * 64))                 # oversized: bytes after the data
    m = image_msg(field_frame(), frame_id=5009); m.width = -640
    bad.append(("bad_dimensions", m.encode()))

    n0 = len(client.messages("PERCEPTION_TIMING"))
    sent = 0
    client.publish("CAMERA_TOP", good); sent += 1
    time.sleep(0.02)
    for _, data in bad:
        client.publish("CAMERA_TOP", data); sent += 1
        time.sleep(0.02)
    client.publish("CAMERA_TOP", good); sent += 1                              # duplicate frame_id
    time.sleep(0.02)
    client.publish("CAMERA_TOP", image_msg(field_frame(), frame_id=4990)); sent += 1  # stale, within the window
    time.sleep(0.02)
    client.publish("CAMERA_TOP", image_msg(field_frame(), frame_id=5001)); sent += 1  # the next good frame
    client.publish("CAMERA_BOTTOM", image_msg(field_frame(320, 240), frame_id=0, camera=1,
                                              pose=pitched_pose(45, 0.45))); sent += 1
    assert wait_for(lambda: len(client.messages("PERCEPTION_TIMING")) >= n0 + sent, timeout=5), \
        f"{len(client.messages('PERCEPTION_TIMING')) - n0} of {sent} timing records\n" + log.read_text()
    last = client.messages("PERCEPTION_TIMING")[-1]

    assert proc.alive()
    assert last.frames_received - base.frames_received == sent
    assert last.frames_processed - base.frames_processed == 3
    assert last.frames_dropped == 0
    expected = {}
    for reason, _ in bad:
        expected[reason] = expected.get(reason, 0) + 1
    expected["duplicate_frame"] = 1
    expected["out_of_order"] = 1
    got = {k: v - reasons(base).get(k, 0) for k, v in reasons(last).items() if v - reasons(base).get(k, 0)}
    assert got == expected
    assert last.messages_rejected - base.messages_rejected == len(bad) + 2
    # the first good frame after the warm-up ids is a jump; 5001 follows 5000 (no jump)
    assert last.frame_id_jumps - base.frame_id_jumps == 1
    assert last.num_modules == len(last.module_names) == len(last.module_us) >= 1
    assert "ImageReceiver" in last.module_names
    # a percept for each processed frame only, and none of them seen on these empty fields
    percepts = [p for p in client.messages("BALL_PERCEPT") if p.frame_id in (5000, 5001) or p.camera == 1]
    assert not any(p.seen for p in percepts)


def test_publisher_restart_is_a_jump_not_an_error(stack):
    client, proc, log = stack
    base = client.messages("PERCEPTION_TIMING")[-1]
    n0 = len(client.messages("PERCEPTION_TIMING"))
    for fid in (0, 1, 2):  # a restarted publisher counts from 0 again
        client.publish("CAMERA_TOP", image_msg(field_frame(), frame_id=fid))
        time.sleep(0.02)
    assert wait_for(lambda: len(client.messages("PERCEPTION_TIMING")) >= n0 + 3, timeout=5)
    last = client.messages("PERCEPTION_TIMING")[-1]
    assert last.frames_processed - base.frames_processed == 3
    assert last.messages_rejected == base.messages_rejected
    assert last.frame_id_jumps - base.frame_id_jumps == 1


def test_hard_frames_never_give_a_seen_percept(stack):
    """Frames that decode but hold nothing: a camera looking at the sky, all black, all white, noise."""
    client, proc, log = stack
    rng = np.random.default_rng(3)
    frames = {
        6000: image_msg(field_frame(), frame_id=6000, pose=pitched_pose(-60, 0.5)),     # at the sky
        6001: image_msg(np.zeros((480, 640, 2), np.uint8) + np.array([0, 128], np.uint8), frame_id=6001),
        6002: image_msg(np.zeros((480, 640, 2), np.uint8) + np.array([255, 128], np.uint8), frame_id=6002),
        6003: image_msg(rng.integers(0, 256, (480, 640, 2), dtype=np.uint8), frame_id=6003),
        6004: image_msg(field_frame(), frame_id=6004),                                  # and a normal one after
    }
    for m in frames.values():
        client.publish("CAMERA_TOP", m)
        time.sleep(0.03)
    assert wait_for(lambda: {6000, 6004} <= {p.frame_id for p in client.messages("BALL_PERCEPT")}, timeout=5), \
        log.read_text()
    got = {p.frame_id: p for p in client.messages("BALL_PERCEPT") if p.frame_id in frames}
    assert set(got) == set(frames)
    assert not any(p.seen for p in got.values())
    assert got[6000].candidates == 0           # nothing below a horizon that is above the image
    assert proc.alive()


def test_a_50_mb_message_is_refused_and_the_next_frame_processed(stack):
    client, proc, log = stack
    base = client.messages("PERCEPTION_TIMING")[-1]
    huge = image_msg(np.zeros((5000, 5000, 2), np.uint8), frame_id=7000)  # 50,000,000 bytes of pixels
    client.publish("CAMERA_TOP", huge)
    time.sleep(0.5)
    client.publish("CAMERA_TOP", image_msg(field_frame(), frame_id=7001))
    assert wait_for(lambda: any(p.frame_id == 7001 for p in client.messages("BALL_PERCEPT")), timeout=5), log.read_text()
    last = client.messages("PERCEPTION_TIMING")[-1]
    r = dict(zip(last.reject_reasons, last.reject_counts))
    r0 = dict(zip(base.reject_reasons, base.reject_counts))
    received = last.frames_received - base.frames_received
    # the message either reached the process and was refused before decoding, or the kernel
    # dropped its fragments (an 8 MB socket buffer); either way it was not processed
    assert last.frames_processed - base.frames_processed == 1
    assert (received == 2 and r["too_large"] - r0.get("too_large", 0) == 1) or received == 1
    assert proc.alive()
