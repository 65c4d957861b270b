#!/usr/bin/env python3
"""Measure the scan-line ball candidates on simulator frames.

Renders ``--frames N`` scenes of seed ``--seed S`` (top and bottom camera each,
so 2N images), runs the perception process's candidate modules on them (the C++
module code through eeball.native; nothing is re-implemented here) and reports

* candidate recall: the share of balls at least 25 % visible (ground truth
  ``visible_fraction`` >= 0.25: inside the image and not hidden) and at least
  3 px in radius for which some candidate's patch box contains the ball centre,
  broken down by the quantised ``visibility`` (0.25 .. 1.0) and by distance;
* candidates per frame (mean, std, max) per camera and overall;
* run time per frame of the candidate stage (field colour, scan lines, field
  boundary, candidates; median and p99) for the upper and the lower camera,
  and the same with the patch extraction.

Seeds 101, 102 and 103 are the tuning seeds (docs/candidates.md); the default
seed 7 was never used for tuning.

    eeball-candidates-eval --seed 7 --frames 300 [--json] [--keep DIR]
"""
from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from eeball.evaluation.matching import percentile
from eeball.native import frames as NF

DEFAULT_SEED = 7
TUNING_SEEDS = (101, 102, 103)
MIN_VISIBILITY = 0.25
MIN_RADIUS = 3.0
DISTANCE_BINS = [(0.0, 1.0), (1.0, 2.0), (2.0, 3.0), (3.0, 4.5), (4.5, 6.0), (6.0, 1e9)]


def _render_chunk(args):
    seed, indices, out = args
    import cv2  # noqa: PLC0415
    from eeball import sim  # noqa: PLC0415
    lines = []
    for i in indices:
        for cam in (0, 1):
            rgb, fields, gt = sim.render_frame(seed, i, cam)
            name = f"images/{i:06d}_{'top' if cam == 0 else 'bottom'}.png"
            cv2.imwrite(str(Path(out) / name), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
            rec = {"file": name, "frame_id": i, "utime": sim.file_utime(i), **fields, "ground_truth": gt}
            lines.append((i, cam, json.dumps(rec)))
    return lines


def render(seed: int, frames: int, out: Path, jobs: int) -> None:
    """Writes the simulator's folder format (frames.jsonl + images/)."""
    if not os.environ.get("CANDIDATES_EVAL_API"):
        cmd = [sys.executable, "-m", "eeball.sim.simulate", "--seed", str(seed), "--frames", str(frames), "--out", str(out)]
        r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if r.returncode == 0 and (out / "frames.jsonl").exists():
            return
        print(f"candidates_eval: simulate.py failed ({r.stderr.strip()[-300:]}); using the Python API",
              file=sys.stderr)
    (out / "images").mkdir(parents=True, exist_ok=True)
    idx = list(range(frames))
    chunks = [(seed, idx[k::jobs], str(out)) for k in range(jobs)]
    lines = []
    if jobs > 1:
        with ProcessPoolExecutor(jobs) as ex:
            for part in ex.map(_render_chunk, chunks):
                lines.extend(part)
    else:
        lines = _render_chunk(chunks[0])
    lines.sort()
    with open(out / "frames.jsonl", "w") as f:
        for _, _, line in lines:
            f.write(line + "\n")


def contains(cand, u, v):
    x0, y0, s = cand["box"]
    return x0 <= u <= x0 + s and y0 <= v <= y0 + s


def evaluate(frames: list[dict]) -> dict:
    by_vis: dict[float, list[int]] = {}
    by_dist: dict[str, list[int]] = {}
    by_cam: dict[int, list[int]] = {0: [0, 0], 1: [0, 0]}
    counts = {0: [], 1: []}
    stage = {0: [], 1: []}
    total = {0: [], 1: []}
    rank = []
    hits = balls = 0
    hits50 = balls50 = 0
    misses = []
    for fr in frames:
        cam = int(fr["camera"])
        cands = fr["candidates"]
        counts[cam].append(len(cands))
        stage[cam].append(fr["timing_us"]["candidates"] / 1000.0)
        total[cam].append(fr["timing_us"]["total"] / 1000.0)
        gt = fr.get("ground_truth") or {}
        if not gt.get("ball_visible"):
            continue
        # "at least 25 % visible": the exact visible share (image border and occlusion), when the
        # simulator gives it; the quantised visibility (any visible ball is >= 0.25) is the bucket
        vis = float(gt.get("visibility", 0.0))
        frac = float(gt.get("visible_fraction", vis))
        radius = float(gt.get("radius", 0.0))
        if frac < MIN_VISIBILITY or radius < MIN_RADIUS:
            continue
        u, v = gt["center"]
        k = next((i for i, c in enumerate(cands) if contains(c, u, v)), -1)
        hit = k >= 0
        balls += 1
        hits += hit
        if frac >= 0.5:
            balls50 += 1
            hits50 += hit
        if hit:
            rank.append(k)
        else:
            misses.append({"file": fr["file"], "center": [round(u, 1), round(v, 1)], "radius": round(radius, 1),
                           "visibility": vis, "concealed": gt.get("concealed"),
                           "distance": round(math.hypot(*gt.get("ball_robot", [0, 0])), 2)})
        by_vis.setdefault(vis, [0, 0])
        by_vis[vis][0] += hit
        by_vis[vis][1] += 1
        d = math.hypot(*gt.get("ball_robot", [0.0, 0.0]))
        for lo, hi in DISTANCE_BINS:
            if lo <= d < hi:
                key = f"{lo:g}-{hi:g}m" if hi < 1e8 else f">{lo:g}m"
                by_dist.setdefault(key, [0, 0])
                by_dist[key][0] += hit
                by_dist[key][1] += 1
        by_cam[cam][0] += hit
        by_cam[cam][1] += 1
    allc = counts[0] + counts[1]

    def rate(hn):
        return round(hn[0] / hn[1], 4) if hn[1] else None

    return {
        "images": len(frames),
        "balls": balls,
        "candidate_recall": round(hits / balls, 4) if balls else None,
        "candidate_recall_vis50": round(hits50 / balls50, 4) if balls50 else None,
        "recall_by_visibility": {f"{k:g}": {"recall": rate(v), "balls": v[1]} for k, v in sorted(by_vis.items())},
        "recall_by_distance": {k: {"recall": rate(v), "balls": v[1]}
                               for k, v in sorted(by_dist.items(), key=lambda kv: float(kv[0].strip(">").split("-")[0].rstrip("m")))},
        "recall_top": rate(by_cam[0]),
        "recall_bottom": rate(by_cam[1]),
        "hit_rank_mean": round(statistics.mean(rank), 2) if rank else None,
        "candidates_per_frame_mean": round(statistics.mean(allc), 2) if allc else 0.0,
        "candidates_per_frame_std": round(statistics.pstdev(allc), 2) if allc else 0.0,
        "candidates_per_frame_max": max(allc) if allc else 0,
        "candidates_per_frame_mean_top": round(statistics.mean(counts[0]), 2) if counts[0] else 0.0,
        "candidates_per_frame_mean_bottom": round(statistics.mean(counts[1]), 2) if counts[1] else 0.0,
        "frame_ms_median_top": round(percentile(stage[0], 50, empty=0.0), 4),
        "frame_ms_p99_top": round(percentile(stage[0], 99, empty=0.0), 4),
        "frame_ms_median_bottom": round(percentile(stage[1], 50, empty=0.0), 4),
        "frame_ms_p99_bottom": round(percentile(stage[1], 99, empty=0.0), 4),
        "with_patches_ms_median_top": round(percentile(total[0], 50, empty=0.0), 4),
        "with_patches_ms_p99_top": round(percentile(total[0], 99, empty=0.0), 4),
        "with_patches_ms_median_bottom": round(percentile(total[1], 50, empty=0.0), 4),
        "with_patches_ms_p99_bottom": round(percentile(total[1], 99, empty=0.0), 4),
        "misses": misses[:20],
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, default=DEFAULT_SEED)
    ap.add_argument("--frames", type=int, default=200, help="scenes; each gives a top and a bottom image")
    ap.add_argument("--json", action="store_true", help="one JSON object on stdout")
    ap.add_argument("--keep", type=Path, help="render into / reuse this folder and keep it")
    ap.add_argument("--config", type=Path, help="TOML with [parameters.<Module>] (default: code defaults)")
    ap.add_argument("--repeat", type=int, default=3, help="runs per image; each module's median run is timed")
    ap.add_argument("--jobs", type=int, default=2, help="render processes")
    args = ap.parse_args(argv)
    if args.seed in TUNING_SEEDS:
        print(f"candidates_eval: warning: seed {args.seed} is a tuning seed", file=sys.stderr)

    tmp = None
    if args.keep:
        data = args.keep
        data.mkdir(parents=True, exist_ok=True)
    else:
        tmp = tempfile.mkdtemp(prefix="candidates_eval_")
        data = Path(tmp)
    try:
        t0 = time.time()
        meta = data / "eval_meta.json"
        fresh = not (meta.exists() and json.loads(meta.read_text()) == {"seed": args.seed, "frames": args.frames}
                     and (data / "frames.jsonl").exists())
        if fresh:
            render(args.seed, args.frames, data, max(1, args.jobs))
            meta.write_text(json.dumps({"seed": args.seed, "frames": args.frames}))
        t1 = time.time()
        # the candidate modules on one core (as on the robot: one core per camera process)
        cpus = os.sched_getaffinity(0)
        os.sched_setaffinity(0, {min(cpus)})
        try:
            frames, _, _ = NF.candidates_of_folder(data, config=args.config, repeat=max(1, args.repeat))
        finally:
            os.sched_setaffinity(0, cpus)
        res = {"seed": args.seed, "frames": args.frames, **evaluate(frames),
               "render_s": round(t1 - t0, 1), "extract_s": round(time.time() - t1, 1)}
    finally:
        if tmp:
            shutil.rmtree(tmp, ignore_errors=True)

    if args.json:
        print(json.dumps(res))
        return 0
    print(f"candidates_eval: seed {res['seed']}, {res['images']} images, {res['balls']} balls "
          f">= {MIN_VISIBILITY:.0%} visible and >= {MIN_RADIUS:g} px")
    print(f"  candidate recall {res['candidate_recall']}  (>= 50 % visible: {res['candidate_recall_vis50']}; "
          f"top {res['recall_top']}, bottom {res['recall_bottom']})")
    print("  by visibility: " + ", ".join(f"{k}: {v['recall']} ({v['balls']})" for k, v in res["recall_by_visibility"].items()))
    print("  by distance:   " + ", ".join(f"{k}: {v['recall']} ({v['balls']})" for k, v in res["recall_by_distance"].items()))
    print(f"  candidates per frame {res['candidates_per_frame_mean']} +- {res['candidates_per_frame_std']} "
          f"(max {res['candidates_per_frame_max']}; top {res['candidates_per_frame_mean_top']}, "
          f"bottom {res['candidates_per_frame_mean_bottom']})")
    print(f"  candidate stage ms: top median {res['frame_ms_median_top']} p99 {res['frame_ms_p99_top']}, "
          f"bottom median {res['frame_ms_median_bottom']} p99 {res['frame_ms_p99_bottom']}")
    print(f"  with patches ms:    top median {res['with_patches_ms_median_top']}, "
          f"bottom median {res['with_patches_ms_median_bottom']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
