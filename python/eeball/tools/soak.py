#!/usr/bin/env python3
"""Load and soak test of the perception process.

Publishes pre-rendered frames with fresh ids at the highest rate the publisher
reaches (100,000 by default), optionally interleaved with a flood of malformed
messages, inside a private network namespace; then checks that resident memory
after warm-up grew by at most 1 MB, that open file descriptors stayed constant,
and that every frame is accounted for (processed, dropped by the queue with a
reason, rejected with a reason, or dropped by the kernel before the process).

    eeball-soak [--frames N] [--malformed-every K] [--pool N] [--json]
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from eeball.bus import channels as CH
from eeball.bus.netns import ensure_private_network


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=100_000, help="good frames to send")
    ap.add_argument("--malformed-every", type=int, default=4, help="one malformed message after every K good ones (0: none)")
    ap.add_argument("--pool", type=int, default=20, help="distinct scenes rendered ahead (per camera)")
    ap.add_argument("--synthetic", action="store_true", help="plain field frames instead of the simulator")
    ap.add_argument("--warmup", type=float, default=0.1, help="share of frames before the memory baseline")
    ap.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    args = ap.parse_args(argv)
    ensure_private_network("eeball.tools.soak", argv)

    from eeball import paths
    from eeball.bus import procstat
    from eeball.bus.framepool import corrupt, simulated_pool, synthetic_pool
    from eeball.bus.lcmtypes import spl
    from eeball.bus.process import Process, binary, wait_for
    import lcm

    url = CH.IMAGE_URL
    def log(*a, **kw):
        print(*a, file=sys.stderr, flush=True, **kw)
    pool = synthetic_pool(args.pool) if args.synthetic else simulated_pool(args.pool, seed=4242, progress=True)
    rng = np.random.default_rng(1)
    lc = lcm.LCM(url)
    timings = []
    lc.subscribe(CH.PERCEPTION_TIMING, lambda ch, data: timings.append(spl().timing_t.decode(data)))
    report_dir = paths.reports_dir() / "soak"
    report_dir.mkdir(parents=True, exist_ok=True)
    # the frame pool's images carry their pose
    proc = Process([binary("perception"), "--config", str(paths.pose_in_image_config()), "--url", url],
                   log_path=report_dir / "perception.log")
    try:
        # frames sent before perception subscribed are lost, not counted: wait for its "listening" line
        # (a loaded machine can take seconds to start it), then a little for the subscription to settle
        log_file = report_dir / "perception.log"
        wait_for(lambda: b"listening" in log_file.read_bytes() or not proc.alive(), timeout=30, interval=0.05)
        time.sleep(0.5)
        pid = proc.proc.pid
        drops0 = procstat.udp_drops()
        frame_ids = {0: 0, 1: 0}
        sent_good = sent_bad = 0
        rss_base = fd_base = None
        rss_samples = []
        t0 = time.monotonic()
        warmup = int(args.frames * args.warmup)
        for i in range(args.frames):
            f = pool[i % len(pool)]
            channel = CH.camera_channel(f.camera)
            frame_ids[f.camera] += 1
            lc.publish(channel, f.message(frame_ids[f.camera], int(time.time() * 1e6)))
            sent_good += 1
            if args.malformed_every and i % args.malformed_every == args.malformed_every - 1:
                lc.publish(channel, corrupt(f.encoded, rng))
                sent_bad += 1
            while lc.handle_timeout(0) > 0:
                pass
            if i == warmup:
                time.sleep(0.2)
                rss_base, fd_base = procstat.rss_kb(pid), procstat.open_fds(pid)
            if i % 5000 == 0:
                rss_samples.append(procstat.rss_kb(pid))
                log(f"\rsoak: {i}/{args.frames} frames, rss {rss_samples[-1]} kB", end="")
        send_s = time.monotonic() - t0
        log()
        total = sent_good + sent_bad
        # drain: wait until the counters stop moving
        previous = -1
        while timings and timings[-1].frames_received != previous:
            previous = timings[-1].frames_received
            end = time.monotonic() + 0.5
            while time.monotonic() < end:
                lc.handle_timeout(20)
        while lc.handle_timeout(50) > 0:
            pass
        last = timings[-1]
        rss_end, fd_end = procstat.rss_kb(pid), procstat.open_fds(pid)
        kernel_drops = procstat.udp_drops() - drops0
        rejects = dict(zip(last.reject_reasons, last.reject_counts))
        accounted = last.frames_processed + last.frames_dropped + last.messages_rejected
        result = {
            "frames_sent": sent_good,
            "malformed_sent": sent_bad,
            "messages_received": last.frames_received,
            "lost_before_process": total - last.frames_received,  # kernel receive buffer overflow
            "kernel_udp_datagram_drops": kernel_drops,
            "frames_processed": last.frames_processed,
            "frames_dropped": last.frames_dropped,
            "malformed_rejected": last.messages_rejected,
            "reject_reasons": {k: v for k, v in rejects.items() if v},
            "frames_accounted": accounted,
            # every message that reached the process is processed, queue-dropped or rejected with a reason;
            # one that did not must have been lost to a full socket buffer (kernel drops seen)
            "unaccounted": (last.frames_received - accounted) + (0 if kernel_drops or total == last.frames_received
                                                                 else total - last.frames_received),
            "send_rate_hz": total / send_s,
            "rss_kb_after_warmup": rss_base,
            "rss_kb_end": rss_end,
            "rss_growth_kb": rss_end - rss_base,
            "fd_growth": fd_end - fd_base,
            "alive": proc.alive(),
        }
    finally:
        rc = proc.stop()
    result["exit_code"] = rc
    ok = (result["unaccounted"] == 0 and result["rss_growth_kb"] <= 1024 and result["fd_growth"] == 0
          and result["alive"] and rc == 0 and result["frames_processed"] > 0)
    result["ok"] = ok
    if args.json:
        print(json.dumps(result))
    else:
        for k, v in result.items():
            print(f"{k:22s} {v}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
