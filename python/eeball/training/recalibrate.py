#!/usr/bin/env python3
"""Choose a trained network's thresholds again on a calibration split of its own, and export a copy
of the network with them (docs/training.md, "Thresholds").

    eeball-calibrate --model DIR --dataset DS [--split val] --out OUT [--max-recall-cost 0.3]
                     [--accept T] [--json]

DIR: a model folder (ball_stage1/2.eenn and ball_ee_cnn.keras, as eeball-train --export writes).
DS/--split: the calibration patches, e.g. a stand-alone split of frames the robot would see
(`eeball-build-dataset --only-val --val-frames N --seed S --out DS`). Never a split that is used
to choose between networks or to test one.

The confidences come from the C++ engine (eeball.native), the code the robot runs; the
rules are eeball-train's (eeball.training.calibrate): acceptance = the lowest threshold with no
false positive on the split, exit = the largest threshold costing at most --max-recall-cost recall
points on it. --accept T keeps an acceptance threshold instead of choosing it (a network whose
CNN is another's, frozen, with only its exit retrained, keeps that CNN's operating point) and
chooses the exit at it. OUT gets the same network (weights unchanged) with the new thresholds in its engine
files, its peers, test vectors from 1,024 of the split's patches, and thresholds.json recording the
split and the rule. The new engine files are checked to give the same confidences as DIR's on
every patch of the split (only the thresholds may differ); a mismatch is an error.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
from pathlib import Path

os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")

import numpy as np  # noqa: E402

from eeball.training import calibrate as C, dataset as D  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", required=True, help="model folder (engine files + ball_ee_cnn.keras)")
    ap.add_argument("--dataset", required=True, help="dataset folder holding the calibration split")
    ap.add_argument("--split", default="val", help="split of --dataset to calibrate on (default: val)")
    ap.add_argument("--out", required=True, help="folder for the recalibrated copy (must not be --model)")
    ap.add_argument("--force", action="store_true", help="let --out overwrite the shipped networks")
    ap.add_argument("--max-recall-cost", type=float, default=0.3, help="recall points the exit may cost")
    ap.add_argument("--accept", type=float, help="keep this acceptance threshold (0 < T < 1); only the exit is chosen")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    if a.accept is not None and not 0.0 < a.accept < 1.0:
        ap.error(f"--accept {a.accept}: needs 0 < T < 1")
    from eeball.evaluation import evaluate as EV
    model, out = Path(a.model), Path(a.out)
    if not EV.has_engine_files(model) or not (model / "ball_ee_cnn.keras").is_file():
        sys.exit(f"{model}: needs ball_stage1.eenn, ball_stage2.eenn and ball_ee_cnn.keras")
    if out.resolve() == model.resolve():
        sys.exit("--out must be a new folder: the model's own files are kept as they are")
    from eeball.training.shipped import refuse_unless_forced
    refuse_unless_forced(out, a.force, "eeball-calibrate")
    if not list(Path(a.dataset).glob(f"{a.split}-*.npz")):
        sys.exit(f"{a.dataset}: no '{a.split}' split")
    d = D.load_split(Path(a.dataset), a.split)
    label = d["label"].astype(int)
    if (label == 0).sum() == 0 or (label == 1).sum() == 0:
        sys.exit(f"{a.dataset}/{a.split}: needs both positives and negatives")
    exit_conf, cnn_out, _ = EV.infer_engine(model, d["patches"])
    if a.accept is None:
        et, accept, info = C.thresholds(exit_conf, cnn_out[:, 0], label, a.max_recall_cost)
    else:
        accept = float(np.float32(a.accept))
        et, info = C.exit_threshold(exit_conf, cnn_out[:, 0], label, accept, a.max_recall_cost / 100)
    old_et, old_accept = EV.thresholds_of(model)

    import keras
    from eeball.nn import export as E, model as M  # noqa: F401 - registers BallHead
    ee = keras.models.load_model(model / "ball_ee_cnn.keras", compile=False)
    out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(0)
    tv = d["patches"][np.sort(rng.choice(len(label), min(1024, len(label)), replace=False))]
    s = E.export_engine_files(ee, out, et, accept, test_patches=tv, log=lambda *_: None)
    shutil.copy2(model / "ball_ee_cnn.keras", out / "ball_ee_cnn.keras")
    # the same network: the re-exported engine files must give DIR's confidences on every patch
    e2, o2, _ = EV.infer_engine(out, d["patches"])
    if not (np.array_equal(e2, exit_conf) and np.array_equal(o2, cnn_out)):
        sys.exit(f"{out}: the re-exported network's confidences differ from {model}'s "
                 f"(max |d| {float(np.abs(o2 - cnn_out).max()):.3g}); not a recalibrated copy")
    manifest = D.load_manifest(Path(a.dataset)) if (Path(a.dataset) / "manifest.json").is_file() else {}
    split_info = manifest.get("splits", {}).get(a.split, {})
    thr = {"exit_threshold": et, "accept_threshold": accept, "calibration": info,
           "calibration_split": {**D.class_table(d), "dataset": str(a.dataset), "split": a.split,
                                 "seed": split_info.get("seed"), "frames": split_info.get("frames")},
           "max_recall_cost_points": a.max_recall_cost, "recalibrated_from": str(model),
           "previous": {"exit_threshold": old_et, "accept_threshold": old_accept},
           "confidences": "C++ engine (eeball.native); the re-exported files checked equal on every patch",
           "rule": C.rule(a.max_recall_cost) if a.accept is None else
                   {**C.rule(a.max_recall_cost), "accept": f"kept at {accept:.9g} (--accept)"}}
    (out / "thresholds.json").write_text(json.dumps(thr, indent=2))
    if a.json:
        print(json.dumps({**thr, "export": s}, default=float))
    else:
        print(f"{model} -> {out}: accept {old_accept:.6g} -> {accept:.6g}, exit {old_et:.6g} -> {et:.6g}; "
              f"on {a.dataset}/{a.split} ({int((label == 0).sum())} negatives, {int(label.sum())} positives): "
              f"exit share {100 * info['exit_share']:.1f} %, recall {100 * info['recall_with_exit']:.2f} % "
              f"(exit costs {info['recall_cost_points']:.2f} points)")


if __name__ == "__main__":
    main()
