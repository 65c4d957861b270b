"""The ROS 2 bridge over DDS, across the two implementations (run inside its own network
namespace: DDS and LCM stay on loopback): a Fast DDS peer (ros2_cdr_pipe) publishes simulator
frames as sensor_msgs/Image + CameraInfo + /tf, /tf_static with ROS 2's topic and type names; the
bridge (Cyclone DDS) turns them into image_t for perception and localization; a Fast DDS
subscriber receives eeball_msgs/BallPercept, BallModel and the diagnostics, decoded by mcap_ros2's
CDR reader. Also every encoding, bad input (counted, nothing crashing) and an MCAP bag played
end to end and evaluated against its labels."""
import json
import math
import os
import subprocess
import sys
import time

import numpy as np
import pytest

from eeball import paths
from eeball.bus.lcmtypes import spl
from eeball.bus.process import Process, binary, wait_for
from eeball.ros2 import cdr, schemas
from eeball.ros2 import sim_robot as robot
from eeball.ros2.pipe import CdrPipe, Topic, dds_loopback_env
from lcm_helpers import TEST_URL, Client

SCENES = 3   # a top and a bottom image each
GENERIC = paths.config_dir() / "ros2" / "generic.toml"

os.environ.update(dds_loopback_env())   # the bridge started below inherits it


@pytest.fixture(scope="module")
def sim_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("sim")
    subprocess.run([sys.executable, "-m", "eeball.sim.simulate", "--seed", "29", "--frames", str(SCENES),
                    "--out", str(out), "--quiet"], check=True, timeout=300)
    return out


def frames(sim_dir):
    return [json.loads(line) for line in (sim_dir / "frames.jsonl").read_text().splitlines() if line.strip()]


def bridge_counters(proc: Process) -> dict:
    """The bridge's --json line after it stopped"""
    proc.stop()
    lines = [line for line in proc.log_path.read_text().splitlines() if line.startswith("{")]
    return json.loads(lines[-1])


class Bridge(Process):
    def __init__(self, log_dir, config=GENERIC):
        self.log_path = log_dir / "ros2_bridge.log"
        super().__init__([binary("ros2_bridge"), "--config", config, "--url", TEST_URL, "--json", "--quiet"],
                         log_path=self.log_path)


def out_topics():
    return [Topic("/eeball/ball_percept", schemas.BALL_PERCEPT, "reliable"),
            Topic("/eeball/ball_model", schemas.BALL_MODEL, "reliable"),
            Topic("/diagnostics", schemas.DIAGNOSTIC_ARRAY, "reliable")]


def test_sim_frames_across_dds_pose_and_percepts(sim_dir, tmp_path):
    """Fast DDS -> bridge -> perception (pose in image) -> localization -> bridge -> Fast DDS: the
    pose equals the simulator's within 1 mm / 0.05 deg, every image gets a BallPercept with its
    own stamp, in base_footprint."""
    client = Client()
    for ch in ("CAMERA_TOP", "CAMERA_BOTTOM"):
        client.subscribe(ch, spl().image_t)
    client.subscribe("BALL_PERCEPT", spl().ball_percept_t)
    received = {0: [], 1: [], 2: []}
    sub = CdrPipe(subscribe=out_topics(), on_sample=lambda i, b: received[i].append(b),
                  log_path=tmp_path / "subscriber.log")
    bridge = Bridge(tmp_path)
    perception = Process([binary("perception"), "--config", paths.pose_in_image_config(), "--url", TEST_URL],
                         log_path=tmp_path / "perception.log")
    localization = Process([binary("localization"), "--url", TEST_URL], log_path=tmp_path / "localization.log")
    ts = robot.topics()
    pub = CdrPipe(publish=ts, wait_match_ms=5000, log_path=tmp_path / "publisher.log")
    try:
        pub.publish(len(ts) - 1, robot.static_transforms())
        recs = frames(sim_dir)
        import cv2
        for f in recs:
            c = f["camera"]
            bgr = cv2.imread(str(sim_dir / f["file"]))
            tf, info, img = robot.frame_messages(c, f["utime"] * 1000, f["width"], f["height"],
                                                 (f["fx"], f["fy"], f["cx"], f["cy"]), f["rotation"],
                                                 f["translation"], "yuv422_yuy2", bgr=bgr)
            pub.publish(len(ts) - 2, tf)
            pub.publish(2 * c + 1, info)
            pub.publish(2 * c, img)
            time.sleep(0.3)   # best effort: one frame at a time, as a camera does
        assert wait_for(lambda: len(received[0]) >= len(recs), 20), (len(received[0]), len(recs))
        time.sleep(0.5)
    finally:
        pub.close()
        localization.stop()
        perception.stop()
        counters = bridge_counters(bridge)
        sub.close()
        client.close()
    assert counters["images_received"] == len(recs) and counters["images_forwarded"] == len(recs), counters
    assert counters["rejected"] == {}, counters

    images = client.messages("CAMERA_TOP") + client.messages("CAMERA_BOTTOM")
    assert len(images) == len(recs)
    by_key = {(f["camera"], f["utime"]): f for f in recs}
    for m in images:
        f = by_key[(m.camera, m.utime)]
        r_sim = np.array(f["rotation"]).reshape(3, 3)
        r = np.array(m.rotation).reshape(3, 3)
        angle = math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(r_sim.T @ r) - 1) / 2))))
        assert angle < 0.05, angle
        assert np.linalg.norm(np.array(m.translation) - np.array(f["translation"])) < 1e-3
        assert (m.fx, m.fy, m.cx, m.cy) == pytest.approx((f["fx"], f["fy"], f["cx"], f["cy"]), abs=1e-9)
        assert (m.width, m.height, m.pixel_format) == (f["width"], f["height"], spl().image_t.FORMAT_YUYV)

    decode = cdr.decoder(schemas.BALL_PERCEPT)
    percepts = [decode(b) for b in received[0]]
    lcm_percepts = {(p.camera, p.utime): p for p in client.messages("BALL_PERCEPT")}
    stamps = {f["utime"] * 1000 for f in recs}
    for p in percepts:
        stamp = p.header.stamp.sec * 1_000_000_000 + p.header.stamp.nanosec
        assert stamp in stamps                      # the image's own stamp, exactly
        assert p.header.frame_id == "base_footprint"
        q = lcm_percepts[(p.camera, stamp // 1000)]
        assert (p.seen, p.status, p.candidates) == (q.seen, q.status, q.candidates)
        assert (p.position.x, p.position.y) == pytest.approx((q.position_x, q.position_y))
    assert sum(p.seen for p in percepts) >= 1      # the simulator's ball is seen somewhere
    models = [cdr.decoder(schemas.BALL_MODEL)(b) for b in received[1]]
    assert models and all(m.header.frame_id == "base_footprint" for m in models)
    diags = [cdr.decoder(schemas.DIAGNOSTIC_ARRAY)(b) for b in received[2]]
    names = {s.name for d in diags for s in d.status}
    assert "eeball/perception/top" in names and "eeball/ros2_bridge" in names, names


def synthetic_yuyv(width=64, height=48):
    rng = np.random.default_rng(5)
    return rng.integers(0, 256, (height, 2 * width), dtype=np.uint8)


def publish_one(pub, ts, camera, stamp_ns, encoding, yuyv, *, frame=None, tf=True, info=True, step=None,
                data=None, tf_bytes=None):
    """A frame with a fixed pose: optionally its tf and camera info, then the image (data/step override)"""
    h, w = yuyv.shape[0], yuyv.shape[1] // 2
    rot = np.eye(3)
    t_msg, i_msg, img = robot.frame_messages(camera, stamp_ns, w, h, (50.0, 50.0, w / 2, h / 2), rot,
                                             (0.0, 0.0, 0.5), encoding if encoding in robot.ENCODINGS else "yuyv",
                                             yuyv=yuyv)
    if tf:
        pub.publish(len(ts) - 2, tf_bytes or t_msg)
    if info:
        pub.publish(2 * camera + 1, i_msg)
    if frame is not None or step is not None or data is not None:
        pixels, s = robot.pixels(yuyv, None, encoding) if data is None else (data, step)
        img = cdr.image(stamp_ns, frame or robot.optical_frame(camera), w, h, encoding,
                        step if step is not None else s, pixels)
    pub.publish(2 * camera, img)
    time.sleep(0.15)


def test_every_encoding_and_bad_input_counted(tmp_path):
    client = Client()
    client.subscribe("CAMERA_TOP", spl().image_t)
    bridge = Bridge(tmp_path)
    ts = robot.topics((0,))
    pub = CdrPipe(publish=ts, wait_match_ms=5000, log_path=tmp_path / "publisher.log")
    yuyv = synthetic_yuyv()
    stamp = 1_766_400_000_000_000_000
    sent = {}
    try:
        pub.publish(len(ts) - 1, robot.static_transforms((0,)))
        for k, enc in enumerate(robot.ENCODINGS):
            s = stamp + k * 33_000_000
            sent[s // 1000] = enc
            publish_one(pub, ts, 0, s, enc, yuyv)
        bad = stamp + 10 * 33_000_000
        publish_one(pub, ts, 0, bad, "yuv422", yuyv, data=yuyv.tobytes(), step=128)          # UYVY: not ours
        publish_one(pub, ts, 0, bad + 1000, "yuyv", yuyv, data=yuyv.tobytes(), step=100)     # step too small
        publish_one(pub, ts, 0, bad + 2000, "rgb8", yuyv, data=yuyv.tobytes()[:-6], step=192)  # short data
        publish_one(pub, ts, 0, bad + 3000, "yuyv", yuyv, frame="left_eye_optical_frame")    # unknown frame
        publish_one(pub, ts, 0, bad + 10 * 1_000_000_000, "yuyv", yuyv, tf=False)           # no tf near the stamp
        nan_tf = cdr.tf_message([(bad + 20 * 1_000_000_000, "base_footprint", robot.camera_frame(0), (0, 0, math.nan),
                                  (0, 0, 0, 1))])
        publish_one(pub, ts, 0, bad + 20 * 1_000_000_000, "yuyv", yuyv, tf_bytes=nan_tf)   # NaN transform
        good = bad + 30 * 1_000_000_000
        sent[good // 1000] = "yuyv"
        publish_one(pub, ts, 0, good, "yuyv", yuyv)                                          # still working
        assert wait_for(lambda: len(client.messages("CAMERA_TOP")) >= len(sent), 10), \
            (sorted(sent), sorted(m.utime for m in client.messages("CAMERA_TOP")))
        time.sleep(0.3)
    finally:
        pub.close()
        assert bridge.alive()
        counters = bridge_counters(bridge)
        client.close()
    got = {m.utime: m for m in client.messages("CAMERA_TOP")}
    assert set(got) == set(sent)
    f = spl().image_t
    nv12_format = getattr(f, "FORMAT_NV12", f.FORMAT_YUYV)
    expected_format = {"yuv422_yuy2": f.FORMAT_YUYV, "yuyv": f.FORMAT_YUYV, "nv12": nv12_format,
                       "rgb8": f.FORMAT_RGB8, "bgr8": f.FORMAT_BGR8, "mono8": f.FORMAT_GRAY8}
    for utime, enc in sent.items():
        m = got[utime]
        assert (m.width, m.height, m.pixel_format) == (64, 48, expected_format[enc]), enc
        pixels, step = robot.pixels(yuyv, None, enc)
        if enc != "nv12" or nv12_format != f.FORMAT_YUYV:
            assert m.row_stride == step and bytes(m.data) == pixels.tobytes(), enc
        else:   # NV12 -> YUYV: the luma exactly
            y = np.frombuffer(bytes(m.data), np.uint8).reshape(48, 128)[:, 0::2]
            assert np.array_equal(y, pixels[:48])
        assert np.allclose(np.array(m.rotation).reshape(3, 3), np.eye(3)) and m.translation[2] == 0.5
    assert counters["images_received"] == len(sent) + 6 and counters["images_forwarded"] == len(sent), counters
    r = counters["rejected"]
    assert r.get("unknown_encoding") == 1 and counters["unknown_encodings"] == {"yuv422": 1}, counters
    assert r.get("size_mismatch") == 2 and r.get("tf_unknown_frame") == 1, counters
    assert r.get("tf_stale") == 2, counters                            # no tf for 10 s; the NaN one refused
    assert counters["inputs_rejected"] == {"tf_nonfinite": 1}, counters
    assert sum(r.values()) + counters["images_forwarded"] == counters["images_received"]
    log = (tmp_path / "ros2_bridge.log").read_text()
    assert "unknown_encoding" in log and "'yuv422'" in log


def test_bag_end_to_end(sim_dir, tmp_path):
    """A bag of simulator frames (NV12, as a Booster camera sends them) with its labels: played as
    fast as perception takes it, every labelled image gets a percept, counted by the shared rule."""
    bag, labels = tmp_path / "sim.mcap", tmp_path / "labels.json"
    subprocess.run([sys.executable, "-m", "eeball.ros2.bag", "--frames", str(sim_dir), "--out", str(bag),
                    "--encoding", "nv12", "--labels", str(labels)], check=True, timeout=120)
    from mcap.reader import make_reader
    with open(bag, "rb") as fh:
        s = make_reader(fh).get_summary()
    topics = {c.topic: s.schemas[c.schema_id].name for c in s.channels.values()}
    assert topics["/camera/top/image_raw"] == "sensor_msgs/msg/Image" and topics["/tf"] == "tf2_msgs/msg/TFMessage"
    r = subprocess.run([sys.executable, "-m", "eeball.ros2.evaluate_bag", str(bag), "--labels", str(labels),
                        "--json", "--report", str(tmp_path / "report")],
                       capture_output=True, text=True, timeout=300, env={**os.environ, "EEBALL_IN_NETNS": "1"})
    assert r.returncode == 0, r.stderr[-2000:] + r.stdout[-2000:]
    res = json.loads(r.stdout.strip().splitlines()[-1])
    assert res["labelled_images"] == 2 * SCENES and res["images_with_percept"] == 2 * SCENES, res
    assert res["played"]["sent"]["/camera/top/image_raw"] == SCENES
    assert res["bridge"]["images_forwarded"] == 2 * SCENES and res["bridge"]["rejected"] == {}, res["bridge"]
    assert res["positives"] >= 1 and res["hits"] >= 1, res   # a simulator ball counted and found
