#!/usr/bin/env python3
"""Plays the camera channels of an LCM log into a fresh perception process and
checks that the percepts it publishes are identical to those recorded in the log.

    eeball-replay LOG [--out DIR] [--speed X] [--config FILE] [--json]

A log with ROBOT_STATE is replayed with the robot states on the kinematics path (the default
perception config); a log without them with the pose each image carries
(config/perception.pose_in_image.modules.toml). Runs in a private network namespace. The new percepts are recorded to
DIR/replayed.lcmlog (default reports/replay/). Exit code 0 when every recorded
BALL_PERCEPT is reproduced exactly (all fields but utime of the record itself).
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from eeball.bus import channels as CH
from eeball.bus.netns import ensure_private_network

URL = CH.IMAGE_URL


def read_percepts(path: Path, channel: str = CH.BALL_PERCEPT) -> dict:
    import lcm
    from eeball.bus.lcmtypes import spl
    out = {}
    for event in lcm.EventLog(str(path), "r"):
        if event.channel == channel:
            p = spl().ball_percept_t.decode(event.data)
            out[(p.camera, p.frame_id)] = p
    return out


def same(a, b) -> bool:
    return all(getattr(a, s) == getattr(b, s) for s in a.__slots__)


def compare(recorded: dict, replayed: dict) -> dict:
    missing = [k for k in recorded if k not in replayed]
    differing = [k for k in recorded if k in replayed and not same(recorded[k], replayed[k])]
    return {"recorded": len(recorded), "replayed": len(replayed), "missing": len(missing),
            "differing": len(differing), "identical": len(recorded) - len(missing) - len(differing),
            "extra": len([k for k in replayed if k not in recorded]),
            "examples": [list(k) for k in (differing + missing)[:5]]}


def has_robot_states(path: Path, channel: str = CH.ROBOT_STATE) -> bool:
    import lcm
    return any(event.channel == channel for event in lcm.EventLog(str(path), "r"))


def replay(log: Path, out_dir: Path, speed: float = 1.0, config: Path | None = None) -> Path:
    from eeball.bus.process import Process, binary
    import lcm as lcm_module
    bin_dir = Path(lcm_module.__file__).resolve().parents[1] / "bin"
    out_dir.mkdir(parents=True, exist_ok=True)
    replayed = out_dir / "replayed.lcmlog"
    from eeball import paths
    states = has_robot_states(log)
    if config is None:
        config = paths.config_dir() / "perception.modules.toml" if states else paths.pose_in_image_config()
    perception = Process([binary("perception"), "--config", str(config), "--url", URL],
                         log_path=out_dir / "perception.log")
    logger = Process([bin_dir / "lcm-logger", "-q", "-f", "-c", "BALL_PERCEPT|PERCEPTION_TIMING",
                      "-l", URL, replayed], log_path=out_dir / "logger.log")
    try:
        time.sleep(1.0)
        channels = "^(CAMERA_(TOP|BOTTOM)|ROBOT_STATE)$" if states else "^CAMERA_(TOP|BOTTOM)$"
        player = Process([bin_dir / "lcm-logplayer", "-s", str(speed), "-e", channels,
                          "-l", URL, log], log_path=out_dir / "player.log")
        player.proc.wait()
        time.sleep(1.0)
    finally:
        perception.stop()
        logger.stop()
    return replayed


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log", type=Path)
    ap.add_argument("--out", type=Path, default=None)
    ap.add_argument("--speed", type=float, default=1.0, help="playback speed (the process must keep up: no drops)")
    ap.add_argument("--config", type=Path, default=None,
                    help="perception config (default: by whether the log holds ROBOT_STATE, see above)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    if not args.log.exists():
        print(f"replay: {args.log}: no such log", file=sys.stderr)
        return 2
    ensure_private_network("eeball.tools.replay", argv)
    from eeball import paths
    out = args.out or paths.reports_dir() / "replay"
    recorded = read_percepts(args.log)
    if not recorded:
        print(f"replay: {args.log} holds no BALL_PERCEPT to compare with", file=sys.stderr)
        return 2
    result = compare(recorded, read_percepts(replay(args.log, out, args.speed, args.config)))
    result["ok"] = result["identical"] == result["recorded"]
    if args.json:
        print(json.dumps(result))
    else:
        print(f"replay: {result['identical']} of {result['recorded']} recorded percepts reproduced exactly "
              f"({result['differing']} differ, {result['missing']} missing, {result['extra']} extra)")
    return 0 if result["ok"] else 1


if __name__ == "__main__":
    sys.exit(main())
