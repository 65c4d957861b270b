"""eeball-lab-box-headroom: is it the candidate box or the network that misses a ball?

For every counted ball (the frame rule of eeball.evaluation.matching) of simulator frames it takes
the robot's candidates (the perception modules through eeball.native), scores their patches with the
shipped networks (the C++ engine), keeps the best candidate whose box holds the ball's centre, and scores
the same ball again in boxes a perfect candidate stage would give: centred on the true centre with
the candidate's side, and with the side of the true radius. The difference in accepted balls is what
better boxes could buy at most; what stays rejected in a perfect box is the network's part. Also
the balls cut by the image border in a box shifted fully into the image (no fill), and how many
border-crossing negatives that shift would accept.

    eeball-lab-box-headroom --seed S --frames N [--json]

Frames are rendered once into the cache of eeball-evaluate-frames (data/evaluate_frames/seed_S).
A diagnostic: run it on tuning seeds, never on a test seed.
"""
from __future__ import annotations

import argparse
import functools
import json
import platform
import sys
from pathlib import Path

import numpy as np

from eeball import paths
from eeball.evaluation import evaluate as EV, evaluate_frames as ef
from eeball.evaluation.matching import Truth, detectable, visible_share

VISIBILITY_GROUPS = ((0.25, 0.5), (0.5, 0.75), (0.75, 1.01))
RADIUS_GROUPS = ((3, 5), (5, 8), (8, 12), (12, 20), (20, 10_000))
BOXES = ("candidate", "true_centre", "true_centre_true_side")


def holds(box, x: float, y: float) -> bool:
    x0, y0, s = box
    return x0 <= x < x0 + s and y0 <= y < y0 + s


def confidence(o, exit_t: float) -> float:
    """Stage 2's confidence, or -1 for a patch the early exit rejects."""
    return float(o[1]) if o[0] >= exit_t else -1.0


def best_holding(cands: list[dict], t: Truth, out: np.ndarray, exit_t: float):
    """The candidate with the highest confidence among those whose box holds the ball's centre."""
    best = None
    for k in cands:
        box = tuple(int(v) for v in k["box"])
        if holds(box, t.center_x, t.center_y):
            c = confidence(out[k["patch"]], exit_t)
            if best is None or c > best[0]:
                best = (c, box)
    return best


def cut_by_border(t: Truth, width: int, height: int) -> bool:
    r = t.radius_px
    return t.center_x - r < 0 or t.center_y - r < 0 or t.center_x + r > width or t.center_y + r > height


def shifted_inside(box, width: int, height: int):
    x0, y0, s = box
    return min(max(x0, 0), width - s), min(max(y0, 0), height - s), s


def crosses_border(box, width: int, height: int) -> bool:
    x0, y0, s = box
    return s <= min(width, height) and (x0 < 0 or y0 < 0 or x0 + s > width or y0 + s > height)


def summarise(balls: list[dict]) -> dict:
    """balls: one dict per counted ball with a candidate holding its centre: visible, radius, border,
    accepted (per box name)."""
    def count(sel):
        return {"balls": len(sel), **{b: sum(x["accepted"][b] for x in sel) for b in BOXES}}
    return {
        "all": count(balls),
        "by_visibility_pct": {f"{int(lo * 100)}-{min(100, int(hi * 100))}":
                              count([b for b in balls if lo <= b["visible"] < hi]) for lo, hi in VISIBILITY_GROUPS},
        "by_radius_px": {f"{lo}-{hi}" if hi < 10_000 else f"{lo}+":
                         count([b for b in balls if lo <= b["radius"] < hi]) for lo, hi in RADIUS_GROUPS},
        "partial_r20_by_border": {
            "cut_by_border": count([b for b in balls if b["radius"] >= 20 and b["visible"] < 0.75 and b["border"]]),
            "hidden": count([b for b in balls if b["radius"] >= 20 and b["visible"] < 0.75 and not b["border"]])},
    }


def infer(models: Path, patches: np.ndarray) -> np.ndarray:
    """The C++ engine's rows [exit confidence, confidence, x, y] (eeball-evaluate's infer_engine)."""
    exit_conf, out, _ = EV.infer_engine(models, patches)
    return np.column_stack([exit_conf, out])


def run(seed: int, frames: int, models: Path, workers: int, sim_dir: Path | None = None) -> dict:
    from eeball import native
    from eeball.native import frames as NF

    data = sim_dir or ef.cache_dir(seed)
    ef.render(seed, frames, data, workers)
    with open(data / "frames.jsonl") as f:
        truth = [json.loads(line) for line in f if line.strip()][:2 * frames]
    cands, patches, _ = NF.candidates_of_folder(data, limit=2 * frames)
    if len(cands) != len(truth):
        raise SystemExit(f"box_headroom: {len(truth)} frames but {len(cands)} candidate records")
    out = infer(models, patches)
    extractor = native.PatchExtractor()  # the robot's boxes and patch cut
    exit_t, acc_t = EV.thresholds_of(models)
    # each image read once, by whichever of the two loops below needs it first
    image = functools.lru_cache(maxsize=1)(lambda f: native.Image.read(str(data / f)))

    balls, extra, border_negatives = [], [], []
    no_candidate = 0
    for fr, c in zip(truth, cands):
        if not str(c.get("file", fr["file"])).endswith(fr["file"]):
            raise SystemExit(f"box_headroom: frame order differs ({fr['file']} vs {c['file']})")
        t = Truth(fr.get("ground_truth") or {})
        w, h = fr["width"], fr["height"]
        if detectable(t):
            best = best_holding(c["candidates"], t, out, exit_t)
            if best is None:
                no_candidate += 1
            else:
                img = image(fr["file"])
                conf, box = best
                s = box[2]
                boxes = {"true_centre": extractor.box(t.center_x, t.center_y, s / 3.0),  # side = 3 r (patch_scale 1.5)
                         "true_centre_true_side": extractor.box(t.center_x, t.center_y, t.radius_px)}
                if crosses_border(box, w, h):
                    boxes["candidate_shifted_inside"] = shifted_inside(box, w, h)
                ball = {"visible": visible_share(t), "radius": t.radius_px, "border": cut_by_border(t, w, h),
                        "accepted": {"candidate": conf >= acc_t}, "boxes": {}}
                for name, b in boxes.items():
                    ball["boxes"][name] = len(extra)
                    extra.append(extractor.cut(img, [b])[0])
                balls.append(ball)
        # negatives whose box crosses the border: would shifting them inside accept more?
        for k in c["candidates"]:
            box = tuple(int(v) for v in k["box"])
            x0, y0, s = box
            near = t.ball_visible and x0 - 0.5 * s <= t.center_x < x0 + 1.5 * s and y0 - 0.5 * s <= t.center_y < y0 + 1.5 * s
            if not near and crosses_border(box, w, h):
                img = image(fr["file"])
                border_negatives.append((confidence(out[k["patch"]], exit_t) >= acc_t, len(extra)))
                extra.append(extractor.cut(img, [shifted_inside(box, w, h)])[0])
    eo = infer(models, np.stack(extra)) if extra else np.zeros((0, 4), np.float32)
    accept = lambda i: confidence(eo[i], exit_t) >= acc_t  # the one decision rule of the candidates above
    rejected = []   # confidences of the balls that a box on the true centre does not save
    for b in balls:
        for name, i in b.pop("boxes").items():
            b["accepted"][name] = accept(i)
            if name == "true_centre" and not b["accepted"][name]:
                rejected.append(confidence(eo[i], exit_t))
    edges = [0.0, 0.3, 0.4, 0.45, 0.5, acc_t]
    rejected_bands = {"early_exit": sum(c < 0 for c in rejected),
                      **{f"{lo:g}-{hi:.3g}": sum(lo <= c < hi for c in rejected) for lo, hi in zip(edges, edges[1:])}}
    shifted = [b for b in balls if "candidate_shifted_inside" in b["accepted"]]
    return {
        "seed": seed, "scenes": frames, "images": len(truth), "counted_balls": len(balls) + no_candidate,
        "no_candidate_holding_the_centre": no_candidate,
        "thresholds": {"exit": exit_t, "accept": acc_t}, "models": ef.model_files(models),
        **summarise(balls),
        "rejected_in_true_centre_box": rejected_bands,
        "border_shift": {
            "balls_in_border_crossing_boxes": len(shifted),
            "accepted_as_cut": sum(b["accepted"]["candidate"] for b in shifted),
            "accepted_shifted_inside": sum(b["accepted"]["candidate_shifted_inside"] for b in shifted),
            "negatives_in_border_crossing_boxes": len(border_negatives),
            "negatives_accepted_as_cut": sum(a for a, _ in border_negatives),
            "negatives_accepted_shifted_inside": sum(accept(i) for _, i in border_negatives)},
        "cpu": ef.cpu_model(platform.processor() or "unknown"),
    }


def table(res: dict) -> str:
    lines = ["| group | balls | candidate box | true centre | true centre, true side |", "|---|---:|---:|---:|---:|"]

    def row(name, c):
        lines.append(f"| {name} | {c['balls']} | " + " | ".join(str(c[b]) for b in BOXES) + " |")
    row("all", res["all"])
    for k, c in res["by_visibility_pct"].items():
        row(f"visible {k} %", c)
    for k, c in res["by_radius_px"].items():
        row(f"radius {k} px", c)
    for k, c in res["partial_r20_by_border"].items():
        row(f"radius 20+ px, < 75 % visible, {k.replace('_', ' ')}", c)
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, required=True, help="simulator seed (a tuning seed, never a test seed)")
    ap.add_argument("--frames", type=int, default=300, help="scenes; each gives a top and a bottom image")
    ap.add_argument("--models", type=Path, help="folder with ball_stage1.eenn and ball_stage2.eenn "
                    "(default: the data root's config/models)")
    ap.add_argument("--workers", type=int, default=2, help="render processes")
    ap.add_argument("--sim", type=Path, help="use / render into this folder instead of the cache under data/")
    ap.add_argument("--json", action="store_true", help="one JSON object on stdout")
    args = ap.parse_args(argv)
    models = args.models.resolve() if args.models else paths.models_dir()
    res = run(args.seed, args.frames, models, args.workers, args.sim)
    res = {"command": f"eeball-lab-box-headroom --seed {args.seed} --frames {args.frames}" +
           (f" --models {args.models}" if args.models else ""), **res}
    if args.json:
        print(json.dumps(res))
        return 0
    print(f"box_headroom: seed {res['seed']}, {res['images']} images, {res['counted_balls']} counted balls "
          f"({res['no_candidate_holding_the_centre']} without a candidate holding the centre), CPU {res['cpu']}")
    print("accepted balls by box:")
    print(table(res))
    print(f"rejected in a box on the true centre, by confidence: {res['rejected_in_true_centre_box']}")
    s = res["border_shift"]
    print(f"boxes over the image border shifted inside: balls {s['accepted_as_cut']} -> {s['accepted_shifted_inside']} "
          f"of {s['balls_in_border_crossing_boxes']}; negatives {s['negatives_accepted_as_cut']} -> "
          f"{s['negatives_accepted_shifted_inside']} of {s['negatives_in_border_crossing_boxes']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
