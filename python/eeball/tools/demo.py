#!/usr/bin/env python3
"""The demo: the simulator streams both cameras at 30 Hz and the robot state at 100 Hz
(scenario walk_rolling: the robot looks at the ball, the ball is kicked away, the robot
walks after it while it rolls and stops, sweeps its head so the ball leaves the view, and
so on) into the perception, localization and behaviour processes; a live status line
shows what they report; at the end a report folder holds the summary (detection
precision/recall against ground truth, ball-model error, latency, per-module timing,
where the camera pose came from), plots and annotated frames.

By default the whole robot chain runs: the images carry no pose, perception computes each
camera matrix from ROBOT_STATE (CameraMatrixProvider), localization moves the ball with the
odometry. --pose-in-image runs the old path: the simulator writes the rendered pose into
every image_t and perception takes it from there (config/perception.pose_in_image.modules.toml).

--ros2 runs the ROS 2 path (docs/ros2.md): the simulator's frames go out as a ROS 2 robot's
topics over DDS (sensor_msgs/Image, CameraInfo, /tf, /tf_static through the Fast DDS peer), the
bridge (ros2_bridge, Cyclone DDS) gives perception each image with its pose from the transform
tree, and the percepts come back as eeball_msgs/BallPercept over DDS, counted by a Fast DDS
subscriber here. Localization's odometry still comes from the simulator's ROBOT_STATE over LCM.

    eeball-demo [--duration 20] [--scenario walk_rolling] [--pose-in-image | --ros2] [--record] [--report DIR]

Use ./scripts/demo.sh, which sets up the build and a private network namespace.
Ctrl-C ends the demo early (the report is still written); every process it
started is stopped, also on failure.
"""
from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import threading
import time
from collections import OrderedDict, defaultdict
from pathlib import Path

from eeball.bus import channels as CH
from eeball import paths
from eeball.bus.lcmtypes import spl
from eeball.bus.process import Process, binary
from eeball.evaluation.evaluate_sequences import track_figures
from eeball.evaluation.matching import confusion, percentile

URL = CH.IMAGE_URL
SIM_URL = CH.SIM_IMAGE_URL   # --ros2: the simulator's own bus


def pose_in_image_config() -> Path:
    """The perception config of the pose-in-image path."""
    f = getattr(paths, "pose_in_image_config", None)
    return f() if f else paths.config_dir() / "perception.pose_in_image.modules.toml"
DECISION_COLOURS = {0: (128, 128, 128), 1: (255, 160, 0), 2: (255, 0, 0), 3: (0, 255, 0)}  # RGB
DECISION_NAMES = {0: "not run", 1: "early exit", 2: "rejected", 3: "accepted"}


class Collector:
    """Subscribes to every channel of the stack and keeps what the report needs."""

    def __init__(self, lc, key_by_utime: bool = False):
        # --ros2: the bridge numbers the frames itself; an image, its truth and its percept share
        # (camera, capture utime) instead of (camera, frame_id)
        self.key_by_utime = key_by_utime
        self.bridge = None                # the last ROS2_BRIDGE_TIMING (timing_t of ros2_bridge)
        self.lock = threading.Lock()
        self.gt = {}                      # (camera, frame_id) -> sim_ground_truth_t
        self.percepts = {}                # (camera, frame_id) -> (ball_percept_t, receipt µs)
        self.candidates = {}              # (camera, frame_id) -> ball_candidates_t
        self.images = OrderedDict()       # (camera, frame_id) -> image_t (recent ones only)
        self.publish_utime = {}           # (camera, frame_id) -> image capture utime
        self.image_arrival = {}           # (camera, frame_id) -> when the image reached us (µs)
        self.timings = []
        self.models = []                  # (receipt µs, ball_model_t)
        self.behaviour = []
        self.kept = {}                    # key -> (image, candidates, percept) for annotation
        types = {ch: t for ch, t in CH.message_types(spl()).items() if ch != CH.ROBOT_STATE}
        self.types = types
        for ch in types:
            lc.subscribe(ch, self.on_message)

    def on_message(self, channel, data):
        now = int(time.time() * 1e6)
        msg = self.types[channel].decode(data)
        with self.lock:
            if channel == CH.ROS2_BRIDGE_TIMING:
                self.bridge = msg
                return
            key = (msg.camera, msg.utime if self.key_by_utime else msg.frame_id) if hasattr(msg, "camera") else None
            if channel.startswith("CAMERA_"):
                self.publish_utime[key] = msg.utime
                self.image_arrival[key] = now
                self.images[key] = msg
                while len(self.images) > 90:
                    self.images.popitem(last=False)
            elif channel == CH.SIM_GROUND_TRUTH:
                self.gt[key] = msg
            elif channel == CH.BALL_PERCEPT:
                self.percepts[key] = (msg, now)
            elif channel == CH.BALL_CANDIDATES:
                self.candidates[key] = msg
                self.keep_for_annotation(key)
            elif channel == CH.PERCEPTION_TIMING:
                self.timings.append(msg)
            elif channel == CH.BALL_MODEL:
                self.models.append((now, msg))
            elif channel == CH.BEHAVIOUR_STATUS:
                self.behaviour.append(msg)

    def keep_for_annotation(self, key):
        img, cands = self.images.get(key), self.candidates.get(key)
        percept = self.percepts.get(key, (None, 0))[0]
        if img is None or cands is None:
            return
        seen = percept is not None and percept.seen
        label = ("ball" if seen else "noball") + ("_top" if key[0] == 0 else "_bottom")
        if sum(1 for k in self.kept if k.startswith(label)) < 2 and cands.count > 0:
            self.kept[f"{label}_{key[1]:05d}"] = (img, cands, percept)


def status_line(c: Collector, t0: float) -> str:
    with c.lock:
        t = c.timings[-1] if c.timings else None
        model = c.models[-1][1] if c.models else None
        beh = c.behaviour[-1] if c.behaviour else None
        seen = sum(1 for p, _ in c.percepts.values() if p.seen)
        gt = c.gt.get((0, max((k[1] for k in c.gt if k[0] == 0), default=-1)))
    parts = [f"{time.monotonic() - t0:5.1f}s"]
    if t:
        parts.append(f"frames {t.frames_processed:5d} (dropped {t.frames_dropped}, rejected {t.messages_rejected})")
        parts.append(f"{t.total_us / 1000:5.2f} ms/frame")
    parts.append(f"ball seen {seen:4d}")
    if model is not None:
        pos = f"({model.position[0]:+.2f},{model.position[1]:+.2f})" if model.valid else "lost" if model.lost else "none"
        parts.append(f"model {pos}")
    if gt is not None and gt.ball_in_scene:
        parts.append(f"truth ({gt.ball_robot[0]:+.2f},{gt.ball_robot[1]:+.2f})")
    if beh is not None:
        parts.append(f"behaviour {beh.state_name}")
    return "  ".join(parts)


def detection_counts(pairs) -> dict:
    """pairs: (percept, gt) per frame, counted by the shared symmetric rule
    (eeball.evaluation.matching.confusion): a ball the detector is not expected to find
    (< 25 % visible or < 3 px) is neither a miss when it is not seen nor a hit when it is
    (`uncounted_misses`, `uncounted_accepts`); an accept off the ball is a false positive."""
    return confusion(pairs)


def model_errors(c: Collector):
    """Ball-model position error against the ground truth at the model's own time: the truth
    of the frames captured around model.utime, interpolated (the model is robot-relative, and
    the robot walks), for every valid model within a frame period of a frame with the ball."""
    truth = {}
    for g in c.gt.values():
        if g.ball_in_scene:
            truth[g.utime] = (g.ball_robot[0], g.ball_robot[1])
    times = sorted(truth)
    if not times:
        return []
    import bisect
    gap = 70_000                          # µs: about two frame periods at 30 Hz
    errors = []
    for _, m in c.models:
        if not m.valid:
            continue
        i = bisect.bisect_left(times, m.utime)
        if i < len(times) and times[i] == m.utime:
            x, y = truth[times[i]]
        elif 0 < i < len(times) and times[i] - times[i - 1] <= gap:
            t0, t1 = times[i - 1], times[i]
            w = (m.utime - t0) / (t1 - t0)
            (x0, y0), (x1, y1) = truth[t0], truth[t1]
            x, y = x0 + w * (x1 - x0), y0 + w * (y1 - y0)
        else:
            continue
        errors.append(math.hypot(m.position[0] - x, m.position[1] - y))
    return errors


def track_records(c: Collector, rate: float) -> list[list[dict]]:
    """The demo's frames as eeball-evaluate-sequences counts them (one sequence): per image with ground truth its
    percept and the newest ball model published up to its capture time (the model after that image's percept)."""
    import bisect
    models = sorted(((m.utime, i, m) for i, (_, m) in enumerate(c.models)), key=lambda x: (x[0], x[1]))
    times = [u for u, _, _ in models]
    keys = sorted((k for k in c.gt if k in c.percepts), key=lambda k: (c.gt[k].utime, k[0]))
    if not keys:
        return []
    t0 = c.gt[keys[0]].utime
    records = []
    for k in keys:
        g, (p, _) = c.gt[k], c.percepts[k]
        i = bisect.bisect_right(times, g.utime) - 1
        m = models[i][2] if i >= 0 else None
        truth = {"ball_in_scene": g.ball_in_scene, "ball_visible": g.ball_visible, "center": [g.center_x, g.center_y],
                 "radius": g.radius_px, "visibility": g.visibility, "visible_fraction": g.visible_fraction,
                 "ball_robot": list(g.ball_robot)}
        model = {"valid": bool(m.valid), "x": m.position[0], "y": m.position[1]} if m is not None else {"valid": False}
        records.append({"camera": k[0], "frame_id": round((g.utime - t0) * rate / 1e6), "ground_truth": truth,
                        "percept": {"seen": p.seen, "x": p.center_x, "y": p.center_y, "model": model}})
    return [records]


def annotate(path: Path, image, cands, percept):
    import cv2
    import numpy as np
    yuyv = np.frombuffer(image.data, np.uint8).reshape(image.height, image.row_stride)[:, : 2 * image.width]
    yuyv = yuyv.reshape(image.height, image.width, 2)
    ycrcb = np.empty((image.height, image.width, 3), np.uint8)
    ycrcb[:, :, 0] = yuyv[:, :, 0]
    u = yuyv[:, 0::2, 1]
    v = yuyv[:, 1::2, 1]
    ycrcb[:, 0::2, 2] = u
    ycrcb[:, 1::2, 2] = u
    ycrcb[:, 0::2, 1] = v
    ycrcb[:, 1::2, 1] = v
    rgb = cv2.cvtColor(ycrcb, cv2.COLOR_YCrCb2RGB)
    scale = 2 if image.width <= 320 else 1
    rgb = cv2.resize(rgb, None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST)
    for cand in cands.candidates:
        x0, y0, s = cand.box_x * scale, cand.box_y * scale, cand.box_size * scale
        colour = DECISION_COLOURS.get(cand.decision, (255, 255, 255))
        cv2.rectangle(rgb, (int(x0), int(y0)), (int(x0 + s), int(y0 + s)), colour, 1)
    if percept is not None and percept.seen:
        cv2.circle(rgb, (int(percept.center_x * scale), int(percept.center_y * scale)),
                   max(2, int(percept.radius_px * scale)), (0, 255, 0), 2)
    y = 14
    for d, name in DECISION_NAMES.items():
        cv2.putText(rgb, name, (6, y), cv2.FONT_HERSHEY_SIMPLEX, 0.45, DECISION_COLOURS[d], 1, cv2.LINE_AA)
        y += 16
    cv2.imwrite(str(path), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))


def ros2_summary(c: Collector, summary: dict, ros2_out: dict) -> dict:
    """What crossed the ROS 2 side and whether every frame is accounted for: each image the
    simulator rendered reached the bridge, which forwarded or rejected it (by reason); perception
    processed, dropped or rejected each forwarded one; each processed one came back over DDS."""
    with c.lock:
        b = c.bridge
        rendered = len(c.gt)
    out = {"images_rendered": rendered, **ros2_out}
    if b is not None:
        out["bridge"] = {"images_received": b.frames_received, "images_forwarded": b.frames_processed,
                         "rejected": dict(zip(b.reject_reasons, b.reject_counts))}
    frames = summary.get("frames", {})
    if b is not None and frames:
        perception_in = frames.get("received", 0)
        out["unaccounted"] = {
            "rendered_not_received_by_bridge": rendered - b.frames_received,
            "received_not_forwarded_or_rejected": b.frames_received - b.frames_processed - b.messages_rejected,
            "forwarded_not_received_by_perception": b.frames_processed - perception_in,
            "received_not_processed_dropped_or_rejected": perception_in - frames.get("processed", 0)
            - frames.get("dropped", 0) - frames.get("rejected", 0),
            "processed_without_percept_over_dds": frames.get("processed", 0) - ros2_out.get("percepts_over_dds", 0)}
    return out


def write_report(c: Collector, out: Path, args, ros2_out: dict | None = None) -> dict:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    out.mkdir(parents=True, exist_ok=True)
    with c.lock:
        pairs = [(p, c.gt[k]) for k, (p, _) in c.percepts.items() if k in c.gt]
        latencies = [(recv - c.image_arrival[k]) / 1000 for k, (p, recv) in c.percepts.items() if k in c.image_arrival]
        capture_latencies = [(recv - c.publish_utime[k]) / 1000 for k, (p, recv) in c.percepts.items()
                             if k in c.publish_utime]
        timings = list(c.timings)
        errors = model_errors(c)
        track = track_figures(track_records(c, args.rate), args.rate)
        states = [b.state_name for b in c.behaviour]
        kept = dict(c.kept)
        models = list(c.models)
        gts = sorted(((k[1], g) for k, g in c.gt.items() if k[0] == 0), key=lambda x: x[0])
    pose_source = "tf" if args.ros2 else "image" if args.pose_in_image else "kinematics"
    summary = {"duration_s": args.duration, "scenario": args.scenario, "prerendered": bool(args.prerender),
               "pose_source": pose_source, "frames_with_truth": len(pairs)}
    summary["detection"] = detection_counts(pairs)
    # image arrival (here, next to perception) -> percept arrival; and from the capture time
    # (image_t.utime; the simulator publishes 12 ms after it, as a camera delivers late)
    summary["latency_ms"] = {"median": percentile(latencies, 50), "p99": percentile(latencies, 99),
                             "max": max(latencies) if latencies else float("nan")}
    summary["capture_to_percept_ms"] = {"median": percentile(capture_latencies, 50),
                                        "p99": percentile(capture_latencies, 99)}
    summary["ball_model_error_m"] = {"mean": statistics.fmean(errors) if errors else float("nan"),
                                     "p90": percentile(errors, 90), "samples": len(errors)}
    # the figures of eeball-evaluate-sequences (its rule), over this run's frames
    summary["track"] = {k: track[k] for k in ("known_share", "error_m_mean", "reacquire_ms_median", "false_track_frames",
                                              "counted_frames", "reentries", "reentries_missed")}
    summary["behaviour_states"] = {s: states.count(s) for s in sorted(set(states))}
    modules = defaultdict(list)
    per_camera_total = defaultdict(list)
    for t in timings:
        if t.frames_processed == 0:
            continue
        for name, us in zip(t.module_names, t.module_us):
            modules[(t.camera, name)].append(us)
        per_camera_total[t.camera].append(t.total_us)
    summary["timing_us"] = {f"{'top' if cam == 0 else 'bottom'}/{name}": {"median": statistics.median(v), "max": max(v)}
                            for (cam, name), v in sorted(modules.items())}
    if timings:
        last = timings[-1]
        summary["frames"] = {"received": last.frames_received, "processed": last.frames_processed,
                             "dropped": last.frames_dropped, "rejected": last.messages_rejected}
        reasons = {}
        for t in timings:                 # counters per camera instance: the last record of each
            for name, n in zip(getattr(t, "reject_reasons", []), getattr(t, "reject_counts", [])):
                reasons[(t.camera, name)] = n
        summary["rejected_by_reason"] = {}
        for (_, name), n in sorted(reasons.items()):
            summary["rejected_by_reason"][name] = summary["rejected_by_reason"].get(name, 0) + n
        if hasattr(last, "robot_states_received"):
            summary["robot_states"] = {"received": last.robot_states_received,
                                       "rejected": last.robot_states_rejected}
    if args.ros2:
        summary["ros2"] = ros2_summary(c, summary, ros2_out or {})
    (out / "summary.json").write_text(json.dumps(summary, indent=2))

    known = "–" if track["known_share"] is None else f"{100 * track['known_share']:.1f} %"
    lines = [f"# Demo report ({args.scenario}, {args.duration:.0f} s, camera pose from {summary['pose_source']})", ""]
    d = summary["detection"]
    lines += [f"- frames with ground truth: {len(pairs)}",
              f"- detection: TP {d['tp']}, FP {d['fp']}, FN {d['fn']}, TN {d['tn']} — precision "
              f"{100 * d['precision']:.2f} %, recall {100 * d['recall']:.2f} % (balls ≥ 25 % visible, ≥ 3 px; "
              f"{d['uncounted_accepts']} accepts on and {d['uncounted_misses']} misses of smaller or more hidden "
              f"balls not counted)",
              f"- ball model error: mean {summary['ball_model_error_m']['mean']:.3f} m, "
              f"p90 {summary['ball_model_error_m']['p90']:.3f} m over {len(errors)} updates",
              f"- track (as eeball-evaluate-sequences counts it): ball known within 0.3 m in "
              f"{known} of "
              f"{track['counted_frames']} frames with a counted ball, mean error {track['error_m_mean']} m, "
              f"reacquired after a median {track['reacquire_ms_median']} ms ({track['reentries']} re-entries, "
              f"{track['reentries_missed']} missed), false-track frames {track['false_track_frames']}",
              f"- image publish → percept receipt: median {summary['latency_ms']['median']:.2f} ms, "
              f"p99 {summary['latency_ms']['p99']:.2f} ms, max {summary['latency_ms']['max']:.2f} ms "
              f"(from the capture time: median {summary['capture_to_percept_ms']['median']:.2f} ms)",
              f"- frames rejected: {summary.get('rejected_by_reason', {})}; robot states: "
              f"{summary.get('robot_states', {})}",
              f"- behaviour states: {summary['behaviour_states']}", "", "| module | median µs | max µs |", "|---|---:|---:|"]
    lines += [f"| {k} | {v['median']:.0f} | {v['max']} |" for k, v in summary["timing_us"].items()]
    (out / "summary.md").write_text("\n".join(lines) + "\n")

    if per_camera_total:
        plt.figure(figsize=(6, 3.5))
        for cam, v in per_camera_total.items():
            plt.hist([x / 1000 for x in v], bins=50, alpha=0.6, label="top" if cam == 0 else "bottom")
        plt.xlabel("perception time per frame (ms)")
        plt.ylabel("frames")
        plt.legend()
        plt.tight_layout()
        plt.savefig(out / "timing_histogram.png", dpi=100)
        plt.close()
    if gts:
        t0 = gts[0][1].utime
        plt.figure(figsize=(7, 4))
        plt.plot([(g.utime - t0) / 1e6 for _, g in gts if g.ball_in_scene],
                 [g.ball_robot[0] for _, g in gts if g.ball_in_scene], "k-", label="truth x")
        plt.plot([(g.utime - t0) / 1e6 for _, g in gts if g.ball_in_scene],
                 [g.ball_robot[1] for _, g in gts if g.ball_in_scene], "k--", label="truth y")
        mv = [m for _, m in models if m.valid]
        plt.plot([(m.utime - t0) / 1e6 for m in mv], [m.position[0] for m in mv], "b.", ms=3, label="model x")
        plt.plot([(m.utime - t0) / 1e6 for m in mv], [m.position[1] for m in mv], "r.", ms=3, label="model y")
        plt.xlabel("time (s)")
        plt.ylabel("robot-relative position (m)")
        plt.legend(loc="best", fontsize=8)
        plt.tight_layout()
        plt.savefig(out / "ball_track.png", dpi=100)
        plt.close()
    for name, (img, cands, percept) in kept.items():
        annotate(out / f"frame_{name}.png", img, cands, percept)
    return summary


class Ros2Side:
    """--ros2: the bridge, the simulator as a ROS 2 robot, and a Fast DDS subscriber of the percepts."""

    def __init__(self, report: Path):
        import os
        from eeball.ros2.pipe import CdrPipe, Topic, dds_loopback_env
        from eeball.ros2 import schemas
        os.environ.update(dds_loopback_env())      # every DDS process started from here stays on lo
        self.report = report
        self.stamps_ok = self.stamps_bad = 0
        self.lock = threading.Lock()
        self.sub = CdrPipe(subscribe=[Topic("/eeball/ball_percept", schemas.BALL_PERCEPT, "reliable")],
                           on_sample=self._on_percept, log_path=report / "ros2_subscriber.log")
        from eeball.ros2.cdr import decoder
        self.decode = decoder(schemas.BALL_PERCEPT)
        self.percepts = self.seen = 0

    def _on_percept(self, index, data):
        p = self.decode(data)
        with self.lock:
            self.percepts += 1
            self.seen += bool(p.seen)
            ok = p.header.frame_id == "base_footprint" and p.header.stamp.sec > 0
            self.stamps_ok += ok
            self.stamps_bad += not ok

    def start_bridge(self):
        return [Process([binary("ros2_bridge"), "--config", paths.config_dir() / "ros2" / "generic.toml",
                         "--url", URL, "--quiet"], log_path=self.report / "ros2_bridge.log")]

    def start_robot(self):
        log = self.report / "ros2_publisher.log"
        p = Process([sys.executable, "-m", "eeball.ros2.sim_robot", "--sim-url", SIM_URL, "--url", URL,
                     "--log", log], log_path=self.report / "ros2_sim_robot.log")
        end = time.monotonic() + 8
        while time.monotonic() < end and "ready" not in (log.read_text() if log.exists() else ""):
            time.sleep(0.1)
        return [p]

    def finish(self) -> dict:
        self.sub.close()
        return {"percepts_over_dds": self.percepts, "percepts_seen_over_dds": self.seen,
                "percepts_with_bad_header": self.stamps_bad}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--duration", type=float, default=20.0, help="seconds (default 20)")
    ap.add_argument("--scenario", default="walk_rolling", help="simulator scenario (see eeball-simulate)")
    ap.add_argument("--ros2", action="store_true",
                    help="the ROS 2 path: simulator -> ROS 2 topics over DDS -> ros2_bridge -> perception (pose from "
                         "/tf) -> localization -> ROS 2 percepts (docs/ros2.md)")
    ap.add_argument("--pose-in-image", action="store_true",
                    help="the old path: images carry their pose, perception takes it from image_t "
                         "(default: perception computes it from ROBOT_STATE)")
    ap.add_argument("--rate", type=float, default=30.0, help="frames per second per camera")
    ap.add_argument("--prerender", action="store_true",
                    help="render the whole run first (duration x rate ticks, 2 processes, ~0.77 MB per tick), then "
                         "stream it in real time: for a machine too busy to render 30 Hz live")
    ap.add_argument("--record", action="store_true", help="also record everything with lcm-logger (demo.lcmlog)")
    ap.add_argument("--report", type=Path, default=paths.reports_dir() / "demo")
    ap.add_argument("--host-network", action="store_true", help="(handled by demo.sh)")
    args = ap.parse_args(argv)
    if args.ros2 and args.pose_in_image:
        ap.error("--ros2 takes the pose from /tf; it cannot be combined with --pose-in-image")

    import lcm
    args.report.mkdir(parents=True, exist_ok=True)
    lc = lcm.LCM(URL)
    collector = Collector(lc, key_by_utime=args.ros2)
    ros2 = Ros2Side(args.report) if args.ros2 else None
    procs = []
    stop = threading.Event()

    def pump():
        while not stop.is_set():
            lc.handle_timeout(20)
    pump_thread = threading.Thread(target=pump, daemon=True)
    pump_thread.start()
    t0 = time.monotonic()
    try:
        if args.record:
            bin_dir = Path(lcm.__file__).resolve().parents[1] / "bin"
            procs.append(Process([bin_dir / "lcm-logger", "-q", "-f", "-l", URL, args.report / "demo.lcmlog"],
                                 log_path=args.report / "logger.log"))
        config = {"perception": ["--config", str(pose_in_image_config())]} if args.pose_in_image or args.ros2 else {}
        if ros2:
            procs += ros2.start_bridge()
        for name in ("perception", "localization", "behaviour"):
            procs.append(Process([binary(name), *config.get(name, []), "--url", URL],
                                 log_path=args.report / f"{name}.log"))
        time.sleep(0.5)
        if ros2:
            procs += ros2.start_robot()
        for p in procs:
            if not p.alive():
                print(f"demo: {Path(p.args[0]).name} exited early; see {args.report}", file=sys.stderr)
                return 1
        n_ticks = int(round(args.duration * args.rate))     # --prerender: the whole run, played once
        sim = Process([sys.executable, "-m", "eeball.sim.simulate", "--publish", "--scenario", args.scenario,
                       "--rate", str(args.rate), "--duration", str(args.duration),
                       "--url", SIM_URL if args.ros2 else URL, "--quiet",
                       "--pose-in-image" if args.pose_in_image or args.ros2 else "--no-pose-in-image",
                       *(["--pool", str(n_ticks), "--frames", str(n_ticks), "--workers", "2"] if args.prerender else [])],
                      log_path=args.report / "simulator.log")
        procs.append(sim)
        t0 = time.monotonic()
        tty, last_print = sys.stdout.isatty(), 0.0
        if args.prerender:
            print("demo: the simulator pre-renders the run ...", flush=True)
            while sim.alive() and not collector.gt:
                time.sleep(0.2)
            t0 = time.monotonic()
        while sim.alive():
            if tty:
                print("\r" + status_line(collector, t0)[:180].ljust(180), end="", flush=True)
            elif time.monotonic() - last_print >= 2.0:  # a log, not a terminal: a line every 2 s
                print(status_line(collector, t0), flush=True)
                last_print = time.monotonic()
            time.sleep(0.2)
            if any(not p.alive() for p in procs if p is not sim):
                print("\ndemo: a process died; see its log in", args.report, file=sys.stderr)
                return 1
        if sim.proc.returncode not in (0, None):
            print(f"\ndemo: the simulator failed; see {args.report / 'simulator.log'}", file=sys.stderr)
            return 1
        time.sleep(1.5 if ros2 else 0.5)  # let the last percepts arrive (and the bridge's next counters)
        print("\r" + status_line(collector, t0)[:180].ljust(180))
    except KeyboardInterrupt:
        print("\ndemo: interrupted, writing the report")
    finally:
        for p in reversed(procs):
            p.stop()
        stop.set()
        pump_thread.join()
        ros2_out = ros2.finish() if ros2 else None
    summary = write_report(collector, args.report, args, ros2_out)
    print((args.report / "summary.md").read_text())
    print(f"report: {args.report}/ (summary.md, summary.json, timing_histogram.png, ball_track.png, frame_*.png)")
    return 0 if summary.get("frames", {}).get("processed", 0) > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
