"""The camera process end to end over real udpm (in its own network namespace): simulator
frames written to a folder, and a video made of them, go through build/bin/camera into the
perception process, and a BALL_PERCEPT comes back for every frame. Also the pose from ROBOT_STATE
(--pose-from-robot-state, the same pose camera_matrix computes) and bad input: exit codes and
unreadable frames skipped and counted."""
import json
import math
import shutil
import subprocess
import threading
import time

import cv2
import pytest

from eeball import paths
from eeball.bus.lcmtypes import spl
from eeball.bus.process import Process, binary, wait_for
from eeball.imaging import field_frame, image_msg, pitched_pose
from lcm_helpers import TEST_URL, Client

FRAMES = 6   # per camera


@pytest.fixture(scope="module")
def sim_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("sim")
    simulate = paths.root() / ".venv" / "bin" / "eeball-simulate"
    subprocess.run([str(simulate), "--seed", "3", "--frames", str(FRAMES), "--out", str(out), "--quiet"],
                   check=True, timeout=300)
    return out


def records(sim_dir):
    return [json.loads(line) for line in (sim_dir / "frames.jsonl").read_text().splitlines() if line.strip()]


def run_camera(*args, timeout=120):
    r = subprocess.run([str(binary("camera")), "--url", TEST_URL, "--json", *map(str, args)],
                       capture_output=True, text=True, timeout=timeout, cwd=paths.root())
    summary = json.loads(r.stdout.strip().splitlines()[-1]) if r.returncode == 0 and r.stdout.strip() else None
    return r, summary


def start_perception(tmp_path, config):
    """Perception with the given config, answering (a probe frame came back as PERCEPTION_TIMING)."""
    client = Client()
    client.subscribe("PERCEPTION_TIMING", spl().timing_t)
    client.subscribe("BALL_PERCEPT", spl().ball_percept_t)
    client.subscribe("CAMERA_TOP", spl().image_t)
    log = tmp_path / "perception.log"
    proc = Process([binary("perception"), "--config", str(config), "--url", TEST_URL], log_path=log)
    ids = iter(range(1, 1000))
    ok = wait_for(lambda: client.publish("CAMERA_BOTTOM", image_msg(field_frame(320, 240), frame_id=next(ids), camera=1,
                                                                    pose=pitched_pose(45, 0.45)))
                  or bool(client.messages("PERCEPTION_TIMING")), timeout=15, interval=0.2)
    assert ok, log.read_text()
    time.sleep(0.3)
    return client, proc, log


def percepts_for(client, camera, frame_ids):
    got = {p.frame_id: p for p in client.messages("BALL_PERCEPT") if p.camera == camera}
    return [got.get(i) for i in frame_ids]


@pytest.fixture
def pose_in_image(tmp_path):
    client, proc, log = start_perception(tmp_path, paths.pose_in_image_config())
    yield client, log
    assert proc.stop() == 0, "perception did not exit cleanly on SIGTERM"
    client.close()


def test_folder_with_sidecar_pose_gives_a_percept_per_frame(sim_dir, pose_in_image):
    client, log = pose_in_image
    n0 = len(client.messages("BALL_PERCEPT"))
    r, s = run_camera("--folder", sim_dir, "--pose-from-sidecar", "--as-fast-as-possible", "--first-frame-id", 10000)
    assert r.returncode == 0, r.stderr
    assert s["published"] == 2 * FRAMES and s["published_top"] == FRAMES and s["skipped"] == 0, s
    assert s["unacknowledged"] == 0, (s, log.read_text())   # perception took every frame
    assert wait_for(lambda: len(client.messages("BALL_PERCEPT")) >= n0 + 2 * FRAMES, timeout=10), log.read_text()
    ids = list(range(10000, 10000 + FRAMES))
    for camera in (0, 1):
        ps = percepts_for(client, camera, ids)
        assert all(p is not None for p in ps), (camera, [p is not None for p in ps])
    # the frames carried their sidecar's pose and intrinsics: no rejection, and balls are found
    t = client.messages("PERCEPTION_TIMING")[-1]
    assert t.messages_rejected == 0, dict(zip(t.reject_reasons, t.reject_counts))
    recs = {(rec["camera"], rec["frame_id"]): rec for rec in records(sim_dir)}
    seen = [p for camera in (0, 1) for p in percepts_for(client, camera, ids) if p.seen]
    visible = sum(1 for rec in recs.values() if rec["ground_truth"]["ball_visible"])
    assert visible > 0 and len(seen) > 0, (visible, len(seen))
    # a percept's ball lies where the simulator put it
    for p in seen:
        gt = recs[(p.camera, p.frame_id - 10000)]["ground_truth"]
        if gt["ball_visible"] and gt.get("visibility", 1) > 0.8:
            assert math.hypot(p.center_x - gt["center"][0], p.center_y - gt["center"][1]) < max(6, gt["radius"] / 2)


def test_folder_at_a_rate_and_mjpeg(sim_dir, pose_in_image):
    client, log = pose_in_image
    n0 = len(client.messages("BALL_PERCEPT"))
    t0 = time.monotonic()
    r, s = run_camera("--folder", sim_dir, "--pose-from-sidecar", "--rate", 10, "--format", "mjpeg",
                      "--camera", "top", "--first-frame-id", 20000)
    took = time.monotonic() - t0
    assert r.returncode == 0, r.stderr
    assert s["published"] == FRAMES and s["other_camera"] == FRAMES, s   # --camera top: only the top frames
    assert took >= (FRAMES - 1) / 10 - 0.05, took                       # 10 ticks per second
    assert wait_for(lambda: len(client.messages("BALL_PERCEPT")) >= n0 + FRAMES, timeout=10), log.read_text()
    assert all(p is not None for p in percepts_for(client, 0, range(20000, 20000 + FRAMES)))
    t = client.messages("PERCEPTION_TIMING")[-1]
    assert t.messages_rejected == 0, dict(zip(t.reject_reasons, t.reject_counts))


def test_folder_as_nv12(sim_dir, pose_in_image):
    """--format nv12: every frame published as FORMAT_NV12 (the Booster K1's layout), taken by
    perception without a rejection, a percept per frame and the balls found where YUYV finds them."""
    client, log = pose_in_image
    n0 = len(client.messages("BALL_PERCEPT"))
    r, s = run_camera("--folder", sim_dir, "--pose-from-sidecar", "--as-fast-as-possible", "--format", "nv12",
                      "--first-frame-id", 30000)
    assert r.returncode == 0, r.stderr
    assert s["published"] == 2 * FRAMES and s["skipped"] == 0 and s["unacknowledged"] == 0, (s, log.read_text())
    assert wait_for(lambda: len(client.messages("BALL_PERCEPT")) >= n0 + 2 * FRAMES, timeout=10), log.read_text()
    ids = list(range(30000, 30000 + FRAMES))
    t = client.messages("PERCEPTION_TIMING")[-1]
    assert t.messages_rejected == 0, dict(zip(t.reject_reasons, t.reject_counts))
    recs = {(rec["camera"], rec["frame_id"]): rec for rec in records(sim_dir)}
    seen = 0
    for camera in (0, 1):
        for p in percepts_for(client, camera, ids):
            assert p is not None
            gt = recs[(p.camera, p.frame_id - 30000)]["ground_truth"]
            if p.seen:
                seen += 1
                if gt["ball_visible"] and gt.get("visibility", 1) > 0.8:
                    assert math.hypot(p.center_x - gt["center"][0], p.center_y - gt["center"][1]) < \
                        max(6, gt["radius"] / 2)
    assert seen > 0


def write_video(sim_dir, path, camera="top"):
    frames = [rec for rec in records(sim_dir) if rec["camera"] == (0 if camera == "top" else 1)]
    first = cv2.imread(str(sim_dir / frames[0]["file"]))
    w = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 30, (first.shape[1], first.shape[0]))
    assert w.isOpened()
    for rec in frames:
        w.write(cv2.imread(str(sim_dir / rec["file"])))
    w.release()
    return len(frames)


def state_msg(utime, head_pitch=0.35, head_yaw=0.1):
    m = spl().robot_state_t()
    m.utime = utime
    m.seq = utime // 10_000
    m.joints = [0.0] * 25
    m.joints[0], m.joints[1] = head_yaw, head_pitch
    m.torso_roll, m.torso_pitch = 0.0, 0.02
    m.gyro = [0.0] * 3
    m.accelerometer = [0.0, 0.0, 9.81]
    m.support_foot = 2
    m.odometry_x = m.odometry_y = m.odometry_rotation = 0.0
    return m


class StatePublisher:
    """ROBOT_STATE at 100 Hz on the wall clock, as a motion process would publish it."""

    def __init__(self, client):
        self.client, self.stop_flag = client, threading.Event()
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        while not self.stop_flag.is_set():
            self.client.publish("ROBOT_STATE", state_msg(int(time.time() * 1e6)))
            time.sleep(0.01)

    def stop(self):
        self.stop_flag.set()
        self.thread.join()


def test_video_without_pose_through_the_kinematics_path(sim_dir, tmp_path):
    """--video, no pose in image_t: perception (the default graph) computes it from ROBOT_STATE."""
    video = tmp_path / "top.avi"
    n = write_video(sim_dir, video)
    # the default config with a longer state age: the 100 Hz Python publisher below can stall past
    # 30 ms on a loaded 2-core machine (a frame would then be state_stale, with no percept, as it
    # should be; stale states are the subject of test_robot_state.py, not of this test)
    default = (paths.config_dir() / "perception.modules.toml").read_text()
    assert "maxStateAgeUs = 30000" in default
    config = tmp_path / "perception.modules.toml"
    config.write_text(default.replace("maxStateAgeUs = 30000", "maxStateAgeUs = 250000"))
    client, proc, log = start_perception(tmp_path, config)
    states = StatePublisher(client)
    try:
        time.sleep(0.3)
        n0 = len(client.messages("BALL_PERCEPT"))
        r, s = run_camera("--video", video, "--camera", "top", "--as-fast-as-possible", "--first-frame-id", 30000)
        assert r.returncode == 0, r.stderr
        assert s["published"] == n and s["skipped"] == 0 and s["unacknowledged"] == 0, (s, log.read_text())
        assert wait_for(lambda: len(client.messages("BALL_PERCEPT")) >= n0 + n, timeout=10), log.read_text()
        assert all(p is not None for p in percepts_for(client, 0, range(30000, 30000 + n)))
        images = [m for m in client.messages("CAMERA_TOP") if m.frame_id >= 30000]
        assert len(images) == n and all(m.rotation == (0.0,) * 9 or list(m.rotation) == [0.0] * 9 for m in images)
        assert all(m.pixel_format == 0 and m.width == 640 and m.height == 480 for m in images)
        assert abs(images[0].fx - 598.050) < 0.01 and images[0].cx == 320.0   # config/camera/top.toml
    finally:
        states.stop()
        assert proc.stop() == 0
        client.close()


def test_video_with_pose_from_robot_state(sim_dir, tmp_path, pose_in_image):
    """--pose-from-robot-state: the camera process fills in the pose; it is the one camera_matrix computes."""
    client, log = pose_in_image
    video = tmp_path / "top.avi"
    n = write_video(sim_dir, video)
    states = StatePublisher(client)
    try:
        time.sleep(0.3)
        n0 = len(client.messages("BALL_PERCEPT"))
        # the states come from a Python thread at 100 Hz, which a loaded 2-core machine can stall past the
        # default 30 ms (a frame then counts as state_stale and is not published, as it should be); this
        # test is about the pose (stale and missing states: the RobotStateBuffer tests and the test below)
        r, s = run_camera("--video", video, "--camera", "top", "--pose-from-robot-state", "--as-fast-as-possible",
                          "--first-frame-id", 40000, "--state-max-age-ms", 250)
        assert r.returncode == 0, r.stderr
        # the first frames do not wait on a subscription that is still joining (--state-wait-ms)
        assert s["state_rejects"] == {}, (s["state_rejects"], r.stderr)
        assert s["published"] == n and s["robot_states"] > 0, s
        assert wait_for(lambda: len(client.messages("BALL_PERCEPT")) >= n0 + n, timeout=10), log.read_text()
        assert all(p is not None for p in percepts_for(client, 0, range(40000, 40000 + n)))
    finally:
        states.stop()
    images = [m for m in client.messages("CAMERA_TOP") if m.frame_id >= 40000]
    assert len(images) == n
    state = tmp_path / "state.json"
    state.write_text(json.dumps({"joints": {"HeadYaw": 0.1, "HeadPitch": 0.35}, "imu": {"roll": 0.0, "pitch": 0.02}}))
    out = subprocess.run([str(binary("camera_matrix")), "--state", str(state), "--json"], capture_output=True,
                         text=True, check=True, timeout=30)
    top = json.loads(out.stdout)["top"]
    expected_r = [v for row in top["rotation"] for v in row]
    for m in images:
        # robot_state_t carries float32 angles
        assert max(abs(a - b) for a, b in zip(m.rotation, expected_r)) < 1e-6, (list(m.rotation), expected_r)
        assert max(abs(a - b) for a, b in zip(m.translation, top["translation"])) < 1e-6


def test_pose_from_robot_state_without_states_drops_and_counts(sim_dir, tmp_path):
    video = tmp_path / "top.avi"
    n = write_video(sim_dir, video)
    t0 = time.monotonic()
    r, s = run_camera("--video", video, "--pose-from-robot-state", "--rate", 100, "--state-wait-ms", 300)
    assert r.returncode == 0, r.stderr
    assert s["published"] == 0 and s["state_rejects"] == {"state_missing": n}, s
    # it waited the --state-wait-ms it was given before giving up: a lower bound, which load can only
    # make later (it checks the option, not a speed)
    assert "no ROBOT_STATE within 300 ms" in r.stderr and time.monotonic() - t0 >= 0.3, r.stderr


def test_unreadable_frames_are_skipped_and_counted(sim_dir, tmp_path):
    d = tmp_path / "frames"
    d.mkdir()
    tops = [rec for rec in records(sim_dir) if rec["camera"] == 0][:3]
    for i, rec in enumerate(tops):
        shutil.copy(sim_dir / rec["file"], d / f"frame_{i:03d}.png")
        (d / f"frame_{i:03d}.json").write_text(json.dumps({k: rec[k] for k in ("camera", "rotation", "translation")}))
    (d / "frame_001.png").write_bytes(b"\x89PNG\r\n\x1a\n broken")
    (d / "frame_002.json").write_text("{not json")
    (d / "frame_003.jpg").write_bytes(b"")
    r, s = run_camera("--folder", d, "--pose-from-sidecar", "--rate", 100)
    assert r.returncode == 0, r.stderr
    assert s["published"] == 1 and s["skipped"] == 3, s
    assert "frame_001.png" in r.stderr and "frame_002.json" in r.stderr and "frame_003.jpg" in r.stderr
    # without a pose in the sidecar a --pose-from-sidecar frame is skipped, counted
    (d / "frame_000.json").write_text(json.dumps({"camera": 0}))
    r, s = run_camera("--folder", d, "--pose-from-sidecar", "--rate", 100)
    assert s["published"] == 0 and s["no_sidecar_pose"] == 1, s
    # --loop with --count
    r, s = run_camera("--folder", d, "--rate", 1000, "--loop", "--count", 5)
    assert r.returncode == 0 and s["published"] == 5 and s["loops"] >= 4, s


@pytest.mark.parametrize("args, code, fragment", [
    ([], 2, "no source"),
    (["--folder", "a", "--video", "b"], 2, "only one of"),
    (["--folder", ".", "--rate", "0"], 2, "--rate"),
    (["--video", "x.avi", "--pose-from-robot-state", "--state-wait-ms", "-1"], 2, "--state-wait-ms needs an integer"),
    (["--folder", ".", "--camera", "left"], 2, "--camera must be top or bottom"),
    (["--folder", ".", "--bogus"], 2, "unknown argument"),
    (["--device", "/dev/video0", "--format", "mjpeg"], 2, "are for --folder and --video"),
    (["--folder", ".", "--format", "i420"], 2, "--format must be yuyv, mjpeg, or nv12"),
    (["--video", "x.avi", "--pose-from-sidecar"], 2, "needs --folder"),
    (["--device", "/dev/video-none"], 3, "cannot open"),
    (["--device", "/dev/null"], 3, "not a V4L2 device"),
    (["--folder", "/nonexistent/frames"], 4, "not a readable folder"),
    (["--video", "/nonexistent.avi"], 4, "no such file"),
    (["--video", "pyproject.toml"], 4, "not a video"),
])
def test_bad_input_exit_codes(args, code, fragment):
    r = subprocess.run([str(binary("camera")), "--url", TEST_URL, *args], capture_output=True, text=True, timeout=30,
                       cwd=paths.root())
    assert r.returncode == code, (r.returncode, r.stderr)
    assert fragment in r.stderr, r.stderr


def test_bad_camera_file_exit_code_2(tmp_path):
    bad = tmp_path / "top.toml"
    bad.write_text((paths.config_dir() / "camera" / "top.toml").read_text().replace("fps = 30", "fps = \"thirty\""))
    r = subprocess.run([str(binary("camera")), "--device", "/dev/video-none", "--config", str(bad)],
                       capture_output=True, text=True, timeout=30)
    assert r.returncode == 2 and "top.toml:" in r.stderr and "device.fps must be an integer" in r.stderr, r.stderr


def test_empty_folder_exit_code_4(tmp_path):
    r = subprocess.run([str(binary("camera")), "--folder", str(tmp_path)], capture_output=True, text=True, timeout=30)
    assert r.returncode == 4 and "no frames" in r.stderr, r.stderr
