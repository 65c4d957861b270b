"""The viewer (eeball.viewer) on a small synthetic lcm-logger log, without the stack: every
channel becomes its entities in the .rrd, images decode with the project's YUV convention,
damaged messages are counted and skipped. The viewer against the running stack is
test/integration/test_viewer.py."""
import contextlib
import io
import json
import math

import lcm
import numpy as np
import pytest
import spl
from rerun.chunk import RrdReader

from eeball.viewer import cli, field, images


def _image(camera, frame_id, utime, w, h, fmt=0):
    m = spl.image_t()
    m.utime, m.frame_id, m.camera = utime, frame_id, camera
    m.width, m.height, m.pixel_format = w, h, fmt
    if fmt == spl.image_t.FORMAT_YUYV:
        px = np.zeros((h, w // 2, 4), np.uint8)
        px[:, :, 0] = px[:, :, 2] = 150        # Y
        px[:, :, 1], px[:, :, 3] = 100, 90     # U = Cb, V = Cr
        data = px.tobytes()
        m.row_stride = 2 * w
    else:
        data = np.full((h, w, 3), 7, np.uint8).tobytes()
        m.row_stride = 3 * w
    m.fx = m.fy = 500.0
    m.cx, m.cy = w / 2, h / 2
    m.rotation = [1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0]
    m.translation = [0.0, 0.0, 0.5]
    m.data, m.size = data, len(data)
    return m


def _candidates(camera, frame_id, utime):
    m = spl.ball_candidates_t()
    m.utime, m.frame_id, m.camera = utime, frame_id, camera
    m.candidates = []
    for i, decision in enumerate((1, 2, 3, 0)):
        c = spl.ball_candidate_t()
        c.center_x, c.center_y, c.expected_radius = 40.0 + 20 * i, 30.0, 6.0
        c.box_x, c.box_y, c.box_size = c.center_x - 8, 22.0, 16.0
        c.score, c.exit_confidence, c.confidence, c.decision = 0.5, 0.4, 0.9 if decision == 3 else -1.0, decision
        m.candidates.append(c)
    m.count = len(m.candidates)
    return m


def _percept(camera, frame_id, utime):
    m = spl.ball_percept_t()
    m.utime, m.frame_id, m.camera = utime, frame_id, camera
    m.seen, m.status = True, 0
    m.center_x, m.center_y, m.radius_px = 80.0, 30.0, 6.0
    m.position_x, m.position_y, m.confidence = 1.5, 0.2, 0.9
    return m


def _model(utime, frame_id):
    m = spl.ball_model_t()
    m.utime, m.frame_id, m.camera = utime, frame_id, 0
    m.valid, m.lost = True, False
    m.position, m.velocity = [1.5, 0.2], [0.1, 0.0]
    m.covariance = list(np.diag([0.01, 0.02, 0.1, 0.1]).reshape(-1))
    m.last_seen_utime, m.percepts_accepted, m.percepts_rejected = utime, frame_id + 1, 0
    return m


def _timing(camera, frame_id, utime):
    m = spl.timing_t()
    m.utime, m.frame_id, m.camera, m.process = utime, frame_id, camera, "perception"
    m.module_names = ["ImageReceiver", "ScanLinesProvider", "EarlyExitBallDetector"]
    m.module_us = [50, 300, 120]
    m.num_modules = 3
    m.total_us = 470
    m.frames_received = m.frames_processed = frame_id + 1
    m.frames_dropped = m.frame_id_jumps = m.messages_rejected = 0
    m.reject_reasons, m.reject_counts, m.num_reject_reasons = [], [], 0
    m.candidates, m.early_exits, m.full_runs = 4, 1, 2
    return m


def _truth(camera, frame_id, utime):
    m = spl.sim_ground_truth_t()
    m.utime, m.frame_id, m.camera = utime, frame_id, camera
    m.ball_in_scene = m.ball_visible = True
    m.center_x, m.center_y, m.radius_px = 80.0, 30.0, 6.0
    m.bbox = [74.0, 24.0, 86.0, 36.0]
    m.visibility, m.concealed = 1.0, False
    m.ball_robot, m.ball_velocity = [1.5, 0.2], [0.0, 0.0]
    m.robot_pose = [-1.0, 0.5, 0.3]
    m.scenario = "synthetic"
    return m


def _behaviour(utime, frame_id, state):
    m = spl.behaviour_status_t()
    m.utime, m.frame_id, m.state = utime, frame_id, state
    m.state_name = ["SEARCH", "TRACK", "APPROACH", "STOP"][state]
    m.head_yaw = m.head_pitch = m.walk_x = m.walk_y = m.walk_theta = 0.0
    m.ball_distance = 1.5
    return m


FRAMES = 6


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("viewer")
    log_path, rrd = tmp / "synthetic.lcmlog", tmp / "view.rrd"
    log = lcm.EventLog(str(log_path), "w", overwrite=True)
    t0 = 1_700_000_000_000_000
    for i in range(FRAMES):
        for cam, (w, h) in ((0, (160, 120)), (1, (80, 60))):
            u = t0 + i * 33_333 + cam * 10
            fmt = spl.image_t.FORMAT_YUYV if cam == 0 else spl.image_t.FORMAT_RGB8
            for channel, msg in ((("CAMERA_TOP", "CAMERA_BOTTOM")[cam], _image(cam, i, u, w, h, fmt)),
                                 ("SIM_GROUND_TRUTH", _truth(cam, i, u)),
                                 ("BALL_CANDIDATES", _candidates(cam, i, u)), ("BALL_PERCEPT", _percept(cam, i, u)),
                                 ("PERCEPTION_TIMING", _timing(cam, i, u))):
                log.write_event(u, channel, msg.encode())
        log.write_event(u + 1, "BALL_MODEL", _model(u + 1, i).encode())
        log.write_event(u + 2, "BEHAVIOUR_STATUS", _behaviour(u + 2, i, min(i, 2)).encode())
    log.write_event(u + 3, "BALL_PERCEPT", b"\x00\x01garbage")   # damaged: counted, skipped
    log.write_event(u + 4, "SOMETHING_ELSE", b"ignored")
    log.close()
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        rc = cli.main(["--log", str(log_path), "--save", str(rrd), "--json", "--quiet"])
    assert rc == 0
    return rrd, json.loads(buf.getvalue().strip().splitlines()[-1])


def entity_rows(rrd):
    """{entity path: {component column: non-null rows}} of a recording."""
    rows = {}
    for chunk in RrdReader(rrd).stream():
        batch = chunk.to_record_batch()
        comp = rows.setdefault(chunk.entity_path, {})
        for name in batch.schema.names:
            if ":" in name:
                comp[name] = comp.get(name, 0) + batch.num_rows - batch.column(name).null_count
    return rows


def test_summary_counts_every_message(recording):
    _, summary = recording
    m = summary["messages"]
    assert m["CAMERA_TOP"] == m["CAMERA_BOTTOM"] == FRAMES
    assert m["BALL_CANDIDATES"] == m["PERCEPTION_TIMING"] == 2 * FRAMES
    assert m["BALL_PERCEPT"] == 2 * FRAMES and m["BALL_PERCEPT:bad"] == 1
    assert m["BALL_MODEL"] == FRAMES and "SOMETHING_ELSE" not in m


def test_recording_holds_every_entity(recording):
    rows = entity_rows(recording[0])
    for cam in ("top", "bottom"):
        assert rows[f"/cameras/{cam}"]["EncodedImage:blob"] == FRAMES
        assert rows[f"/cameras/{cam}/candidates"]["Boxes2D:half_sizes"] == FRAMES
        assert rows[f"/cameras/{cam}/ball"]["Ellipses2D:centers"] == FRAMES
        assert rows[f"/cameras/{cam}/truth"]["Boxes2D:half_sizes"] == FRAMES
        assert rows[f"/timing/{cam}/ScanLinesProvider"]["Scalars:scalars"] == FRAMES
        assert rows[f"/timing/{cam}/total"]["Scalars:scalars"] == FRAMES
    assert rows["/field/ball_model"]["Points2D:positions"] == FRAMES
    assert rows["/field/ball_model/covariance"]["LineStrips2D:strips"] == FRAMES
    assert rows["/field/robot"]["Points2D:positions"] >= FRAMES
    assert rows["/field/lines"]["LineStrips2D:strips"] == 1
    assert rows["/cameras"]["AnnotationContext:context"] == 1
    assert rows["/behaviour"]["TextLog:text"] == 3          # start -> SEARCH -> TRACK -> APPROACH


def test_candidate_classes_are_the_decisions(recording):
    ids = []
    for chunk in RrdReader(recording[0]).stream():
        batch = chunk.to_record_batch()
        if chunk.entity_path == "/cameras/top/candidates" and "Boxes2D:class_ids" in batch.schema.names:
            ids += [list(row) for row in batch.column("Boxes2D:class_ids").to_pylist() if row is not None]
    assert ids and all(row == [1, 2, 3, 0] for row in ids), ids


def test_yuyv_decodes_full_range_bt601():
    m = _image(0, 0, 0, 4, 2)
    rgb = images.decode(m)
    y, u, v = 150.0, 100.0, 90.0
    expect = [y + 1.402 * (v - 128), y - 0.344 * (u - 128) - 0.714 * (v - 128), y + 1.772 * (u - 128)]
    assert rgb.shape == (2, 4, 3)
    assert np.abs(rgb.astype(float) - np.clip(expect, 0, 255)).max() <= 1.0


def test_bad_images_decode_to_none():
    m = _image(0, 0, 0, 8, 4)
    m.data = m.data[:-20]
    assert images.decode(m) is None
    m = _image(0, 0, 0, 8, 4)
    m.pixel_format = 99
    assert images.decode(m) is None
    m = _image(0, 0, 0, 8, 4)
    m.row_stride = 4
    assert images.decode(m) is None


def test_field_transforms():
    p = field.to_field((1.0, 2.0, math.pi / 2), (1.0, 0.0))
    assert np.allclose(p, (1.0, 3.0))
    ell = field.covariance_ellipse((0, 0, 0), (0, 0), [[0.04, 0], [0, 0.01]])
    assert np.isclose(np.abs(ell[:, 0]).max(), 0.4) and np.isclose(np.abs(ell[:, 1]).max(), 0.2, atol=1e-3)
    assert field.covariance_ellipse((0, 0, 0), (0, 0), [[-1, 0], [0, 1]]) is None
    assert np.allclose(field.plot([(1.0, 2.0)]), [(1.0, -2.0)])


def test_no_display_and_no_sink_is_a_usage_error(monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert cli.main(["--log", "whatever.lcmlog"]) == 2
    assert "--save" in capsys.readouterr().err
