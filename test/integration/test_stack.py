"""The running stack end to end: a short run of eeball-e2e-bench
(every frame accounted for, a percept for every processed frame, in particular
for the frames with a ball), and a log replay that reproduces the recorded
percepts exactly. Runs in its own network namespace (ctest wraps it)."""
import json
import subprocess
import sys
import time

from eeball import paths
from eeball.bus.framepool import scenario_pool
from eeball.bus.process import Process, binary
from lcm_helpers import TEST_URL, Client

PY = sys.executable


def test_e2e_short_run_accounts_for_every_frame():
    out = subprocess.run([PY, "-m", "eeball.tools.e2e_bench", "--frames", "120", "--rate", "30",
                          "--pool", "30", "--json"], check=True, capture_output=True, text=True, timeout=300)
    r = json.loads(out.stdout.strip().splitlines()[-1])
    assert r["frames_unaccounted"] == 0, r
    assert r["frames_processed"] + r["frames_dropped"] + r["frames_rejected"] == 120
    assert r["frames_rejected"] == 0
    # one percept per processed frame, seen or not; the frames with a ball are among them
    assert r["percepts_received"] == r["frames_processed"]
    assert r["tp"] + r["fn"] > 0, "the rolling scenario must contain detectable balls"


def test_replay_reproduces_the_recorded_percepts(tmp_path):
    import lcm as lcm_module
    from pathlib import Path
    bin_dir = Path(lcm_module.__file__).resolve().parents[1] / "bin"
    pool = scenario_pool("rolling", 20, seed=99)
    log = tmp_path / "run.lcmlog"
    perception = Process([binary("perception"), "--config", str(paths.pose_in_image_config()), "--url", TEST_URL], log_path=tmp_path / "perception.log")
    logger = Process([bin_dir / "lcm-logger", "-q", "-f", "-l", TEST_URL, log], log_path=tmp_path / "logger.log")
    client = Client()
    try:
        time.sleep(1.0)
        ids = {0: 0, 1: 0}
        for f in pool:
            ids[f.camera] += 1
            client.publish("CAMERA_TOP" if f.camera == 0 else "CAMERA_BOTTOM",
                           f.message(ids[f.camera], int(time.time() * 1e6)))
            time.sleep(1 / 30)
        time.sleep(1.0)
    finally:
        perception.stop()
        logger.stop()
        client.close()
    out = subprocess.run([PY, "-m", "eeball.tools.replay", str(log), "--out", str(tmp_path / "replay"),
                          "--json"], capture_output=True, text=True, timeout=120)
    r = json.loads(out.stdout.strip().splitlines()[-1])
    assert r["recorded"] == len(pool), r
    assert r["ok"] and r["identical"] == len(pool), r
