"""Faults: SIGTERM during processing, perception restarted in the
middle of a stream, and localization/behaviour through a perception outage.
Runs over udpm inside its own network namespace."""
import time

import pytest

from eeball import paths
from eeball.imaging import field_frame, image_msg
from eeball.bus.lcmtypes import spl
from eeball.bus.process import Process, binary, wait_for
from lcm_helpers import TEST_URL, Client


def _percept(frame_id, x, y, seen=True):
    p = spl().ball_percept_t()
    p.utime = int(time.time() * 1e6)
    p.frame_id = frame_id
    p.seen = seen
    p.position_x, p.position_y = x, y
    p.confidence = 0.99
    return p


def test_sigterm_during_processing_exits_cleanly(tmp_path):
    client = Client()
    client.subscribe("PERCEPTION_TIMING", spl().timing_t)
    proc = Process([binary("perception"), "--config", str(paths.pose_in_image_config()), "--url", TEST_URL], log_path=tmp_path / "p.log")
    try:
        frame = field_frame()
        assert wait_for(lambda: client.publish("CAMERA_TOP", image_msg(frame, frame_id=int(time.time() * 1000)))
                        or bool(client.messages("PERCEPTION_TIMING")), timeout=10, interval=0.1)
        # keep it busy with a stream, then stop it in the middle
        for i in range(20):
            client.publish("CAMERA_TOP", image_msg(frame, frame_id=10_000_000 + i))
        proc.proc.terminate()
        # a bounded wait for the exit: a timeout (a process that hangs on SIGTERM fails here), not a
        # measurement; how fast it stops is no test's business
        rc = proc.proc.wait(timeout=5)
        assert rc == 0, (tmp_path / "p.log").read_text()
    finally:
        proc.stop()
        client.close()


def test_perception_restart_recovers_on_the_next_frame(tmp_path):
    client = Client()
    client.subscribe("PERCEPTION_TIMING", spl().timing_t)
    frame = field_frame()
    fid = iter(range(1, 100000))
    for run in range(2):
        proc = Process([binary("perception"), "--config", str(paths.pose_in_image_config()), "--url", TEST_URL], log_path=tmp_path / f"p{run}.log")
        try:
            n0 = len(client.messages("PERCEPTION_TIMING"))
            # the stream goes on while the process starts; its first processed frame counts 1
            assert wait_for(lambda: client.publish("CAMERA_TOP", image_msg(frame, frame_id=next(fid))) or
                            len(client.messages("PERCEPTION_TIMING")) > n0, timeout=10, interval=0.05)
            first = client.messages("PERCEPTION_TIMING")[n0]
            assert first.frames_processed == 1 and first.messages_rejected == 0
        finally:
            assert proc.stop() == 0
    client.close()


def test_localization_and_behaviour_survive_a_perception_outage(tmp_path):
    client = Client()
    client.subscribe("BALL_MODEL", spl().ball_model_t)
    client.subscribe("BEHAVIOUR_STATUS", spl().behaviour_status_t)
    loc = Process([binary("localization"), "--url", TEST_URL], log_path=tmp_path / "loc.log")
    beh = Process([binary("behaviour"), "--url", TEST_URL], log_path=tmp_path / "beh.log")
    try:
        assert wait_for(lambda: bool(client.messages("BEHAVIOUR_STATUS")), timeout=10)
        # percepts of a ball 1.5 m ahead, 30 Hz for 1 s
        for i in range(30):
            client.publish("BALL_PERCEPT", _percept(i, 1.5, 0.2))
            time.sleep(1 / 30)
        assert wait_for(lambda: client.messages("BALL_MODEL")[-1].valid, timeout=2)
        m = client.messages("BALL_MODEL")[-1]
        assert abs(m.position[0] - 1.5) < 0.05 and abs(m.position[1] - 0.2) < 0.05
        assert wait_for(lambda: client.messages("BEHAVIOUR_STATUS")[-1].state_name in ("track", "approach"), timeout=2)
        # outage: no percepts at all; the model must time out (config: 2 s) and say lost
        t0 = time.monotonic()
        assert wait_for(lambda: client.messages("BALL_MODEL")[-1].lost, timeout=4)  # a timeout: the event must come
        # not before the configured 2 s timeout (less the percepts' own age): a lower bound that a loaded
        # machine can only make later, so it checks the model's timer, not our speed
        assert time.monotonic() - t0 > 1.5
        assert wait_for(lambda: client.messages("BEHAVIOUR_STATUS")[-1].state_name == "search", timeout=2)
        assert loc.alive() and beh.alive()
        # junk on the percept channel is ignored
        client.publish("BALL_PERCEPT", b"\x00" * 7)
        client.publish("BALL_PERCEPT", spl().timing_t().encode())
        # percepts return: the model recovers
        for i in range(30, 45):
            client.publish("BALL_PERCEPT", _percept(i, 0.8, -0.1))
            time.sleep(1 / 30)
        assert wait_for(lambda: client.messages("BALL_MODEL")[-1].valid and not client.messages("BALL_MODEL")[-1].lost,
                        timeout=2)
        m = client.messages("BALL_MODEL")[-1]
        assert abs(m.position[0] - 0.8) < 0.05
        assert wait_for(lambda: client.messages("BEHAVIOUR_STATUS")[-1].state_name != "search", timeout=2)
        assert loc.alive() and beh.alive()
    finally:
        assert loc.stop() == 0
        assert beh.stop() == 0
        client.close()
