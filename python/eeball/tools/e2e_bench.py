#!/usr/bin/env python3
"""End-to-end benchmark of the running stack.

Starts perception and localization inside a private network namespace, publishes
simulator frames with ground truth at the given rate (a pre-rendered pool of a
rolling-ball scenario, replayed with fresh frame ids and timestamps), and reports:
frames sent and accounted for (processed, dropped, rejected by reason), how many distinct
frames the pool holds and how many of them were replayed, percept precision and recall
against ground truth by the shared rule of eeball.evaluation.matching (a ball under 25 %
visible or 3 px is neither a hit nor a miss: uncounted_accepts / uncounted_misses; every
count is over sent frames, so a pool frame sent k times counts k times), latency from image
publish to percept receipt, the perception process's own receive -> publish time (from its
timing_t records: queue wait, modules and encoding, so the publisher's and the network's jitter
can be told apart), perception CPU time per frame, and the ball-model error.

    eeball-e2e-bench [--frames N] [--rate HZ] [--pool TICKS] [--json]
"""
from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import threading
import time
from pathlib import Path

from eeball.bus import channels as CH
from eeball.bus.netns import ensure_private_network

URL = CH.IMAGE_URL


def _read(path: Path) -> str:
    try:
        return path.read_text(errors="replace")
    except OSError:
        return ""


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=10_000, help="frames to send (both cameras together)")
    ap.add_argument("--rate", type=float, default=60.0, help="frames per second, both cameras together")
    ap.add_argument("--pool", type=int, default=150, help="scenario ticks rendered ahead (2 frames each)")
    ap.add_argument("--scenario", default="rolling")
    ap.add_argument("--realtime-priority", type=int, default=0,
                    help="perception's processing thread under SCHED_FIFO at this priority (0: normal)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    ensure_private_network("eeball.tools.e2e_bench", argv)

    import lcm
    from eeball import paths
    from eeball.bus import procstat
    from eeball.bus.framepool import scenario_pool
    from eeball.bus.lcmtypes import spl
    from eeball.bus.process import Process, binary
    from eeball.evaluation.matching import Truth, confusion, percentile

    pool = scenario_pool(args.scenario, args.pool, seed=777, progress=not args.json)
    lc = lcm.LCM(URL)
    lock = threading.Lock()
    percepts, timings, models = {}, [], []

    def on_percept(ch, data):
        p = spl().ball_percept_t.decode(data)
        with lock:
            percepts[(p.camera, p.frame_id)] = (p, time.monotonic())

    def on_timing(ch, data):
        with lock:
            timings.append(spl().timing_t.decode(data))

    def on_model(ch, data):
        with lock:
            models.append(spl().ball_model_t.decode(data))

    lc.subscribe(CH.BALL_PERCEPT, on_percept)
    lc.subscribe(CH.PERCEPTION_TIMING, on_timing)
    lc.subscribe(CH.BALL_MODEL, on_model)
    stop = threading.Event()
    pump = threading.Thread(target=lambda: [lc.handle_timeout(10) for _ in iter(stop.is_set, True)], daemon=True)
    report = paths.reports_dir() / "e2e"
    report.mkdir(parents=True, exist_ok=True)
    # the frame pool's images carry their pose
    perception = Process([binary("perception"), "--config", str(paths.pose_in_image_config()), "--url", URL,
                          "--realtime-priority", str(args.realtime_priority)],
                         log_path=report / "perception.log")
    localization = Process([binary("localization"), "--url", URL], log_path=report / "localization.log")
    sent_at, truth = {}, {}
    try:
        pump.start()
        time.sleep(1.0)
        cpu0 = procstat.cpu_seconds(perception.proc.pid)
        period = 1.0 / args.rate
        ids = {0: 0, 1: 0}
        t0 = time.monotonic()
        for i in range(args.frames):
            f = pool[i % len(pool)]
            ids[f.camera] += 1
            key = (f.camera, ids[f.camera])
            truth[key] = Truth(f.ground_truth)
            data = f.message(ids[f.camera], int(time.time() * 1e6))
            sent_at[key] = time.monotonic()
            lc.publish(CH.camera_channel(f.camera), data)
            delay = t0 + (i + 1) * period - time.monotonic()
            if delay > 0:
                time.sleep(delay)
        time.sleep(1.0)
        cpu = procstat.cpu_seconds(perception.proc.pid) - cpu0
    finally:
        perception.stop()
        localization.stop()
        stop.set()
    with lock:
        last = timings[-1] if timings else None
        pairs = [(p, truth[k]) for k, (p, _) in percepts.items() if k in truth]
        latencies = [(t - sent_at[k]) * 1000 for k, (p, t) in percepts.items() if k in sent_at]
        top_us = [t.total_us for t in timings if t.camera == 0 and t.frames_processed > 0]
        # the perception process's own receive -> publish time (its queue wait, modules and encoding)
        in_process_us = [t.receive_to_publish_us for t in timings if t.receive_to_publish_us >= 0]
        errors = []
        for m in models:
            g = truth.get((m.camera, m.frame_id))
            if m.valid and g is not None and g.ball_in_scene:
                errors.append(math.hypot(m.position[0] - g.ball_robot[0], m.position[1] - g.ball_robot[1]))
    c = confusion(pairs)
    processed = last.frames_processed if last else 0
    result = {
        "frames_sent": args.frames,
        "distinct_frames": min(args.frames, len(pool)),
        "pool_frames": len(pool),
        "rate_hz": args.rate,
        # asked for, and what the process said it got (SCHED_FIFO needs CAP_SYS_NICE or an rtprio limit)
        "realtime_priority": args.realtime_priority,
        "realtime_applied": args.realtime_priority > 0 and "SCHED_FIFO" in _read(report / "perception.log"),
        "frames_received": last.frames_received if last else 0,
        "frames_processed": processed,
        "frames_dropped": last.frames_dropped if last else 0,
        "frames_rejected": last.messages_rejected if last else 0,
        "reject_reasons": {k: v for k, v in zip(last.reject_reasons, last.reject_counts) if v} if last else {},
        "frames_unaccounted": args.frames - ((processed + last.frames_dropped + last.messages_rejected) if last else 0),
        "percepts_received": len(percepts),
        "precision": c["precision"], "recall": c["recall"], "tp": c["tp"], "fp": c["fp"], "fn": c["fn"], "tn": c["tn"],
        "uncounted_accepts": c["uncounted_accepts"], "uncounted_misses": c["uncounted_misses"],
        "latency_ms_median": percentile(latencies, 50), "latency_ms_p99": percentile(latencies, 99),
        "latency_ms_max": max(latencies) if latencies else math.nan,
        "process_receive_to_publish_ms_median": percentile(in_process_us, 50) / 1000 if in_process_us else math.nan,
        "process_receive_to_publish_ms_p99": percentile(in_process_us, 99) / 1000 if in_process_us else math.nan,
        "perception_cpu_ms_per_frame": 1000 * cpu / processed if processed else math.nan,
        "perception_top_frame_ms_median": statistics.median(top_us) / 1000 if top_us else math.nan,
        "perception_top_frame_ms_p99": percentile(top_us, 99) / 1000 if top_us else math.nan,
        "ball_model_error_m_mean": statistics.fmean(errors) if errors else math.nan,
        "ball_model_updates_scored": len(errors),
    }
    if args.json:
        print(json.dumps(result))
    else:
        for k, v in result.items():
            print(f"{k:32s} {v:.4g}" if isinstance(v, float) else f"{k:32s} {v}")
    return 0 if result["frames_unaccounted"] == 0 and processed > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
