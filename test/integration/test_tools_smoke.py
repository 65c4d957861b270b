"""Smoke tests of the commands a team runs by hand: the demo, soak, listen, the frame benchmark and
the candidate evaluation, each on a short run and each checked on what it reports (not only its
exit code). Inside their own network namespace (in_netns.sh): the demo, soak and listen use udpm."""
import json
import math
import subprocess
import sys
import threading
import time

import pytest

from eeball import paths
from eeball.bus.lcmtypes import spl

PY = sys.executable
URL = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608"


def run(args, timeout, **kw):
    return subprocess.run([PY, "-m", *args], capture_output=True, text=True, timeout=timeout, cwd=paths.root(), **kw)


def test_demo_short_run_reports_percepts_against_truth(tmp_path):
    report = tmp_path / "demo"
    r = run(["eeball.tools.demo", "--duration", "3", "--scenario", "static", "--report", str(report)], timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    s = json.loads((report / "summary.json").read_text())
    assert s["duration_s"] == 3 and s["scenario"] == "static" and s["pose_source"] == "kinematics"
    # frames went through perception, were matched with the simulator's truth, and the ball was seen
    assert s["frames"]["processed"] > 0 and s["frames"]["rejected"] == 0, s["frames"]
    assert s["frames_with_truth"] > 0
    d = s["detection"]
    assert d["tp"] > 0 and d["frames"] == s["frames_with_truth"], d
    assert math.isfinite(s["latency_ms"]["median"]) and s["latency_ms"]["median"] > 0
    assert any(k.endswith("/EarlyExitBallDetector") for k in s["timing_us"]), s["timing_us"].keys()
    # the track figures of eeball-evaluate-sequences over the same frames: the ball model found the ball
    t = s["track"]
    assert t["counted_frames"] > 0 and t["known_share"] is not None and t["known_share"] > 0, t
    assert (report / "summary.md").is_file()


def test_soak_counts_every_malformed_message():
    r = run(["eeball.tools.soak", "--frames", "200", "--malformed-every", "4", "--synthetic", "--pool", "4", "--json"],
            timeout=300)
    # soak's own verdict includes memory growth after the warm-up, which 200 frames cannot judge (exit 1
    # then); what a short run can check is the accounting and that the process survived
    assert r.returncode in (0, 1) and r.stdout.strip(), r.stdout + r.stderr
    s = json.loads(r.stdout.strip().splitlines()[-1])
    assert s["frames_sent"] == 200 and s["malformed_sent"] == 50, s
    assert s["alive"] and s["exit_code"] == 0, "perception died or did not stop cleanly under malformed input"
    # every message that reached the process was processed, queue-dropped or rejected with a reason; the
    # malformed ones that arrived were rejected (none processed as a frame)
    assert s["unaccounted"] == 0, s
    lost = s["lost_before_process"]
    # a malformed message that arrived was rejected, or dropped from the full frame queue before it was
    # decoded (the queue holds raw messages); none was processed as a frame
    assert 50 - lost - s["frames_dropped"] <= s["malformed_rejected"] <= 50, s
    assert s["frames_processed"] <= 200, s
    assert s["frames_processed"] > 0 and s["frames_processed"] + s["frames_dropped"] >= 200 - lost, s
    assert sum(s["reject_reasons"].values()) == s["malformed_rejected"], s


def test_listen_decodes_what_is_published():
    import lcm
    proc = subprocess.Popen([PY, "-m", "eeball.tools.listen", "BALL_PERCEPT", "--count", "2", "--url", URL,
                             "--duration", "30"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            cwd=paths.root())
    lc = lcm.LCM(URL)
    msg = spl().ball_percept_t()
    msg.frame_id = 4711
    msg.confidence = 0.75
    msg.seen = True
    stop = threading.Event()

    def publish():
        while not stop.is_set():      # until listen has its two messages (its subscription may still be joining)
            lc.publish("BALL_PERCEPT", msg.encode())
            lc.publish("OTHER_CHANNEL", msg.encode())
            time.sleep(0.1)
    t = threading.Thread(target=publish, daemon=True)
    t.start()
    try:
        out, err = proc.communicate(timeout=60)
    finally:
        stop.set()
        t.join()
    assert proc.returncode == 0, err
    lines = [line for line in out.splitlines() if line.strip()]
    assert len(lines) == 2, out
    for line in lines:
        assert " BALL_PERCEPT ball_percept_t: " in line and "frame_id=4711" in line and "confidence=0.75" in line
    assert "OTHER_CHANNEL" not in out


@pytest.mark.parametrize("fmt", ["yuyv", "nv12"])
def test_bench_frame_short_run_times_every_module(tmp_path, fmt):
    r = run(["eeball.tools.bench_frame", "--frames", "3", "--seed", "5", "--levels", "scalar", "--format", fmt, "--json"],
            timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    # the simulator's own lines come first (the frames are rendered on the first run), then the JSON object
    lines = r.stdout.splitlines()
    res = json.loads("\n".join(lines[lines.index("{"):]))
    assert res["frames"] == 3 and res["frames_top"] == 3 and res["frames_bottom"] == 3, res
    assert res["format"] == fmt and res["rejected"] == 0, res  # every image of that format taken by the graph
    assert res["cpu"] and res["reference_us_median"] > 0
    top = res["levels"]["scalar"]["top"]
    assert "EarlyExitBallDetector" in top["module_order"] and "ImageReceiver" in top["module_order"]
    assert top["frame_us_median"] > 0 and top["frame_us_p99"] >= top["frame_us_median"]
    assert all(top["modules_us_median"][m] >= 0 for m in top["module_order"])


def test_candidates_eval_short_run_finds_balls():
    # the candidate evaluation runs the C++ stage through eeball.native, which sanitizer and cross builds
    # do not build (their extension could not be imported by this Python): there the build's own
    # candidate tests (perception.candidates.*) stand for it
    if not list((paths.build_dir() / "python" / "eeball" / "native").glob("_native*.so")):
        pytest.skip(f"{paths.build_dir()} has no eeball.native (a sanitizer or cross build)")
    r = run(["eeball.evaluation.candidates_eval", "--seed", "5", "--frames", "6", "--repeat", "1", "--jobs", "1",
             "--json"], timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    res = json.loads(r.stdout.strip().splitlines()[-1])
    assert res["seed"] == 5 and res["frames"] == 6 and res["images"] == 12, res
    assert res["balls"] > 0
    assert 0 < res["candidate_recall"] <= 1, res
