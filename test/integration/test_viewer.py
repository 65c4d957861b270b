"""The live view (eeball-view) on the running stack, headless: the perception,
localization and behaviour processes and the simulator run for a few seconds while the
viewer records everything over LCM into an .rrd file; the file is read back with rerun's
own reader and must hold images of both cameras, candidate boxes, ball percepts, the ball
model and the timing series, as often as the viewer says it received them. Runs in its own
network namespace (ctest wraps it)."""
import json
import signal
import subprocess
import sys
import time

from rerun.chunk import RrdReader

from eeball.bus.process import Process, binary, wait_for
from lcm_helpers import TEST_URL

PY = sys.executable
TICKS = 45          # simulator ticks (both cameras each), 3 s at 15 Hz


def entity_rows(rrd):
    """{entity path: {archetype:component column: rows with a value}} of a recording."""
    rows = {}
    for chunk in RrdReader(rrd).stream():
        batch = chunk.to_record_batch()
        comp = rows.setdefault(chunk.entity_path, {})
        for name in batch.schema.names:
            if ":" in name:
                comp[name] = comp.get(name, 0) + batch.num_rows - batch.column(name).null_count
    return rows


def count(rows, entity, column):
    return rows.get(entity, {}).get(column, 0)


def test_viewer_records_the_running_stack(tmp_path):
    rrd, viewer_err = tmp_path / "live.rrd", tmp_path / "viewer.err"
    procs = [Process([binary(name), "--url", TEST_URL], log_path=tmp_path / f"{name}.log")
             for name in ("perception", "localization", "behaviour")]
    with open(viewer_err, "wb") as err:
        viewer = subprocess.Popen([PY, "-m", "eeball.viewer", "--url", TEST_URL, "--save", str(rrd), "--json"],
                                  stdout=subprocess.PIPE, stderr=err, text=True)
    try:
        # the viewer prints its first line once it is subscribed
        wait_for(lambda: viewer.poll() is not None or "[eeball-view]" in viewer_err.read_text(), timeout=20,
                 interval=0.1)
        assert viewer.poll() is None and "[eeball-view]" in viewer_err.read_text(), viewer_err.read_text()
        sim = subprocess.run([PY, "-m", "eeball.sim.simulate", "--publish", "--url", TEST_URL, "--scenario", "rolling",
                              "--rate", "15", "--frames", str(TICKS), "--pool", "15", "--seed", "3", "--json",
                              "--quiet"], capture_output=True, text=True, timeout=120)
        assert sim.returncode == 0, sim.stderr
        time.sleep(1.5)                      # the last frames through perception and localization
        viewer.send_signal(signal.SIGTERM)
        out, _ = viewer.communicate(timeout=30)
    finally:
        if viewer.poll() is None:
            viewer.kill()
            viewer.wait()
        for p in procs:
            p.stop()
    assert viewer.returncode == 0, viewer_err.read_text()
    got = json.loads(out.strip().splitlines()[-1])["messages"]

    # the viewer heard the stack ...
    for channel in ("CAMERA_TOP", "CAMERA_BOTTOM"):
        assert got.get(channel, 0) >= 0.8 * TICKS, got
    for channel in ("BALL_CANDIDATES", "BALL_PERCEPT", "PERCEPTION_TIMING", "BALL_MODEL", "SIM_GROUND_TRUTH"):
        assert got.get(channel, 0) > 0, (channel, got)
    assert not any(k.endswith(":bad") for k in got), got

    # ... and the recording holds what it heard
    rows = entity_rows(rrd)
    for cam, channel in (("top", "CAMERA_TOP"), ("bottom", "CAMERA_BOTTOM")):
        assert count(rows, f"/cameras/{cam}", "EncodedImage:blob") == got[channel], rows.get(f"/cameras/{cam}")
        assert count(rows, f"/timing/{cam}/total", "Scalars:scalars") > 0
        assert count(rows, f"/timing/{cam}/EarlyExitBallDetector", "Scalars:scalars") > 0
    boxes = sum(count(rows, f"/cameras/{cam}/candidates", "Boxes2D:half_sizes") for cam in ("top", "bottom"))
    balls = sum(count(rows, f"/cameras/{cam}/ball", "Ellipses2D:centers") for cam in ("top", "bottom"))
    assert 0 < boxes <= got["BALL_CANDIDATES"]
    assert balls > 0, "the rolling scenario's ball was never accepted"
    assert count(rows, "/field/ball_model", "Points2D:positions") > 0
    assert count(rows, "/field/robot", "Points2D:positions") > 0
    assert count(rows, "/field/lines", "LineStrips2D:strips") == 1
    assert count(rows, "/cameras", "AnnotationContext:context") == 1
