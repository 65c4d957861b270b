#!/usr/bin/env python3
"""Hard-negative mining: grow a training set with the background patches a trained network finds hardest.

    eeball-mine-patches --dataset data/ds2 --model config/models --frames N --seed S \
        --negatives K --out data/ds3 [--workers 2] [--json]

Renders N new training frames (seed S, which must be none of the dataset's seeds: validation stays
unseen, training frames are not repeated), runs the robot's candidate generator on them
(its C++ modules through eeball.native, as eeball-build-dataset does), labels every candidate from the
ground truth and scores the background ones with the C++ engine (eeball.native, the full CNN's
confidence). Kept: the K
highest-scoring background patches and every real ball candidate (the generator's own positives,
scarce in the base set, where jittered positives fill the ball share). They are written as
OUT/train-minedS-NNN.npz; the base dataset's shards are linked into OUT unchanged, so calibration
and validation stay exactly what they were (the thresholds are still chosen on the robot's own
candidate distribution, not on a mined one). eeball-train reads OUT like any dataset folder: its train
split is the base training split plus the mined shards.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import time
from multiprocessing import Pool
from pathlib import Path

import numpy as np

from eeball import paths
from eeball.training import build_dataset as B
from eeball.training import dataset as D


def mined_prefix(seed: int) -> str:
    """Shard prefix of one mining pass; matches train-*.npz, so eeball-train reads it as training data."""
    return f"train-mined{seed}"


def dataset_seeds(manifest: dict) -> set[int]:
    """Every simulator seed of a dataset (its splits; a mining pass adds its own split entry)."""
    return {int(v["seed"]) for v in manifest.get("splits", {}).values() if "seed" in v}


def link_base(base: Path, out: Path, manifest: dict) -> None:
    """Symlink the base dataset's shards (and its mined shards, if it is itself a mined set) into out."""
    names = [n for names in manifest.get("shards", {}).values() for n in names] + ["jitter_pool.npy"]
    for n in names:
        src = (base / n).resolve()
        if not src.is_file():
            continue
        dst = out / n
        if dst.is_symlink() or dst.exists():
            dst.unlink()
        os.symlink(src, dst)


def hardest(conf: np.ndarray, k: int) -> np.ndarray:
    """Indices of the k highest confidences (all if fewer), highest first."""
    k = min(k, len(conf))
    if k <= 0:
        return np.zeros(0, np.int64)
    idx = np.argpartition(-conf, k - 1)[:k]
    return idx[np.argsort(-conf[idx], kind="stable")]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dataset", required=True, help="base dataset folder (eeball-build-dataset output)")
    ap.add_argument("--model", default=str(paths.models_dir()),
                    help="folder with ball_stage1.eenn / ball_stage2.eenn that scores the negatives")
    ap.add_argument("--frames", type=int, required=True, help="new training frames to render")
    ap.add_argument("--seed", type=int, required=True, help="simulator seed of the new frames")
    ap.add_argument("--negatives", type=int, default=40000, help="hardest background patches kept")
    ap.add_argument("--no-positives", action="store_true", help="keep only the mined negatives")
    ap.add_argument("--out", required=True)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args(argv)

    from eeball.evaluation import evaluate as EV
    base, out, model = Path(a.dataset).resolve(), Path(a.out).resolve(), Path(a.model).resolve()
    if base == out:
        sys.exit("--out must differ from --dataset (the base set is linked, not changed)")
    manifest = D.load_manifest(base)
    used = dataset_seeds(manifest)
    if a.seed in used:
        sys.exit(f"seed {a.seed} is already used by {base} (seeds {sorted(used)}): mined frames must be new "
                 f"training frames, never validation ones")
    for f in ("ball_stage1.eenn", "ball_stage2.eenn"):
        if not (model / f).is_file():
            sys.exit(f"{model / f}: missing (give --model a folder exported by eeball-train / eeball-export)")
    t0 = time.time()
    out.mkdir(parents=True, exist_ok=True)
    prefix = mined_prefix(a.seed)
    for old in out.glob(f"{prefix}-*.npz"):
        old.unlink()
    fdir = out / "frames" / f"seed{a.seed}"
    with Pool(a.workers) as pool:
        B.render_frames(a.seed, a.frames, fdir, pool, a.quiet)
    frames, patches, summ = B.run_candidates(fdir)
    d, info = B.label_set(frames, patches, B.sim_ball, np.zeros((0, 3)), 0.0, a.seed, fdir, a.workers, a.quiet,
                          "label mined", a.seed * 7 + 5)
    shutil.rmtree(out / "frames", ignore_errors=True)
    neg = np.flatnonzero(d["label"] == 0)
    pos = np.flatnonzero(d["label"] == 1) if not a.no_positives else np.zeros(0, np.int64)
    _, full, _ = EV.infer_engine(model, d["patches"][neg])
    conf = full[:, 0]
    top = hardest(conf, a.negatives)
    keep_neg, kept_conf = neg[top], conf[top]  # highest first
    mined = D.take(d, np.sort(np.concatenate([keep_neg, pos])))

    link_base(base, out, manifest)
    shards = D.save_split(out, prefix, mined)
    accept = EV.thresholds_of(model)[1]
    pass_info = {"seed": a.seed, "frames": a.frames, "candidates": int(len(d["label"])),
                 "candidates_per_frame_mean": summ.get("candidates_per_frame_mean"),
                 "negatives_scored": int(len(neg)), "negatives_kept": int(len(keep_neg)),
                 "positives_kept": int(len(pos)), "model": str(model),
                 "kept_confidence_min": float(kept_conf[-1]) if len(kept_conf) else None,
                 "kept_confidence_median": float(np.median(kept_conf)) if len(kept_conf) else None,
                 "negatives_above_accept": int((conf >= accept).sum()), "accept_threshold": accept,
                 "shards": shards, "seconds": time.time() - t0,
                 "command": " ".join(["eeball-mine-patches", *(sys.argv[1:] if argv is None else argv)])}
    new = dict(manifest)
    new["mined_passes"] = list(manifest.get("mined_passes", [])) + [pass_info]
    new["base_dataset"] = str(base)
    new["shards"] = {**manifest["shards"], "train": list(manifest["shards"].get("train", [])) + shards}
    new["splits"] = {**manifest["splits"], prefix: {**D.class_table(mined), "seed": a.seed,
                                                 "frames": int(len(np.unique(mined["frame"])))}}
    (out / "manifest.json").write_text(json.dumps(new, indent=2))
    if a.json:
        print(json.dumps(pass_info))
    else:
        print(f"mined {len(keep_neg)} of {len(neg)} background patches (confidence >= "
              f"{pass_info['kept_confidence_min']:.4f}; {pass_info['negatives_above_accept']} above the acceptance "
              f"threshold {accept:.4f}) and {len(pos)} real ball candidates from {a.frames} frames in "
              f"{pass_info['seconds']:.0f} s -> {out}")


if __name__ == "__main__":
    main()
