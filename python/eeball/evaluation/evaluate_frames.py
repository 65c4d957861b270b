#!/usr/bin/env python3
"""Frame-level evaluation of the whole perception graph on simulator frames.

Renders ``--frames N`` scenes of seed ``--seed S`` (top and bottom camera each, so 2N images;
cached under ``data/evaluate_frames/seed_S``, git-ignored, and reused for any N up to what it holds), runs the real perception graph in C++ on
them (``run_perception``: the candidate stage of ``config/perception/candidates.toml`` and the
EarlyExitBallDetector, one percept per image, no ball prediction) and counts by the shared rule
of ``eeball.evaluation.matching``:

* every ball at least 25 % visible (exact ``visible_fraction``) and at least 3 px in radius is a
  positive, found or not; it is a hit when the frame's accept lies within max(radius, 4 px) of
  its centre, else a miss;
* ``fp_frames``: images where something that is not the ball was accepted (an accept farther
  than max(radius, 4 px) from the visible ball's centre, or any accept without a visible ball);
  such an image with a counted ball is a miss as well;
* an accept on a ball that does not count (e.g. 10 % visible, or 2 px) is neither a hit nor a
  false positive: ``uncounted_accepts``; such a ball not accepted is neither a miss nor a true
  negative: ``uncounted_misses``.

Recall is reported overall, by distance (``recall_by_distance_m``: "0-1", "1-2", "2-3",
"3-4.5", "4.5-6", "6+" m, ball to robot on the ground), by visible share ("25-50", "50-75",
"75-100" %) and by camera.

``--format nv12`` renders the same scenes as NV12 4:2:0 frames (the Booster K1 camera's layout, raw
files; cached under ``data/evaluate_frames/seed_S_nv12``) and the graph reads them as NV12, without
a conversion; the default ``yuyv`` is the NAO camera's 4:2:2.

    eeball-evaluate-frames --seed S --frames N [--format yuyv|nv12] [--json] [--models DIR]
    eeball-evaluate-frames --coco ANNOTATIONS.json [--images DIR] [--poses SIDECAR.json] [--json] [--models DIR]

``--coco``: a team's own labelled images instead of the simulator's (eeball.training.coco: the ball boxes and each
image's camera matrix); the ball's distance comes from its box centre through the camera matrix onto the ground.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import math
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from eeball import paths
from eeball.bus.procstat import cpu_model
from eeball.evaluation.matching import MIN_RADIUS, MIN_VISIBILITY, Percept, Truth, confusion, judge, visible_share

DISTANCE_BUCKETS = [("0-1", 0.0, 1.0), ("1-2", 1.0, 2.0), ("2-3", 2.0, 3.0), ("3-4.5", 3.0, 4.5),
                    ("4.5-6", 4.5, 6.0), ("6+", 6.0, math.inf)]
VISIBILITY_BUCKETS = [("25-50", 0.25, 0.5), ("50-75", 0.5, 0.75), ("75-100", 0.75, math.inf)]
CAMERAS = {0: "top", 1: "bottom"}


def bucket(value: float, buckets) -> str | None:
    for name, lo, hi in buckets:
        if lo <= value < hi:
            return name
    return None


def ball_distance(gt: dict) -> float:
    br = gt.get("ball_robot") or (math.nan, math.nan)
    return math.hypot(float(br[0]), float(br[1]))


def evaluate(records) -> dict:
    """records: dicts with ``camera`` (0 top, 1 bottom), ``ground_truth`` (the simulator's dict)
    and ``percept`` (``seen``, ``x``, ``y``); optionally ``file`` and ``us``. Pure counting."""
    def new():
        return {"hits": 0, "balls": 0}

    by_dist = {name: new() for name, _, _ in DISTANCE_BUCKETS}
    by_vis = {name: new() for name, _, _ in VISIBILITY_BUCKETS}
    by_cam = {name: new() for name in CAMERAS.values()}
    pairs, fp_files, miss_files, us = [], [], [], {"top": [], "bottom": []}
    fp_with_ball = 0
    miss_status: dict[str, int] = {}
    for r in records:
        gt = Truth(r.get("ground_truth") or {})
        p = r.get("percept") or {}
        percept = Percept(bool(p.get("seen")), float(p.get("x", math.nan)), float(p.get("y", math.nan)))
        pairs.append((percept, gt))
        o = judge(percept, gt)
        cam = CAMERAS.get(int(r.get("camera", 0)), "top")
        if "us" in p:
            us[cam].append(float(p["us"]) / 1000.0)
        if o.fp:
            fp_with_ball += o.counted
            fp_files.append({"file": r.get("file"), "camera": cam, "accept": [round(percept.center_x, 1),
                                                                              round(percept.center_y, 1)],
                             "ball_visible": gt.ball_visible})
        if not o.counted:
            continue
        if o.miss:
            # why: the candidate stage found nothing, the CNN rejected every candidate, or it accepted
            # something else (seen)
            status = str(p.get("status", "seen" if percept.seen else "unknown"))
            miss_status[status] = miss_status.get(status, 0) + 1
            miss_files.append({"file": r.get("file"), "camera": cam, "status": status, "radius": round(gt.radius_px, 1),
                               "visible_fraction": round(visible_share(gt), 2),
                               "distance_m": round(ball_distance(r["ground_truth"]), 2)})
        keys = [(by_dist, bucket(ball_distance(r["ground_truth"]), DISTANCE_BUCKETS)),
                (by_vis, bucket(visible_share(gt), VISIBILITY_BUCKETS)), (by_cam, cam)]
        for table, key in keys:
            if key is not None:
                table[key]["balls"] += 1
                table[key]["hits"] += o.hit

    def rates(table):
        return {k: (round(v["hits"] / v["balls"], 4) if v["balls"] else None) for k, v in table.items()}

    c = confusion(pairs)
    return {
        "frames": len(pairs),
        "positives": c["positives"],
        "hits": c["tp"],
        "misses": c["fn"],
        "misses_by_status": dict(sorted(miss_status.items())),
        "recall": round(c["recall"], 4) if c["positives"] else None,
        "recall_by_distance_m": rates(by_dist),
        "recall_by_visibility_pct": rates(by_vis),
        "recall_by_camera": rates(by_cam),
        "balls_by_distance_m": {k: v["balls"] for k, v in by_dist.items()},
        "balls_by_visibility_pct": {k: v["balls"] for k, v in by_vis.items()},
        "balls_by_camera": {k: v["balls"] for k, v in by_cam.items()},
        "fp_frames": c["fp"],
        "fp_frames_with_counted_ball": fp_with_ball,
        "uncounted_accepts": c["uncounted_accepts"],
        "uncounted_misses": c["uncounted_misses"],
        "tn_frames": c["tn"],
        "precision": round(c["precision"], 4),
        "graph_ms_median": {k: (round(statistics.median(v), 3) if v else None) for k, v in us.items()},
        "fp_examples": fp_files[:20],
        "miss_examples": miss_files[:20],
    }


FORMATS = ("yuyv", "nv12")


def cache_dir(seed: int, fmt: str = "yuyv") -> Path:
    return paths.root() / "data" / "evaluate_frames" / (f"seed_{seed}" if fmt == "yuyv" else f"seed_{seed}_{fmt}")


def frame_format(record: dict) -> str:
    """The pixel format of one frames.jsonl record (eeball-simulate writes "pixel_format" for NV12 only)."""
    return record.get("pixel_format", "yuyv")


def complete_scenes(lines: list[str]) -> int:
    """Scenes 0, 1, ... with both cameras at the start of frames.jsonl (the simulator writes them
    in order, top then bottom)."""
    n = 0
    for k in range(0, len(lines) - 1, 2):
        a, b = json.loads(lines[k]), json.loads(lines[k + 1])
        if a.get("frame_id") != n or b.get("frame_id") != n or a.get("camera") != 0 or b.get("camera") != 1:
            break
        n += 1
    return n


def render(seed: int, frames: int, out: Path, workers: int, fmt: str = "yuyv") -> None:
    """Makes out/frames.jsonl start with scenes 0 .. frames-1 of the seed (the random scenario:
    every scene depends on (seed, index) only, so a cache of more scenes serves fewer, and missing
    scenes are rendered with eeball-simulate --start and appended), in pixel format fmt."""
    out.mkdir(parents=True, exist_ok=True)
    fj = out / "frames.jsonl"
    lines = [line for line in fj.read_text().splitlines() if line.strip()] if fj.exists() else []
    if lines and frame_format(json.loads(lines[0])) != fmt:
        raise SystemExit(f"evaluate_frames: {out} holds {frame_format(json.loads(lines[0]))} frames, not {fmt}")
    have = complete_scenes(lines)
    if have >= frames:
        return
    part = out / "part"
    shutil.rmtree(part, ignore_errors=True)
    cmd = [sys.executable, "-m", "eeball.sim.simulate", "--seed", str(seed), "--start", str(have),
           "--frames", str(frames - have), "--out", str(part), "--workers", str(max(1, workers)), "--quiet",
           "--pixel-format", fmt]
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0 or not (part / "frames.jsonl").exists():
        raise SystemExit(f"evaluate_frames: eeball-simulate failed: {r.stderr.strip()[-500:]}")
    (out / "images").mkdir(exist_ok=True)
    for img in (part / "images").iterdir():
        img.replace(out / "images" / img.name)
    new = [line for line in (part / "frames.jsonl").read_text().splitlines() if line.strip()]
    tmp = out / "frames.jsonl.tmp"
    tmp.write_text("".join(line + "\n" for line in lines[:2 * have] + new))
    tmp.replace(fj)
    shutil.rmtree(part, ignore_errors=True)


def find_binary() -> Path:
    try:
        return paths.binary("run_perception")
    except paths.NotBuilt as e:
        raise SystemExit(f"evaluate_frames: {e}") from None


def model_files(models: Path) -> dict:
    out = {"dir": str(models)}
    for name in ("ball_stage1.eenn", "ball_stage2.eenn"):
        f = models / name
        out[name] = hashlib.sha256(f.read_bytes()).hexdigest()[:16] if f.exists() else None
    return out


def detector_config(params: dict[str, str], folder: Path) -> Path:
    """The candidate stage's config (config/perception/candidates.toml) with [parameters.EarlyExitBallDetector]
    set to params (TOML values as written, e.g. {"mirrorCheck": "true"}), written into folder."""
    base = (paths.config_dir() / "perception" / "candidates.toml").read_text()
    if "[parameters.EarlyExitBallDetector]" in base:
        raise SystemExit("evaluate_frames: candidates.toml has its own [parameters.EarlyExitBallDetector]; "
                         "--detector cannot add to it")
    f = folder / "candidates_detector.toml"
    f.write_text(base.rstrip("\n") + "\n\n[parameters.EarlyExitBallDetector]\n" +
                 "".join(f"{k} = {v}\n" for k, v in params.items()))
    return f


def run(seed: int, frames: int, models: Path | None, workers: int, sim_dir: Path | None = None,
        detector: dict[str, str] | None = None, fmt: str = "yuyv") -> dict:
    data = sim_dir or cache_dir(seed, fmt)
    t0 = time.time()
    render(seed, frames, data, workers, fmt)
    t1 = time.time()
    cmd = [str(find_binary()), "--sim", str(data), "--limit", str(2 * frames), "--quiet"]
    if models:
        cmd += ["--models", str(models)]
    with tempfile.TemporaryDirectory(prefix="evaluate_frames_") as tmp:
        if detector:
            cmd += ["--config", str(detector_config(detector, Path(tmp)))]
        percepts = run_percepts(cmd, Path(tmp))
    with open(data / "frames.jsonl") as f:
        truth = [json.loads(line) for line in f if line.strip()][:2 * frames]
    if len(truth) != len(percepts):
        raise SystemExit(f"evaluate_frames: {len(truth)} frames but {len(percepts)} percepts")
    records = []
    for t, p in zip(truth, percepts):
        if t["file"] != p["file"]:
            raise SystemExit(f"evaluate_frames: frame order differs ({t['file']} vs {p['file']})")
        records.append({"file": t["file"], "camera": t.get("camera", 0), "ground_truth": t.get("ground_truth"),
                        "percept": p})
    res = evaluate(records)
    return {"seed": seed, "scenes": frames, "format": fmt, **res,
            "models": model_files(models or paths.models_dir()), "detector_parameters": detector or {},
            "criterion": {"min_visible_fraction": MIN_VISIBILITY, "min_radius_px": MIN_RADIUS,
                          "match_px": "max(radius, 4)"},
            "cpu": cpu_model(platform.processor() or "unknown"), "render_s": round(t1 - t0, 1), "perception_s": round(time.time() - t1, 1)}


def run_percepts(cmd: list[str], tmp: Path) -> list[dict]:
    """run_perception (cmd without --out) into tmp/percepts.jsonl: one percept dict per frame."""
    out = tmp / "percepts.jsonl"
    r = subprocess.run(cmd + ["--out", str(out)], capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"evaluate_frames: run_perception failed ({r.returncode}): {r.stderr.strip()[-800:]}")
    return [json.loads(line) for line in out.read_text().splitlines() if line.strip()]


def run_coco(coco: Path, images: Path | None, poses: Path | None, models: Path | None,
             detector: dict[str, str] | None = None) -> dict:
    """The same graph and counting on a team's own COCO-labelled images."""
    from eeball.training import coco as C
    records_in = C.frame_records(coco, images, poses)
    t0 = time.time()
    with tempfile.TemporaryDirectory(prefix="evaluate_frames_coco_") as tmp:
        (Path(tmp) / "frames.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records_in))
        cmd = [str(find_binary()), "--sim", tmp, "--quiet"]
        if models:
            cmd += ["--models", str(models)]
        if detector:
            cmd += ["--config", str(detector_config(detector, Path(tmp)))]
        percepts = run_percepts(cmd, Path(tmp))
    if len(percepts) != len(records_in):
        raise SystemExit(f"evaluate_frames: {len(records_in)} images but {len(percepts)} percepts")
    records = [{"file": t["file"], "camera": t["camera"], "ground_truth": t["ground_truth"], "percept": p}
               for t, p in zip(records_in, percepts)]
    res = evaluate(records)
    return {"coco": str(coco), "scenes": None, "images_without_pose": sum(1 for t in records_in if "fx" not in t),
            **res, "models": model_files(models or paths.models_dir()), "detector_parameters": detector or {},
            "criterion": {"min_visible_fraction": MIN_VISIBILITY, "min_radius_px": MIN_RADIUS,
                          "match_px": "max(radius, 4)"},
            "cpu": cpu_model(platform.processor() or "unknown"), "perception_s": round(time.time() - t0, 1)}


def table(res: dict) -> str:
    def pct(v):
        return "–" if v is None else f"{100 * v:.1f} %"
    lines = ["| group | balls | recall |", "|---|---:|---:|",
             f"| all | {res['positives']} | {pct(res['recall'])} |"]
    for k, v in res["recall_by_distance_m"].items():
        lines.append(f"| distance {k} m | {res['balls_by_distance_m'][k]} | {pct(v)} |")
    for k, v in res["recall_by_visibility_pct"].items():
        lines.append(f"| visible {k} % | {res['balls_by_visibility_pct'][k]} | {pct(v)} |")
    for k, v in res["recall_by_camera"].items():
        lines.append(f"| {k} camera | {res['balls_by_camera'][k]} | {pct(v)} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 epilog="Counting rule: eeball.evaluation.matching")
    ap.add_argument("--seed", type=int, help="simulator seed (use one never used for training)")
    ap.add_argument("--coco", type=Path, help="a team's own COCO-labelled images instead of the simulator's")
    ap.add_argument("--images", type=Path, help="image folder of --coco (default: its folder)")
    ap.add_argument("--poses", type=Path, help="--coco: sidecar with each image's camera matrix (eeball.training.coco)")
    ap.add_argument("--frames", type=int, default=300, help="scenes; each gives a top and a bottom image")
    ap.add_argument("--models", type=Path, help="folder with ball_stage1.eenn and ball_stage2.eenn "
                    "(default: the data root's config/models)")
    ap.add_argument("--format", choices=FORMATS, default=None,
                    help="the camera's pixel format the graph reads: yuyv (NAO, default) or nv12 (Booster K1)")
    ap.add_argument("--json", action="store_true", help="one JSON object on stdout")
    ap.add_argument("--workers", type=int, default=2, help="render processes")
    ap.add_argument("--sim", type=Path, help="use / render into this folder instead of the cache under data/")
    ap.add_argument("--detector", action="append", default=[], metavar="KEY=VALUE",
                    help="an EarlyExitBallDetector parameter for this run, e.g. mirrorCheck=true (repeatable)")
    args = ap.parse_args(argv)
    detector = {}
    for kv in args.detector:
        k, sep, v = kv.partition("=")
        if not sep or not k.strip() or not v.strip():
            ap.error(f"--detector {kv!r}: expected KEY=VALUE")
        detector[k.strip()] = v.strip()
    if (args.seed is None) == (args.coco is None):
        ap.error("give exactly one of --seed and --coco")
    if args.coco:
        res = run_coco(args.coco.resolve(), args.images, args.poses, args.models.resolve() if args.models else None,
                       detector or None)
        res = {"command": f"eeball-evaluate-frames --coco {args.coco}", **res}
        if args.json:
            print(json.dumps(res))
            return 0
        print(f"evaluate_frames: {res['frames']} images of {args.coco} ({res['images_without_pose']} without a pose), "
              f"models {res['models']['dir']}, CPU {res['cpu']}")
        print(f"  {res['positives']} balls: {res['hits']} hits, {res['misses']} misses {res['misses_by_status']}; "
              f"fp_frames {res['fp_frames']}")
        print(table(res))
        return 0
    res = run(args.seed, args.frames, args.models.resolve() if args.models else None, args.workers, args.sim,
              detector or None, args.format or "yuyv")
    cmd = ["eeball-evaluate-frames", "--seed", str(args.seed), "--frames", str(args.frames)]
    if args.format:
        cmd += ["--format", args.format]
    if args.models:
        cmd += ["--models", str(args.models)]
    cmd += [f"--detector {k}={v}" for k, v in detector.items()]
    res = {"command": " ".join(cmd), **res}
    if args.json:
        print(json.dumps(res))
        return 0
    print(f"evaluate_frames: seed {res['seed']}, {res['frames']} images ({res['scenes']} scenes x 2 cameras, "
          f"{res['format']}), "
          f"models {res['models']['dir']}, CPU {res['cpu']}")
    print(f"  {res['positives']} balls >= {MIN_VISIBILITY:.0%} visible and >= {MIN_RADIUS:g} px: "
          f"{res['hits']} hits, {res['misses']} misses {res['misses_by_status']}")
    print(f"  fp_frames {res['fp_frames']} ({res['fp_frames_with_counted_ball']} of them with a counted ball); "
          f"uncounted_accepts {res['uncounted_accepts']}, uncounted_misses {res['uncounted_misses']}, "
          f"tn_frames {res['tn_frames']}")
    print(table(res))
    return 0


if __name__ == "__main__":
    sys.exit(main())
