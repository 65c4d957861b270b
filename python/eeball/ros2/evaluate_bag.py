"""Evaluates perception on a ROS 2 bag (MCAP) with ball labels in a COCO-style sidecar keyed by
image stamp: the bag is played (eeball-play-bag, as fast as perception takes it) into
ros2_bridge and perception (pose-in-image graph: the pose comes from the bag's tf), and every
percept is counted against the label of its image by the rule of eeball.evaluation.matching,
as eeball-evaluate-frames counts.

    eeball-evaluate-bag BAG --labels LABELS.json [--bridge-config config/ros2/generic.toml] [--json]

LABELS.json: COCO ``images`` (id, width, height, ``topic``, ``stamp`` {sec, nanosec}),
``annotations`` (image_id, bbox [x, y, w, h] of the ball's whole circle, optionally
``visible_fraction`` (default 1) and ``ball_robot``), category 1 the ball; an image without an
annotation has no ball. eeball-write-bag writes such a pair from simulator frames. The stack runs
in its own network namespace (loopback only).
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
import threading
import time
from pathlib import Path

from eeball.bus import channels as CH
from eeball import paths
from eeball.bus.netns import ensure_private_network
from eeball.bus.process import Process, binary
from eeball.ros2.pipe import dds_loopback_env

URL = CH.IMAGE_URL


def truth_of_labels(labels: dict) -> dict:
    """(topic, stamp_ns) -> a ground-truth dict shaped like the simulator's"""
    by_image = {}
    for a in labels.get("annotations", []):
        if a.get("category_id", 1) == 1:
            by_image.setdefault(a["image_id"], a)
    out = {}
    for im in labels.get("images", []):
        s = im["stamp"]
        key = (im.get("topic", ""), int(s["sec"]) * 1_000_000_000 + int(s["nanosec"]))
        a = by_image.get(im["id"])
        if a is None:
            out[key] = {"ball_in_scene": False, "ball_visible": False}
        else:
            x, y, w, h = a["bbox"]
            vf = float(a.get("visible_fraction", 1.0))
            out[key] = {"ball_in_scene": True, "ball_visible": True, "center": [x + w / 2, y + h / 2],
                        "radius": (w + h) / 4, "visibility": vf, "visible_fraction": vf,
                        "ball_robot": a.get("ball_robot")}
    return out


class Percepts:
    def __init__(self, url: str):
        import lcm
        from eeball.bus.lcmtypes import spl
        self.lc, self.t = lcm.LCM(url), spl().ball_percept_t
        self.by_key, self.bridge = {}, None
        self.bridge_t = spl().timing_t
        self.lc.subscribe(CH.BALL_PERCEPT, self._on)
        self.lc.subscribe(CH.ROS2_BRIDGE_TIMING, self._on_bridge)
        self.stop = False
        self.thread = threading.Thread(target=self._pump, daemon=True)
        self.thread.start()

    def _on(self, channel, data):
        p = self.t.decode(data)
        self.by_key[(p.camera, p.utime)] = p

    def _on_bridge(self, channel, data):
        self.bridge = self.bridge_t.decode(data)

    def _pump(self):
        while not self.stop:
            self.lc.handle_timeout(50)


def evaluate_bag(bag: Path, labels_path: Path, bridge_config: Path, report: Path) -> dict:
    from eeball.evaluation.evaluate_frames import evaluate
    from eeball.ros2.play_bag import play
    import tomllib

    labels = json.loads(labels_path.read_text())
    truth = truth_of_labels(labels)
    cfg = tomllib.loads(bridge_config.read_text())
    camera_of_topic = {c.get("image_topic"): (0 if name == "top" else 1) for name, c in cfg.get("camera", {}).items()}
    report.mkdir(parents=True, exist_ok=True)
    collector = Percepts(URL)
    import os
    env_before = dict(os.environ)
    os.environ.update(dds_loopback_env())
    procs = []
    try:
        procs.append(Process([binary("ros2_bridge"), "--config", bridge_config, "--url", URL, "--quiet"],
                             log_path=report / "ros2_bridge.log"))
        procs.append(Process([binary("perception"), "--config", paths.pose_in_image_config(), "--url", URL],
                             log_path=report / "perception.log"))
        time.sleep(1.0)
        for p in procs:
            if not p.alive():
                raise SystemExit(f"eeball-evaluate-bag: {Path(p.args[0]).name} exited; see {report}")
        played = play(bag, fast=True, url=URL, log_path=report / "ros2_cdr_pipe.log")
        time.sleep(1.5)   # the last percept, the bridge's next counters
    finally:
        for p in reversed(procs):
            p.stop()
        collector.stop = True
        os.environ.clear()
        os.environ.update(env_before)
    records, missing = [], 0
    for (topic, stamp_ns), gt in sorted(truth.items(), key=lambda kv: kv[0][1]):
        cam = camera_of_topic.get(topic)
        p = collector.by_key.get((cam, stamp_ns // 1000)) if cam is not None else None
        if p is None:
            missing += 1
            continue
        records.append({"camera": cam, "ground_truth": gt,
                        "percept": {"seen": bool(p.seen), "x": p.center_x, "y": p.center_y}})
    res = evaluate(records)
    b = collector.bridge
    res.update({"bag": str(bag), "labelled_images": len(truth), "images_with_percept": len(records),
                "images_without_percept": missing, "played": played,
                "bridge": None if b is None else {"images_received": b.frames_received, "images_forwarded": b.frames_processed,
                                                  "rejected": dict(zip(b.reject_reasons, b.reject_counts))}})
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bag", type=Path)
    ap.add_argument("--labels", type=Path, required=True)
    ap.add_argument("--bridge-config", type=Path, default=paths.config_dir() / "ros2" / "generic.toml")
    ap.add_argument("--report", type=Path, default=None, help="logs folder (default: a temporary one)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    ensure_private_network("eeball.ros2.evaluate_bag", argv)
    with tempfile.TemporaryDirectory(prefix="evaluate_bag_") as tmp:
        res = evaluate_bag(args.bag, args.labels, args.bridge_config, args.report or Path(tmp))
    if args.json:
        print(json.dumps(res))
    else:
        from eeball.evaluation.evaluate_frames import table
        def pct(v):
            return "-" if v is None else f"{100 * v:.1f} %"
        print(f"{args.bag}: {res['images_with_percept']} of {res['labelled_images']} labelled images with a percept; "
              f"precision {pct(res['precision'])}, recall {pct(res['recall'])}")
        print(table(res))
    return 0 if res["images_without_percept"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
