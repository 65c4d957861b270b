#!/usr/bin/env python3
"""Pretty-prints LCM messages of the project's types, one line (or block) each.

    eeball-listen                      # every channel, decoded by fingerprint
    eeball-listen BALL_PERCEPT PERCEPTION_TIMING --count 10
    eeball-listen --url 'udpm://239.255.76.67:7667?ttl=0' --full
"""
from __future__ import annotations

import argparse
import re
import sys
import time
from pathlib import Path

from eeball.bus import channels as CH
from eeball.bus.lcmtypes import spl

TYPES = ["image_t", "ball_percept_t", "ball_candidates_t", "timing_t", "ball_model_t",
         "behaviour_status_t", "sim_ground_truth_t"]


def decoders():
    table = {}
    for name in TYPES:
        cls = getattr(spl(), name)
        table[cls._get_packed_fingerprint()] = cls
    return table


def fmt(value, full=False):
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, (bytes, bytearray)):
        return f"<{len(value)} bytes>"
    if isinstance(value, (list, tuple)):
        if not full and len(value) > 8:
            return "[" + ", ".join(fmt(v) for v in value[:8]) + f", … ({len(value)})]"
        return "[" + ", ".join(fmt(v, full) for v in value) + "]"
    if hasattr(value, "__slots__"):
        return "{" + ", ".join(f"{s}={fmt(getattr(value, s), full)}" for s in value.__slots__) + "}"
    return str(value)


def describe(msg, full=False) -> str:
    return " ".join(f"{s}={fmt(getattr(msg, s), full)}" for s in msg.__slots__)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("channels", nargs="*", help="channels to print (default: all)")
    ap.add_argument("--url", default=CH.IMAGE_URL)
    ap.add_argument("--count", type=int, default=0, help="stop after this many messages")
    ap.add_argument("--duration", type=float, default=0, help="stop after this many seconds")
    ap.add_argument("--full", action="store_true", help="print whole arrays")
    args = ap.parse_args(argv)

    import lcm
    table = decoders()
    lc = lcm.LCM(args.url)
    seen = 0

    def on_message(channel, data):
        nonlocal seen
        cls = table.get(data[:8])
        text = describe(cls.decode(data), args.full) if cls else f"<{len(data)} bytes of an unknown type>"
        print(f"{time.strftime('%H:%M:%S')} {channel} {cls.__name__ if cls else '?'}: {text}", flush=True)
        seen += 1

    pattern = "|".join(re.escape(c) for c in args.channels) if args.channels else ".*"
    lc.subscribe(pattern, on_message)
    end = time.monotonic() + args.duration if args.duration else None
    try:
        while (not args.count or seen < args.count) and (end is None or time.monotonic() < end):
            lc.handle_timeout(100)
    except KeyboardInterrupt:
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
