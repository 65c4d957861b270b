#!/usr/bin/env python3
"""Build the ball patch dataset (docs/training.md).

    eeball-build-dataset --frames N --seed S --out DIR [--json] [--workers K]
    eeball-build-dataset --coco ANNOTATIONS.json [--images DIR] [--poses SIDECAR.json] [--split auto] --out DIR

Simulator mode: renders N camera frames (scene i gives frames 2i (top) and 2i+1 (bottom)),
70 % of them from seed S (training frames) and 30 % from seed S+1 (validation frames), runs the
project's C++ candidate generator (the robot's modules, through eeball.native) on them and labels
every patch from the ground truth. Positives are added by jittered ball-centred candidates whose
offsets and scale errors are drawn from those of the real positive candidates of the training
frames (bootstrap + small Gaussian noise), cut by the C++ patch extractor (eeball.native),
until the ball share reaches --ball-share. 15 % of the training scenes (scene index % 20 < 3) form the
calibration split (early stopping, thresholds); validation is only read by eeball-evaluate.

COCO mode: a folder of labelled real frames (COCO boxes, category "ball", each image's camera pose in its
entry or in a sidecar file, eeball.training.coco) goes through the same candidate generator into one split, or
with --split auto into all three by image order (index % 20 < 3: calib, < 6: val, else train).
"""
from __future__ import annotations

import argparse
import json
import math
import shutil
import sys
import time
from multiprocessing import Pool
from pathlib import Path

import numpy as np

from eeball.training import dataset as D

CALIB_MOD, CALIB_LT = 20, 3  # calibration split: scene index % 20 < 3 (15 % of the training scenes)
DEFAULT_POOL = None  # filled from real candidates; fallback in jitter_pool()


# ----------------------------------------------------------------------------- rendering
def _render(args):
    seed, frame, folder, hard_balls = args
    import cv2
    from eeball import sim
    rgb, fields, gt = sim.render_frame(seed, frame // 2, frame % 2, hard_balls=hard_balls)
    name = f"images/s{seed}_{frame:06d}.png"
    cv2.imwrite(str(Path(folder) / name), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR),
                [cv2.IMWRITE_PNG_COMPRESSION, 1])
    return json.dumps({"file": name, "frame_id": frame, "utime": 0, **fields, "ground_truth": gt})


def render_frames(seed: int, n: int, folder: Path, pool, quiet: bool, hard_balls: float = 0.0):
    from tqdm import tqdm
    (folder / "images").mkdir(parents=True, exist_ok=True)
    jobs = [(seed, f, str(folder), hard_balls) for f in range(n)]
    lines = list(tqdm(pool.imap(_render, jobs, chunksize=8), total=n, desc=f"render seed {seed}",
                      disable=quiet, file=sys.stderr, mininterval=2))
    (folder / "frames.jsonl").write_text("\n".join(lines) + "\n")


def run_candidates(frames_dir: Path | None = None, coco: Path | None = None, images: Path | None = None):
    """The robot's candidate modules (eeball.native) on a simulator folder or a COCO file:
    (records, patches, summary) in extract_candidates' --out format."""
    from eeball.native import frames as NF
    return NF.candidates_of_coco(coco, images) if coco else NF.candidates_of_folder(frames_dir)


# ----------------------------------------------------------------------------- labelling
def real_errors(frames, ball_of) -> np.ndarray:
    """(dx/r, dy/r, radius_cand/r) of every real positive candidate."""
    out = []
    for fr in frames:
        ball = ball_of(fr)
        if ball is None:
            continue
        for c in fr["candidates"]:
            x0, y0, s = c["box"]
            if D.label_patch(ball, x0, y0, s)["label"]:
                r = ball["radius"]
                out.append(((c["x"] - ball["center"][0]) / r, (c["y"] - ball["center"][1]) / r, c["radius"] / r))
    return np.asarray(out, np.float64).reshape(-1, 3)


def jitter_pool(errors: np.ndarray) -> np.ndarray:
    if len(errors) >= 20:
        return errors
    rng = np.random.default_rng(0)  # fallback for tiny sets: typical spread of real candidates
    return np.stack([rng.normal(0.05, 0.15, 200), rng.normal(0.05, 0.15, 200),
                     np.exp(rng.normal(0.01, 0.02, 200))], 1)


BORDER_MARGIN = 0.5  # a ball cut by the image border still gets jittered positives up to r/2 outside


def jitterable(ball, width, height) -> bool:
    """A ball that gets jittered positives: visible, at least 1.5 px in radius and its centre in the image
    or up to BORDER_MARGIN radii outside it (partial balls at the border, cut with the extractor's fill)."""
    if ball is None or not ball["visible"] or ball["visibility"] <= 0 or ball["radius"] < 1.5:
        return False
    m = BORDER_MARGIN * ball["radius"]
    return -m <= ball["center"][0] < width + m and -m <= ball["center"][1] < height + m


def _label_frame(args):
    (fr, cand_patches, ball, n_jitter, pool, rng_seed, seed, image_file) = args
    rows = []
    for c in fr["candidates"]:
        x0, y0, s = c["box"]
        lab = D.label_patch(ball, x0, y0, s)
        rows.append(D.row(cand_patches[c["patch"] - fr["patch_offset"]], lab, (x0, y0, s), D.SOURCE_CANDIDATE,
                          fr["frame_id"], seed, fr["camera"], len(rows)))
    if n_jitter > 0:
        from eeball import native
        extractor = native.PatchExtractor()  # the robot's boxes and patch cut
        rng = np.random.default_rng(rng_seed)
        r = ball["radius"]
        made, tries = 0, 0
        jittered = []
        while made < n_jitter and tries < 4 * n_jitter:
            tries += 1
            dx, dy, sc = pool[rng.integers(len(pool))]
            dx, dy = dx + rng.normal(0, 0.05), dy + rng.normal(0, 0.05)
            sc = sc * math.exp(rng.normal(0, 0.03))
            cx, cy = ball["center"][0] + dx * r, ball["center"][1] + dy * r
            x0, y0, s = extractor.box(cx, cy, sc * r)
            lab = D.label_patch(ball, x0, y0, s)
            if not lab["label"]:
                continue
            jittered.append(((x0, y0, s), lab))
            made += 1
        if jittered:
            cut = extractor.cut(native.Image.read(image_file), [b for b, _ in jittered])  # what the robot's YUYV holds
            for patch, (box, lab) in zip(cut, jittered):
                rows.append(D.row(patch, lab, box, D.SOURCE_JITTER, fr["frame_id"], seed, fr["camera"], -1))
    return D.rows_to_arrays(rows)


def label_set(frames, patches, ball_of, pool, ball_share, seed, image_root: Path, workers, quiet, desc,
              rng_seed):
    """Label all candidates and add jittered positives to reach ball_share."""
    from tqdm import tqdm
    neg = pos = 0
    ok = []
    for fr in frames:
        ball = ball_of(fr)
        for c in fr["candidates"]:
            x0, y0, s = c["box"]
            if D.label_patch(ball, x0, y0, s)["label"]:
                pos += 1
            else:
                neg += 1
        ok.append(jitterable(ball, fr["width"], fr["height"]))
    need = max(0.0, ball_share / (1 - ball_share) * neg - pos) if ball_share > 0 else 0.0
    per = need / max(1, sum(ok))
    rng = np.random.default_rng(rng_seed)
    jobs = []
    for fr, j in zip(frames, ok):
        k = int(per) + int(rng.random() < per - int(per)) if j else 0
        off = fr["patch_offset"]
        n = len(fr["candidates"])
        f = fr["file"]  # the extractor's path (absolute: folders are passed resolved)
        jobs.append((fr, patches[off:off + n] if n else patches[:0], ball_of(fr), k, pool,
                     int(rng.integers(1 << 31)), seed, f))
    with Pool(workers) as p:
        parts = list(tqdm(p.imap(_label_frame, jobs, chunksize=16), total=len(jobs), desc=desc, disable=quiet,
                          file=sys.stderr, mininterval=2))
    return D.concat(parts), {"real_positive": pos, "real_negative": neg, "jitter_frames": int(sum(ok)),
                             "jitter_per_ball_frame": per}


def sim_ball(fr):
    return D.ball_from_sim_gt(fr.get("ground_truth") or {})


def coco_ball(fr):
    return D.ball_from_coco((fr.get("ground_truth") or {}).get("annotations", []))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, help="camera frames in all (70 %% training, 30 %% validation)")
    ap.add_argument("--seed", type=int, default=1, help="training seed S; validation uses S+1")
    ap.add_argument("--out", required=True)
    ap.add_argument("--ball-share", type=float, default=0.44, help="ball share of each split after jittering")
    ap.add_argument("--train-fraction", type=float, default=0.7)
    ap.add_argument("--val-frames", type=int, help="validation frames (default: the rest of --frames)")
    ap.add_argument("--only-val", action="store_true",
                    help="(re)build only the val split of DIR (seed S+1, --val-frames frames), keeping DIR's other "
                         "splits if it has any (a new DIR: a stand-alone split, e.g. for eeball-calibrate); the "
                         "jitter pool from DIR/jitter_pool.npy, else from the validation frames' own candidates")
    ap.add_argument("--coco", help="COCO annotation file of real frames (instead of the simulator)")
    ap.add_argument("--images", help="image folder of --coco (default: its folder)")
    ap.add_argument("--split", default="val", choices=["train", "calib", "val", "auto"],
                    help="split of --coco data (auto: all three, by image index %% 20: < 3 calib, < 6 val, else train)")
    ap.add_argument("--poses", help="--coco: sidecar with each image's (or each camera's) camera matrix")
    ap.add_argument("--hard-balls", type=float, default=0.0,
                    help="share of the training scenes whose ball is a hard case: cut by the image border, "
                         "3.5 m or more away in the top camera, or behind a robot (validation: 0)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--keep-frames", action="store_true", help="keep the rendered frames under OUT/frames")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args(argv)
    out = Path(a.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    for old in out.glob("val-*.npz" if a.only_val else "*.npz"):
        old.unlink()
    t0 = time.time()
    manifest = {"format": D.FORMAT, "schema": {k: {"dtype": np.dtype(v[0]).name, "shape": list(v[1]),
                                                  "meaning": v[2]} for k, v in D.SCHEMA.items()},
                "extractor": "eeball.native.CandidateStage", "ball_share_target": a.ball_share, "hard_balls": a.hard_balls,
                "splits": {}, "shards": {}}
    pool_workers = Pool(a.workers)
    if a.coco:
        from eeball.training import coco as CO
        coco = Path(a.coco).resolve()
        img_dir = (Path(a.images) if a.images else coco.parent).resolve()
        (out / "cand_coco").mkdir(parents=True, exist_ok=True)
        posed, missing = CO.with_poses(coco, Path(a.poses).resolve() if a.poses else None,
                                       out / "cand_coco" / "annotations_with_poses.json")
        if missing and not a.quiet:
            print(f"build_dataset: {missing} images without a camera pose get no candidates", file=sys.stderr)
        frames, patches, summ = run_candidates(coco=posed, images=img_dir)
        pool = jitter_pool(real_errors(frames, coco_ball))
        if a.split == "auto":
            def part(fr):
                k = int(fr["index"]) % 20
                return "calib" if k < 3 else "val" if k < 6 else "train"
            groups = {s: [fr for fr in frames if part(fr) == s] for s in ("train", "calib", "val")}
        else:
            groups = {a.split: frames}
        for split, fr_split in groups.items():
            d, info = label_set(fr_split, patches, coco_ball, pool, a.ball_share, -1, img_dir, a.workers, a.quiet,
                                f"label coco {split}", 7)
            manifest["splits"][split] = {**D.class_table(d), **info, "frames": len(fr_split), "source": str(coco),
                                         "images_without_pose": missing,
                                         "candidates_per_frame": summ.get("candidates_per_frame_mean")}
            manifest["shards"][split] = D.save_split(out, split, d)
        if not a.keep_frames:
            shutil.rmtree(out / "cand_coco", ignore_errors=True)
    else:
        if not a.frames and not (a.only_val and a.val_frames):
            sys.exit("give --frames N (or --coco, or --only-val --val-frames M)")
        n_train = int(round((a.frames or 0) * a.train_fraction))
        n_train += n_train % 2  # whole scenes (top + bottom)
        n_val = a.val_frames or a.frames - n_train
        if a.only_val and (out / "manifest.json").is_file():  # keep DIR's other splits (a new DIR: this one only)
            old = json.loads((out / "manifest.json").read_text())
            manifest = {**old, "splits": {k: v for k, v in old["splits"].items() if k != "val"},
                        "shards": {k: v for k, v in old["shards"].items() if k != "val"}}
        sets = {}
        todo = [(a.seed + 1, n_val, "val")] if a.only_val else [(a.seed, n_train, "train"), (a.seed + 1, n_val, "val")]
        for seed, n, name in todo:
            fdir = out / "frames" / f"seed{seed}"
            render_frames(seed, n, fdir, pool_workers, a.quiet, a.hard_balls if name == "train" else 0.0)
            frames, patches, summ = run_candidates(fdir)
            sets[name] = (seed, n, fdir, frames, patches, summ)
        if a.only_val and (out / "jitter_pool.npy").is_file():
            pool, pool_from = np.load(out / "jitter_pool.npy"), "real positive candidates of the training frames"
        elif a.only_val:
            pool, pool_from = jitter_pool(real_errors(sets["val"][3], sim_ball)), \
                "real positive candidates of the validation frames (--only-val without jitter_pool.npy)"
        else:
            pool, pool_from = jitter_pool(real_errors(sets["train"][3], sim_ball)), \
                "real positive candidates of the training frames"
            np.save(out / "jitter_pool.npy", pool)
        manifest["jitter_pool" if not a.only_val else "jitter_pool_val"] = {"from": pool_from,
                                   "size": int(len(pool)),
                                   "dx_over_r_mean_std": [float(pool[:, 0].mean()), float(pool[:, 0].std())],
                                   "dy_over_r_mean_std": [float(pool[:, 1].mean()), float(pool[:, 1].std())],
                                   "scale_mean_std": [float(pool[:, 2].mean()), float(pool[:, 2].std())],
                                   "noise": "offset +N(0, 0.05) r, scale *exp(N(0, 0.03))"}
        for name, (seed, n, fdir, frames, patches, summ) in sets.items():
            share = a.ball_share if name == "train" else a.ball_share - 0.01
            d, info = label_set(frames, patches, sim_ball, pool, share, seed, fdir, a.workers, a.quiet,
                                f"label {name}", seed * 7 + 3)
            common = {"seed": seed, "frames": n, "candidates_per_frame_mean": summ.get("candidates_per_frame_mean"),
                      "candidates_per_frame_std": summ.get("candidates_per_frame_std"),
                      "candidates_per_frame_max": summ.get("candidates_per_frame_max")}
            if name == "train":
                calib = (d["frame"] // 2) % CALIB_MOD < CALIB_LT
                parts = {"train": D.take(d, ~calib), "calib": D.take(d, calib)}
                manifest["training_frames"] = {**D.class_table(d), **info, **common,
                                               "calib_rule": f"scene index % {CALIB_MOD} < {CALIB_LT}"}
            else:
                parts = {"val": d}
                manifest["validation_frames"] = {**D.class_table(d), **info, **common}
            for split, dd in parts.items():
                manifest["splits"][split] = {**D.class_table(dd), "seed": seed,
                                             "frames": int(len(np.unique(dd["frame"])))}
                manifest["shards"][split] = D.save_split(out, split, dd)
        if not a.keep_frames:
            for _, _, fdir, _, _, _ in sets.values():
                shutil.rmtree(fdir, ignore_errors=True)
            if (out / "frames").is_dir() and not any((out / "frames").iterdir()):
                (out / "frames").rmdir()
    pool_workers.close()
    key = "val_build" if a.only_val else "build"
    manifest[key + "_seconds"] = time.time() - t0
    manifest[key + "_command"] = " ".join(["eeball-build-dataset", *(sys.argv[1:] if argv is None else argv)])
    manifest.setdefault("build_seconds", manifest[key + "_seconds"])
    (out / "manifest.json").write_text(json.dumps(manifest, indent=2))
    if a.json:
        print(json.dumps({k: manifest[k] for k in ("splits", "build_seconds") if k in manifest}
                         | {k: manifest[k] for k in ("training_frames", "validation_frames") if k in manifest}))
    else:
        print(f"dataset in {out} ({manifest[key + '_seconds']:.0f} s)")
        for s, t in manifest["splits"].items():
            print(f"  {s:6s} ball {t['ball']:7d} ({100 * t['ball_share']:.2f} %)  no ball {t['no_ball']:7d} "
                  f"({100 * t['no_ball_share']:.2f} %)  total {t['total']:7d}  (jittered {t['jittered']})")


if __name__ == "__main__":
    main()
