#!/usr/bin/env python3
"""The demo: perception, localization and behaviour processes fed with camera
frames over LCM; prints a live status line and a per-module timing table.

    scripts/demo.py [--frames N] [--rate HZ] [--host-network]

Use ./scripts/demo.sh, which sets up the build and a private network namespace.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common.images import field_frame, image_msg, pitched_pose  # noqa: E402
from common.lcmtypes import DEFAULT_LCM_URL, REPO_ROOT, spl  # noqa: E402
from common.process import Process, binary, wait_for  # noqa: E402

URL = DEFAULT_LCM_URL + "&recv_buf_size=8388608"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=60, help="frames per camera (default 60)")
    ap.add_argument("--rate", type=float, default=30.0, help="frames per second per camera")
    ap.add_argument("--host-network", action="store_true", help="(handled by demo.sh)")
    ap.add_argument("--report", type=Path, default=REPO_ROOT / "reports" / "demo")
    args = ap.parse_args(argv)

    import lcm
    lc = lcm.LCM(URL)
    timings = []
    lc.subscribe("PERCEPTION_TIMING", lambda ch, data: timings.append(spl().timing_t.decode(data)))
    args.report.mkdir(parents=True, exist_ok=True)
    procs = [Process([binary(name), "--url", URL], log_path=args.report / f"{name}.log")
             for name in ("perception", "localization", "behaviour")]
    try:
        time.sleep(0.5)
        for p in procs:
            if not p.alive():
                print(f"demo: {p.args[0]} exited early, see {args.report}", file=sys.stderr)
                return 1
        top = field_frame(640, 480, seed=1)
        bottom = field_frame(320, 240, seed=2)
        period = 1.0 / args.rate
        t0 = time.monotonic()
        for i in range(args.frames):
            now_us = int(time.time() * 1e6)
            lc.publish("CAMERA_TOP", image_msg(top, frame_id=i, camera=0, utime=now_us).encode())
            lc.publish("CAMERA_BOTTOM", image_msg(bottom, frame_id=i, camera=1, utime=now_us,
                                                  pose=pitched_pose(45, 0.45)).encode())
            while lc.handle_timeout(1) > 0:
                pass
            if timings:
                t = timings[-1]
                print(f"\rframes sent {i + 1:4d}  processed {t.frames_processed:4d}  dropped {t.frames_dropped:3d}"
                      f"  rejected {t.messages_rejected:3d}  frame {t.total_us:5d} µs", end="", flush=True)
            next_t = t0 + (i + 1) * period
            while time.monotonic() < next_t:
                lc.handle_timeout(max(1, int((next_t - time.monotonic()) * 1000)))
        wait_for(lambda: lc.handle_timeout(10) >= 0 and len(timings) >= 2 * args.frames, timeout=2)
        print()
        if not timings:
            print("demo: no timing received from perception", file=sys.stderr)
            return 1
        last = timings[-1]
        print(f"perception: {last.frames_received} frames received, {last.frames_processed} processed, "
              f"{last.frames_dropped} dropped, {last.messages_rejected} rejected")
        print(f"{'module':28s} {'median µs':>10s} {'max µs':>8s}")
        for k, name in enumerate(last.module_names):
            values = [t.module_us[k] for t in timings if k < len(t.module_us)]
            print(f"{name:28s} {statistics.median(values):10.0f} {max(values):8d}")
        totals = [t.total_us for t in timings]
        print(f"{'total per frame':28s} {statistics.median(totals):10.0f} {max(totals):8d}")
        return 0
    finally:
        for p in procs:
            p.stop()


if __name__ == "__main__":
    sys.exit(main())
