#!/usr/bin/env python3
"""Train the paper's ball CNN, then its Early Exit; calibrate thresholds; export (docs/training.md).

    eeball-train --dataset DIR [--out data/run] [--export config/models] [--json]

1. CNN (eeball.nn.model.build_cnn) with the composite loss (eeball.training.loss: focal w_c = 1, Manhattan
   w_p = 0.5, per-sample and confusion-cell weights, w_fp = 1000) and the growing augmentation
   (eeball.training.augment), one Keras fit per epoch, until the loss on the calibration split (carved
   from the training frames) has not improved for --patience epochs or the --minutes budget is
   spent; the learning rate decays by a cosine over that budget (--schedule). The weights kept
   are those of the epoch with the lowest calibration loss (--select; `score` keeps the best
   calibration recall at zero false positives instead). --init FILE starts this phase from a saved
   CNN (fine-tuning, e.g. on a set grown by eeball-mine-patches) with the augmentation at full
   strength from the first epoch; --cnn FILE skips this phase.
2. All base layers frozen (trainable = False), the exit attached after the first SeparableConv2D
   block (eeball.nn.model.build_ee_cnn) and trained with the confidence loss and w_fn = 100, stopped the
   same way; kept: the epoch with the largest calibration exit share within the recall cost
   (--exit-select; `loss` keeps the lowest calibration loss).
3. Thresholds on the calibration split (eeball.training.calibrate): acceptance = lowest with no false
   positive, exit = largest costing <= 0.3 recall points. The validation split is never read.
4. --export DIR: the EE-CNN through eeball.nn.export (the engine's .eenn files, peers, test
   vectors from calibration patches) with those thresholds, plus DIR/ball_ee_cnn.keras and
   DIR/thresholds.json.
Every epoch is logged to OUT/log.csv (and OUT/train.log when run with nohup), checkpoints
to OUT/checkpoints/.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import shutil
import sys
import time
from pathlib import Path

os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")

import numpy as np


def log(msg):
    print(f"[{time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)


def make_train_ds(x, t, batch, params, seed, epoch):
    import tensorflow as tf
    from eeball.training import augment as A
    rng = np.random.default_rng([seed, epoch])
    idx = rng.permutation(len(x))
    nb = int(np.ceil(len(x) / batch))

    def gen():
        for b in range(nb):
            j = np.sort(idx[b * batch:(b + 1) * batch])
            yield x[j], t[j]
    ds = tf.data.Dataset.from_generator(gen, output_signature=(
        tf.TensorSpec([None, 32, 32, 3], tf.uint8), tf.TensorSpec([None, 5], tf.float32)))
    seeds = tf.data.Dataset.range(nb).map(lambda i: tf.stack([tf.cast(i, tf.int32), tf.constant(seed * 1000 + epoch,
                                                                                              tf.int32)]))

    def aug(xy, s):
        im, tt = xy
        return A.augment(tf.cast(im, tf.float32), tt, params, s)
    return tf.data.Dataset.zip((ds, seeds)).map(aug, num_parallel_calls=2).prefetch(4)


def batched_loss(loss_fn, t, pred, batch=2048):
    """The loss over a split from its predictions, as Keras' evaluate() reports it: the mean of the
    per-batch losses weighted by batch size (the position term is normalised per batch)."""
    import tensorflow as tf
    total = 0.0
    for i in range(0, len(t), batch):
        total += float(loss_fn(tf.constant(t[i:i + batch]), tf.constant(pred[i:i + batch]))) * len(t[i:i + batch])
    return total / max(1, len(t))


def calib_stats(conf, label):
    """FP/recall at 0.5 and the recall at the zero-false-positive threshold."""
    from eeball.training import calibrate as C
    pos = label == 1
    acc = C.acceptance_threshold(conf, label)
    r0 = float((conf[pos] >= acc).mean())
    return {"fp@0.5": int(((conf >= 0.5) & ~pos).sum()), "recall@0.5": float((conf[pos] >= 0.5).mean()),
            "zero_fp_threshold": acc, "recall@zero_fp": r0, "score": r0}


class Logger:
    def __init__(self, path):
        self.path = Path(path)
        self.rows = []

    def add(self, row):
        self.rows.append(row)
        keys = []
        for r in self.rows:
            keys += [k for k in r if k not in keys]
        with open(self.path, "w", newline="") as f:
            w = csv.DictWriter(f, keys)
            w.writeheader()
            w.writerows(self.rows)


def fit_phase(name, model, loss_fn, x, t, xc, tc, args, logger, ckpt_dir, epochs_max, patience, lr, budget_s,
              schedule_fn, stats_fn, select):
    """One phase (cnn or exit): per-epoch fit, early stopping when the calibration loss has not improved for
    `patience` epochs; the checkpoint kept is the best by `select`: "loss" (calibration loss) or "score"
    (stats_fn's score on calibration, higher is better)."""
    import keras
    from eeball.training.lr_schedule import cosine_lr
    opt = keras.optimizers.Adam(lr)
    model.compile(optimizer=opt, loss=loss_fn, jit_compile=False)
    best, best_epoch, best_w = np.inf, -1, None
    best_loss, wait, since_lr = np.inf, 0, 0
    t0 = time.time()
    verbose = 0 if args.quiet else (1 if sys.stderr.isatty() or args.progress else 2)
    for epoch in range(epochs_max):
        te = time.time()
        if args.schedule == "cosine":
            opt.learning_rate.assign(cosine_lr(lr, lr * args.lr_floor, (te - t0) / budget_s))
        cur_lr = float(keras.ops.convert_to_numpy(opt.learning_rate))
        params = schedule_fn(epoch)
        ds = make_train_ds(x, t, args.batch, params, args.seed + (0 if name == "cnn" else 7), epoch)
        h = model.fit(ds, epochs=epoch + 1, initial_epoch=epoch, verbose=verbose)
        train_loss = float(h.history["loss"][-1])
        pred = model.predict(xc, batch_size=2048, verbose=0)  # one pass over calib for the loss and the stats
        calib_loss = batched_loss(loss_fn, tc, pred)
        stats = stats_fn(pred[:, 0])
        objective = calib_loss if select == "loss" else -stats["score"]
        improved = objective < best - 1e-6
        if improved:
            best, best_epoch, best_w = objective, epoch, model.get_weights()
            model.save(ckpt_dir / f"{name}_best.keras")
        if calib_loss < best_loss - 1e-6:
            best_loss, wait, since_lr = calib_loss, 0, 0
        else:
            wait += 1
            since_lr += 1
        model.save(ckpt_dir / f"{name}_last.keras")
        row = {"phase": name, "epoch": epoch, "train_loss": train_loss, "calib_loss": calib_loss, **stats,
               "lr": cur_lr, "aug_affine": params.p_affine, "aug_photo": params.p_photo,
               "seconds": time.time() - te, "best": int(improved)}
        logger.add(row)
        shown = " ".join(f"{k} {v:.4f}" if isinstance(v, float) else f"{k} {v}" for k, v in stats.items())
        log(f"{name} epoch {epoch}: loss {train_loss:.4f} calib {calib_loss:.4f} {shown} lr {cur_lr:.2e} "
            f"({row['seconds']:.0f} s){' *' if improved else ''}")
        if args.schedule == "plateau" and since_lr >= args.lr_patience:
            opt.learning_rate.assign(cur_lr * 0.5)
            since_lr = 0
        if wait >= patience:
            log(f"{name}: calibration loss did not improve for {patience} epochs, stopping")
            break
        elapsed = time.time() - t0
        if elapsed + elapsed / (epoch + 1) > budget_s:  # another epoch of the mean length would overrun
            log(f"{name}: time budget of {budget_s / 60:.0f} min reached, stopping")
            break
    if best_w is not None:
        model.set_weights(best_w)
    return {"epochs": epoch + 1, "best_epoch": best_epoch, "select": select,
            "best_calib_objective": best if select == "loss" else -best, "best_calib_loss": best_loss,
            "seconds": time.time() - t0}


def repeat_real_positives(d: dict, k: int) -> dict:
    """The split with every real positive candidate (source candidate, label 1) k times; the copies differ
    once augmented. Lets the robot's own candidates weigh k times as much as a jittered ball."""
    from eeball.training import dataset as D
    real = np.flatnonzero((d["source"] == D.SOURCE_CANDIDATE) & (d["label"] == 1))
    idx = np.concatenate([np.arange(len(d["label"])), np.repeat(real, k - 1)])
    return D.take(d, np.sort(idx))


def load_cnn(path):
    """A saved CNN of the paper's architecture (train.py checkpoint or cnn.keras), or the base of a saved
    EE-CNN (ball_ee_cnn.keras of an export)."""
    import keras
    from eeball.nn import model as M  # noqa: F401 - registers the custom layers
    saved = keras.models.load_model(path, compile=False)
    if saved.count_params() == 6686 + 513 and "exit_dense" in [layer.name for layer in saved.layers]:
        # an exported EE-CNN (e.g. config/models/ball_ee_cnn.keras): its base, layer by layer
        cnn = M.build_cnn()
        for layer in cnn.layers:
            layer.set_weights(saved.get_layer(layer.name).get_weights())
        return cnn
    if saved.count_params() != 6686:
        sys.exit(f"{path}: not the paper's CNN or EE-CNN ({saved.count_params()} parameters, expected 6686 "
                 "or 6686 + 513)")
    return saved


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dataset", required=True)
    ap.add_argument("--out", default="data/run")
    ap.add_argument("--export", help="export the trained EE-CNN to this folder (e.g. config/models)")
    ap.add_argument("--no-peers", action="store_true", help="export without .tflite/.onnx")
    ap.add_argument("--force", action="store_true", help="let --export overwrite the shipped networks")
    ap.add_argument("--batch", type=int, default=512)
    ap.add_argument("--lr", type=float, default=3e-3)
    ap.add_argument("--exit-lr", type=float, default=3e-3)
    ap.add_argument("--epochs", type=int, default=80, help="max CNN epochs")
    ap.add_argument("--exit-epochs", type=int, default=20, help="max exit epochs")
    ap.add_argument("--patience", type=int, default=6)
    ap.add_argument("--exit-patience", type=int, default=3)
    ap.add_argument("--schedule", choices=["cosine", "plateau"], default="cosine",
                    help="learning rate: cosine decay over each phase's time budget, or halve on plateau")
    ap.add_argument("--lr-floor", type=float, default=0.02, help="cosine: final rate as a share of the first")
    ap.add_argument("--lr-patience", type=int, default=2, help="plateau: halve the learning rate after this "
                                                             "many epochs without improvement")
    ap.add_argument("--cnn", help="skip phase 1: train the exit on this saved CNN (e.g. RUN/checkpoints/"
                                  "cnn_last.keras)")
    ap.add_argument("--mix", action="append", default=[], metavar="DIR",
                    help="also train on DIR's train split and calibrate on DIR's calib split where it has one (a "
                         "team's own patches, eeball-build-dataset --coco --split auto, mixed with --dataset's "
                         "simulator patches; repeatable)")
    ap.add_argument("--mix-repeat", type=int, default=1,
                    help="--mix: each of its training patches this many times (a small set among many)")
    ap.add_argument("--init", help="phase 1 starts from this saved CNN instead of random weights (fine-tuning, "
                                   "full augmentation from the first epoch)")
    ap.add_argument("--select", choices=["loss", "score"], default="loss",
                    help="CNN checkpoint kept, chosen on calibration: loss, or score = recall at zero false "
                         "positives (hinges on the single highest negative: noisy)")
    ap.add_argument("--exit-select", choices=["loss", "score"], default="score",
                    help="exit checkpoint kept, chosen on calibration: score = exit share within the recall "
                         "cost (a mean over all patches), or loss")
    ap.add_argument("--minutes", type=float, default=40, help="time budget of the CNN phase")
    ap.add_argument("--exit-target", choices=["cnn", "label"], default="cnn",
                    help="exit training targets: cnn = ball AND accepted by the frozen CNN (what the exit's "
                         "recall cost counts), label = the ball labels")
    ap.add_argument("--exit-minutes", type=float, default=10, help="time budget of the exit phase")
    ap.add_argument("--aug-ramp", type=int, default=4)
    ap.add_argument("--photometric-from", type=int, default=3)
    ap.add_argument("--max-recall-cost", type=float, default=0.3, help="exit threshold: recall points")
    ap.add_argument("--limit", type=int, help="use only the first N training patches (smoke runs)")
    ap.add_argument("--real-positive-repeat", type=int, default=1,
                    help="repeat every real ball candidate of the train split K times (the robot's own "
                         "positives, scarce beside the jittered ones; calibration is never repeated)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--progress", action="store_true", help="Keras progress bar even without a terminal")
    ap.add_argument("--quiet", action="store_true")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    if args.init and args.cnn:
        ap.error("--init and --cnn exclude each other (--cnn skips the phase --init starts)")
    if args.export:  # before hours of training, not after
        from eeball.training.shipped import refuse_unless_forced
        refuse_unless_forced(Path(args.export), args.force, "eeball-train --export")
    real_stdout = sys.stdout
    if args.json:  # Keras progress bars print to stdout: keep stdout for the one JSON line
        sys.stdout = sys.stderr

    import keras
    import tensorflow as tf
    from eeball.nn import model as M
    from eeball.training import augment as A, calibrate as C, dataset as D, loss as L

    keras.utils.set_random_seed(args.seed)
    cnn_cells = dict(L.CNN_CELLS)
    t_start = time.time()
    out = Path(args.out)
    ckpt = out / "checkpoints"
    ckpt.mkdir(parents=True, exist_ok=True)
    tr, ca = D.load_split(args.dataset, "train"), D.load_split(args.dataset, "calib")
    if args.limit:
        tr = D.take(tr, slice(0, args.limit))
    for extra in args.mix:
        own = D.load_split(extra, "train")
        tr = D.concat([tr] + [own] * max(1, args.mix_repeat))
        if sorted(Path(extra).glob("calib-*.npz")):
            ca = D.concat([ca, D.load_split(extra, "calib")])
        log(f"mixed in {extra}: train {D.class_table(own)} x{max(1, args.mix_repeat)}")
    if args.real_positive_repeat > 1:
        tr = repeat_real_positives(tr, args.real_positive_repeat)
    x, t = tr["patches"], D.model_targets(tr)
    xc, tc = ca["patches"], D.model_targets(ca)
    log(f"train {D.class_table(tr)}; calib {D.class_table(ca)}")
    logger = Logger(out / "log.csv")

    # ---- 1. the CNN
    full_aug_epoch = args.aug_ramp + args.photometric_from  # first epoch at full augmentation strength
    if args.cnn:
        cnn = load_cnn(args.cnn)
        s1 = {"loaded": str(args.cnn)}
        last_aug_epoch = full_aug_epoch  # as after phase 1
        log(f"cnn: loaded {args.cnn}, phase 1 skipped")
    else:
        if args.init:
            cnn = load_cnn(args.init)
            aug0 = full_aug_epoch  # the augmentation the loaded CNN ended with
            log(f"cnn: starting from {args.init}")
        else:
            cnn = M.build_cnn()
            w, b = cnn.get_layer("dense").get_weights()
            cnn.get_layer("dense").set_weights([w, np.array([0.0, 16.0, 16.0], np.float32)])  # start at the centre
            aug0 = 0
        sched = lambda e: A.schedule(aug0 + e, args.aug_ramp, args.photometric_from)  # noqa: E731
        s1 = fit_phase("cnn", cnn, L.make_cnn_loss(cells=cnn_cells), x, t, xc, tc, args, logger, ckpt, args.epochs, args.patience,
                       args.lr, args.minutes * 60, sched, lambda conf: calib_stats(conf, tc[:, 0].astype(int)),
                       args.select)
        last_aug_epoch = aug0 + max(0, s1["epochs"] - 1)
        if args.init:
            s1["init"] = str(args.init)
    cnn.save(out / "cnn.keras")

    # ---- 2. the early exit on the frozen base
    ee = M.build_ee_cnn(cnn)
    for layer in cnn.layers:
        layer.trainable = False
    # the base is frozen: its calibration confidences and acceptance threshold are fixed for this phase
    lab = ca["label"].astype(int)
    cnn_conf = cnn.predict(xc, batch_size=2048, verbose=0)[:, 0]
    accept = C.acceptance_threshold(cnn_conf, lab)
    on_cnn = args.exit_target == "cnn"  # the exit learns the CNN's decision (loss.cnn_decision_targets)
    exit_out = (keras.layers.Concatenate(name="exit_and_cnn_conf")([ee.outputs[0], ee.outputs[1][:, :1]]) if on_cnn
                else ee.outputs[0])
    exit_model = keras.Model(ee.input, exit_out, name="ball_exit_train")
    exit_loss = L.make_exit_loss(cnn_accept=accept if on_cnn else None)
    log(f"exit targets: {args.exit_target} (CNN acceptance threshold on calibration {accept:.6g})")

    def exit_stats(exit_conf):
        _, info = C.exit_threshold(exit_conf, cnn_conf, lab, accept, args.max_recall_cost / 100)
        return {"exit_share": info["exit_share"], "recall_cost_points": info["recall_cost_points"],
                "score": info["exit_share"]}
    s2 = fit_phase("exit", exit_model, exit_loss, x, t, xc, tc, args, logger, ckpt, args.exit_epochs,
                   args.exit_patience, args.exit_lr, args.exit_minutes * 60,
                   lambda e: A.schedule(last_aug_epoch + e, args.aug_ramp, args.photometric_from), exit_stats,
                   args.exit_select)
    ee.save(out / "ee_cnn.keras")

    # ---- 3. thresholds on calibration
    exit_conf, cnn_out = ee.predict(xc.astype(np.float32), batch_size=2048, verbose=0)
    et, accept, info = C.thresholds(exit_conf[:, 0], cnn_out[:, 0], lab, args.max_recall_cost)
    thr = {"exit_threshold": et, "accept_threshold": accept, "calibration": info,
           "calibration_split": D.class_table(ca), "max_recall_cost_points": args.max_recall_cost,
           "rule": C.rule(args.max_recall_cost)}
    (out / "thresholds.json").write_text(json.dumps(thr, indent=2))
    log(f"thresholds: accept {accept:.9g}, exit {et:.9g}; calibration {info}")

    summary = {"dataset": str(args.dataset), "out": str(out), "train": D.class_table(tr),
               "calib": D.class_table(ca), "cnn": s1, "exit": s2, "thresholds": thr,
               "params": {"cnn": int(cnn.count_params()), "exit": int(ee.get_layer("exit_dense").count_params())},
               "loss": {"gamma": L.GAMMA, "alpha": L.ALPHA, "beta": L.BETA, "kappa": L.KAPPA, "w_c": L.W_C,
                        "w_p": L.W_P, "cnn_cells": cnn_cells, "exit_cells": L.EXIT_CELLS,
                        "exit_target": args.exit_target},
               "args": vars(args)}

    # ---- 4. export
    if args.export:
        from eeball.nn import export as E
        dst = Path(args.export)
        dst.mkdir(parents=True, exist_ok=True)
        rng = np.random.default_rng(0)
        tv = xc[np.sort(rng.choice(len(xc), min(1024, len(xc)), replace=False))]
        s = E.export_engine_files(ee, dst, et, accept, test_patches=tv, peers=not args.no_peers, log=log)
        ee.save(dst / "ball_ee_cnn.keras")
        (dst / "thresholds.json").write_text(json.dumps(thr, indent=2))
        summary["export"] = s
    summary["seconds"] = time.time() - t_start
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
    log(f"done in {summary['seconds'] / 60:.1f} min: {out}")
    if args.json:
        print(json.dumps(summary, default=float), file=real_stdout)


if __name__ == "__main__":
    main()
