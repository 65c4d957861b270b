#!/usr/bin/env python3
"""Sequence-level evaluation: the perception graph and the ball model in one loop, frame after frame.

Renders ``--sequences N`` time-coherent simulator sequences of seed ``--seed S`` (the scenarios of
``eeball.sim.scenarios``, cycled: standing and walking, the ball still, rolling and kicked, the head and the
body turning, the ball leaving and re-entering the view, a robot walking across in front of it, far balls;
both cameras; cached under ``data/evaluate_sequences/seed_S``, git-ignored), runs each through the real C++
graph with the ball model in the same process (``run_perception --track``: after every image the ball model
takes the percept and the odometry, and the next image's graph gets its prediction back), once
``with_prediction`` and once ``without_prediction`` (the model still runs, the graph gets nothing back), on the
same frames, and counts:

* per image, the rule of ``eeball-evaluate-frames`` (``eeball.evaluation.matching``): ``frames``, ``recall``,
  ``recall_by_distance_m``, ``fp_frames`` and the rest of its figures;
* ``track.known_share``: of the images with a counted ball, the share where the ball model (after that image's
  update) is valid and within 0.3 m of the true ball; ``track.error_m_mean``: the model's mean distance to the
  true ball over the images with a counted ball where the model is valid;
* ``track.reacquire_ms_median``: per re-entry (a tick where either camera has a counted ball after at least
  0.5 s with none), the time to the first hit in either camera; re-entries without a hit before the ball is gone
  again are counted in ``track.reentries_missed``;
* ``track.false_track_frames``: images where the model is valid but there is no ball in the scene, or the
  model's ball is more than 1 m from the true one.

    eeball-evaluate-sequences --seed S --sequences N [--ticks T] [--json] [--detector K=V] [--predictor K=V]
"""
from __future__ import annotations

import argparse
import json
import math
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from eeball import paths
from eeball.bus.procstat import cpu_model
from eeball.evaluation.evaluate_frames import evaluate, find_binary, model_files
from eeball.evaluation.matching import Percept, Truth, judge

SEQUENCE_SCENARIOS = ("static", "rolling", "lost_and_found", "walk_rolling", "crossing", "far", "no_ball")
KNOWN_M = 0.3            # the model "knows" the ball within this distance
FALSE_TRACK_M = 1.0      # a valid model farther than this from the true ball holds a ball where there is none
REENTRY_GAP_S = 0.5      # a re-entry: a counted ball after at least this long without one
VARIANTS = ("with_prediction", "without_prediction")


def sequence_seed(seed: int, index: int) -> int:
    return int(seed) * 1000 + int(index)


def cache_dir(seed: int) -> Path:
    return paths.root() / "data" / "evaluate_sequences" / f"seed_{seed}"


def render_sequence(seed: int, index: int, scenario: str, ticks: int, out: Path, workers: int) -> None:
    """out/frames.jsonl with ticks x 2 images of the scenario (reused when it is complete)."""
    fj = out / "frames.jsonl"
    meta = out / "meta.json"
    if fj.exists() and meta.exists():
        m = json.loads(meta.read_text())
        lines = [line for line in fj.read_text().splitlines() if line.strip()]
        if (m.get("seed") == sequence_seed(seed, index) and m.get("scenario") == scenario and m.get("frames") == ticks
                and len(lines) == 2 * ticks and "odometry" in json.loads(lines[0])):
            return
    cmd = [sys.executable, "-m", "eeball.sim.simulate", "--seed", str(sequence_seed(seed, index)), "--scenario",
           scenario, "--frames", str(ticks), "--out", str(out), "--workers", str(max(1, workers)), "--quiet"]
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0 or not fj.exists():
        raise SystemExit(f"evaluate_sequences: eeball-simulate failed: {r.stderr.strip()[-500:]}")


def graph_config(detector: dict[str, str], predictor: dict[str, str], folder: Path) -> Path:
    """The candidate stage's config with the detector's and the prediction's parameters of this run."""
    base = (paths.config_dir() / "perception" / "candidates.toml").read_text().rstrip("\n") + "\n"
    for name, params in (("EarlyExitBallDetector", detector), ("BallPredictionProvider", predictor)):
        if params:
            if f"[parameters.{name}]" in base:
                raise SystemExit(f"evaluate_sequences: candidates.toml has its own [parameters.{name}]")
            base += f"\n[parameters.{name}]\n" + "".join(f"{k} = {v}\n" for k, v in params.items())
    f = folder / "sequence_graph.toml"
    f.write_text(base)
    return f


def run_graph(data: Path, config: Path, feedback: bool, models: Path | None, out: Path) -> list[dict]:
    cmd = [str(find_binary()), "--sim", str(data), "--track", "--quiet", "--config", str(config), "--out", str(out)]
    if not feedback:
        cmd.append("--no-feedback")
    if models:
        cmd += ["--models", str(models)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"evaluate_sequences: run_perception failed ({r.returncode}): {r.stderr.strip()[-800:]}")
    return [json.loads(line) for line in out.read_text().splitlines() if line.strip()]


def model_error(record: dict) -> float | None:
    """The model's distance to the true ball (robot-relative, m); None when the model or the ball is absent."""
    m = (record.get("percept") or {}).get("model") or {}
    gt = record.get("ground_truth") or {}
    if not m.get("valid") or not gt.get("ball_in_scene"):
        return None
    br = gt.get("ball_robot") or (math.nan, math.nan)
    return math.hypot(float(m["x"]) - float(br[0]), float(m["y"]) - float(br[1]))


def track_figures(sequences: list[list[dict]], rate: float) -> dict:
    """The track figures over sequences (each a list of records in time order, two images per tick)."""
    counted = known = false_track = 0
    errors, reacquire_ms = [], []
    missed = 0
    gap_ticks = max(1, round(REENTRY_GAP_S * rate))
    for records in sequences:
        ticks: dict[int, dict] = {}
        for r in records:
            gt = Truth(r.get("ground_truth") or {})
            p = r.get("percept") or {}
            o = judge(Percept(bool(p.get("seen")), float(p.get("x", math.nan)), float(p.get("y", math.nan))), gt)
            m = p.get("model") or {}
            err = model_error(r)
            if m.get("valid") and (not (r.get("ground_truth") or {}).get("ball_in_scene") or
                                   (err is not None and err > FALSE_TRACK_M)):
                false_track += 1
            if o.counted:
                counted += 1
                if err is not None:
                    errors.append(err)
                    known += err <= KNOWN_M
            t = ticks.setdefault(int(r.get("frame_id", 0)), {"view": False, "hit": False})
            t["view"] |= o.counted
            t["hit"] |= o.hit
        order = sorted(ticks)
        since_view = None          # ticks since a counted ball was last in view (None: never yet)
        pending = None             # tick of a re-entry not yet hit
        for k in order:
            t = ticks[k]
            if t["view"]:
                if since_view is not None and since_view >= gap_ticks and pending is None:
                    pending = k
                since_view = 0
            else:
                since_view = 1 if since_view is None else since_view + 1
                if pending is not None and since_view >= gap_ticks:
                    missed += 1     # gone again without a hit
                    pending = None
            if pending is not None and t["hit"]:
                reacquire_ms.append(1000.0 * (k - pending) / rate)
                pending = None
        if pending is not None:
            missed += 1
    return {
        "known_share": round(known / counted, 4) if counted else None,
        "error_m_mean": round(statistics.fmean(errors), 4) if errors else None,
        "reacquire_ms_median": round(statistics.median(reacquire_ms), 1) if reacquire_ms else None,
        "false_track_frames": false_track,
        "counted_frames": counted,
        "reentries": len(reacquire_ms) + missed,
        "reentries_missed": missed,
        "reacquire_ms": [round(v, 1) for v in reacquire_ms],
    }


def figures(sequences: list[list[dict]], rate: float) -> dict:
    records = [r for seq in sequences for r in seq]
    res = evaluate(records)
    res.pop("fp_examples", None)
    res.pop("miss_examples", None)
    by_prediction = sum(1 for r in records if (r.get("percept") or {}).get("by_prediction"))
    return {**res, "accepts_by_prediction": by_prediction, "far_misses": far_misses(records),
            "track": track_figures(sequences, rate)}


def far_misses(records, beyond_m: float = 6.0) -> dict:
    """Why the counted balls beyond beyond_m were missed: the percept's status (no_candidates: the candidate
    stage found nothing; all_rejected: the network rejected every candidate; seen: it accepted something
    else), and their image radius."""
    status: dict[str, int] = {}
    radii = []
    for r in records:
        gt = r.get("ground_truth") or {}
        br = gt.get("ball_robot") or (math.nan, math.nan)
        if not math.hypot(float(br[0]), float(br[1])) >= beyond_m:
            continue
        p = r.get("percept") or {}
        o = judge(Percept(bool(p.get("seen")), float(p.get("x", math.nan)), float(p.get("y", math.nan))), Truth(gt))
        if o.counted and not o.hit:
            key = str(p.get("status", "unknown"))
            status[key] = status.get(key, 0) + 1
            radii.append(float(gt.get("radius", 0.0)))
    return {"beyond_m": beyond_m, "by_status": dict(sorted(status.items())),
            "radius_px_median": round(statistics.median(radii), 2) if radii else None}


def run(seed: int, sequences: int, ticks: int, models: Path | None, workers: int, detector: dict[str, str],
        predictor: dict[str, str], data_dir: Path | None = None, variants=VARIANTS, jobs: int = 1) -> dict:
    from eeball import sim
    root = data_dir or cache_dir(seed)
    t0 = time.time()
    plan = []
    for i in range(sequences):
        scenario = SEQUENCE_SCENARIOS[i % len(SEQUENCE_SCENARIOS)]
        folder = root / f"{i:03d}_{scenario}"
        render_sequence(seed, i, scenario, ticks, folder, workers)
        plan.append((i, scenario, folder))
    t1 = time.time()
    per_variant = {v: [] for v in variants}
    per_scenario: dict[str, dict[str, list]] = {}
    with tempfile.TemporaryDirectory(prefix="evaluate_sequences_") as tmp:
        config = graph_config(detector, predictor, Path(tmp))

        def one(job):
            (i, scenario, folder), variant = job
            truth = [json.loads(line) for line in (folder / "frames.jsonl").read_text().splitlines() if line.strip()]
            percepts = run_graph(folder, config, variant == "with_prediction", models, Path(tmp) / f"p{i}_{variant}.jsonl")
            if len(percepts) != len(truth):
                raise SystemExit(f"evaluate_sequences: {folder}: {len(truth)} frames but {len(percepts)} percepts")
            recs = []
            for t, p in zip(truth, percepts):
                if t["file"] != p["file"]:
                    raise SystemExit(f"evaluate_sequences: frame order differs ({t['file']} vs {p['file']})")
                recs.append({"file": f"{folder.name}/{t['file']}", "camera": t.get("camera", 0),
                             "frame_id": t.get("frame_id", 0), "ground_truth": t.get("ground_truth"), "percept": p})
            return recs

        from concurrent.futures import ThreadPoolExecutor
        todo = [(item, v) for item in plan for v in variants]
        with ThreadPoolExecutor(max(1, jobs)) as pool:       # each job is its own run_perception process
            results = list(pool.map(one, todo))
        for ((i, scenario, folder), variant), recs in zip(todo, results):
            per_variant[variant].append(recs)
            per_scenario.setdefault(scenario, {v: [] for v in variants})[variant].append(recs)
    rate = sim.FILE_RATE
    out = {v: figures(per_variant[v], rate) for v in variants}
    short = ("frames", "positives", "recall", "recall_by_distance_m", "fp_frames", "accepts_by_prediction")
    out["by_scenario"] = {}
    for name in per_scenario:
        out["by_scenario"][name] = {}
        for v in variants:
            f = figures(per_scenario[name][v], rate)
            out["by_scenario"][name][v] = {**{k: f[k] for k in short}, "track": {
                k: f["track"][k] for k in ("known_share", "error_m_mean", "reacquire_ms_median", "false_track_frames",
                                           "reentries", "reentries_missed")}}
    return {"seed": seed, "sequences": sequences, "ticks_per_sequence": ticks,
            "scenarios": [s for _, s, _ in plan], **out,
            "models": model_files(models or paths.models_dir()),
            "detector_parameters": detector, "prediction_parameters": predictor,
            "criterion": {"frame_rule": "eeball.evaluation.matching (as eeball-evaluate-frames)",
                          "known_m": KNOWN_M, "false_track_m": FALSE_TRACK_M, "reentry_gap_s": REENTRY_GAP_S},
            "cpu": cpu_model(platform.processor() or "unknown"), "render_s": round(t1 - t0, 1),
            "perception_s": round(time.time() - t1, 1)}


def pct(v):
    return "–" if v is None else f"{100 * v:.1f} %"


def table(res: dict) -> str:
    w = res.get("with_prediction") or res["without_prediction"]
    wo = res.get("without_prediction") or w
    lines = ["| figure | with prediction | without prediction |", "|---|---:|---:|",
             f"| images | {w['frames']} | {wo['frames']} |",
             f"| counted balls | {w['positives']} | {wo['positives']} |",
             f"| recall | {pct(w['recall'])} | {pct(wo['recall'])} |"]
    for k in w["recall_by_distance_m"]:
        lines.append(f"| recall {k} m ({w['balls_by_distance_m'][k]} balls) | {pct(w['recall_by_distance_m'][k])} | "
                     f"{pct(wo['recall_by_distance_m'][k])} |")
    lines.append(f"| fp_frames | {w['fp_frames']} | {wo['fp_frames']} |")
    lines.append(f"| accepts that needed the prediction | {w['accepts_by_prediction']} | {wo['accepts_by_prediction']} |")
    tw, two = w["track"], wo["track"]
    lines.append(f"| track.known_share | {pct(tw['known_share'])} | {pct(two['known_share'])} |")
    lines.append(f"| track.error_m_mean | {tw['error_m_mean']} | {two['error_m_mean']} |")
    lines.append(f"| track.reacquire_ms_median ({tw['reentries']} / {two['reentries']} re-entries) | "
                 f"{tw['reacquire_ms_median']} | {two['reacquire_ms_median']} |")
    lines.append(f"| track.false_track_frames | {tw['false_track_frames']} | {two['false_track_frames']} |")
    return "\n".join(lines)


def parse_pairs(ap, items, flag):
    out = {}
    for kv in items:
        k, sep, v = kv.partition("=")
        if not sep or not k.strip() or not v.strip():
            ap.error(f"{flag} {kv!r}: expected KEY=VALUE")
        out[k.strip()] = v.strip()
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 epilog="Counting rule: eeball.evaluation.matching; track figures: this module's docstring")
    ap.add_argument("--seed", type=int, required=True, help="simulator seed (use one never used for training)")
    ap.add_argument("--sequences", type=int, default=7, help=f"sequences; scenarios cycle through {SEQUENCE_SCENARIOS}")
    ap.add_argument("--ticks", type=int, default=450, help="ticks per sequence at 30 Hz, each a top and a bottom image")
    ap.add_argument("--models", type=Path, help="folder with ball_stage1.eenn and ball_stage2.eenn")
    ap.add_argument("--json", action="store_true", help="one JSON object on stdout")
    ap.add_argument("--workers", type=int, default=1, help="render processes per sequence")
    ap.add_argument("--variants", default=",".join(VARIANTS),
                    help="which runs: with_prediction, without_prediction or both (a parameter sweep needs one)")
    ap.add_argument("--jobs", type=int, default=1, help="run_perception processes at a time")
    ap.add_argument("--data", type=Path, help="render into / reuse this folder instead of the cache under data/")
    ap.add_argument("--detector", action="append", default=[], metavar="KEY=VALUE",
                    help="an EarlyExitBallDetector parameter, e.g. predictionAcceptThreshold=0.3 (repeatable)")
    ap.add_argument("--predictor", action="append", default=[], metavar="KEY=VALUE",
                    help="a BallPredictionProvider parameter, e.g. evidenceDecayMs=500 (repeatable)")
    args = ap.parse_args(argv)
    if args.sequences < 1 or args.ticks < 1:
        ap.error("--sequences and --ticks must be positive")
    variants = tuple(v.strip() for v in args.variants.split(",") if v.strip())
    if not variants or any(v not in VARIANTS for v in variants):
        ap.error(f"--variants: choose from {', '.join(VARIANTS)}")
    detector = parse_pairs(ap, args.detector, "--detector")
    predictor = parse_pairs(ap, args.predictor, "--predictor")
    res = run(args.seed, args.sequences, args.ticks, args.models.resolve() if args.models else None, args.workers,
              detector, predictor, args.data, variants, args.jobs)
    cmd = ["eeball-evaluate-sequences", "--seed", str(args.seed), "--sequences", str(args.sequences),
           "--ticks", str(args.ticks)]
    if variants != VARIANTS:
        cmd += ["--variants", ",".join(variants)]
    cmd += [f"--detector {k}={v}" for k, v in detector.items()] + [f"--predictor {k}={v}" for k, v in predictor.items()]
    res = {"command": " ".join(cmd), **res}
    if args.json:
        print(json.dumps(res))
        return 0
    print(f"evaluate_sequences: seed {res['seed']}, {res['sequences']} sequences x {res['ticks_per_sequence']} ticks "
          f"x 2 cameras, CPU {res['cpu']}")
    print(table(res))
    return 0


if __name__ == "__main__":
    sys.exit(main())
