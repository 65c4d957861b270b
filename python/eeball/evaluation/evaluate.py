#!/usr/bin/env python3
"""Evaluate the shipped (or any) EE-CNN on a patch dataset: the paper's two results tables.

    eeball-evaluate [--model config/models] --dataset DIR [--backend engine|keras] [--json]
                        [--plots DIR] [--report FILE.md]

--model: a folder with ball_stage1.eenn + ball_stage2.eenn (engine backend; their metadata hold
the exit and acceptance thresholds) and ball_ee_cnn.keras (keras backend, thresholds read from
the .eenn files, else thresholds.json). Default backend: the C++ engine (the robot's code) through
its Python bindings (eeball.native, built by ./scripts/setup.sh).
Tables for "training" (train + calib splits: all training frames) and "validation" (val split):
TP, FP, TN, FN, precision, recall for the CNN alone and for the EE-CNN, number and share of early
exits, centre error (Euclidean, px, on true positives), expected mean time per patch from the
measured stage times and the exit share; `at_equal_fp`: the recall (all positives and the robot's
own candidates) at the lowest acceptance threshold letting at most 0, 1, 3, 10 negatives of the
split through, so that networks can be compared at the same false positives. Plots (PNG): precision-recall curve, exit threshold vs
exit share and recall loss, centre-error histogram.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")

import numpy as np  # noqa: E402

from eeball import paths  # noqa: E402
from eeball.training import calibrate as C, dataset as D, metrics as MET  # noqa: E402


def has_engine_files(model_dir: Path) -> bool:
    """The C++ engine's two stage files are there (a network trained without --export has none)."""
    return (model_dir / "ball_stage1.eenn").is_file() and (model_dir / "ball_stage2.eenn").is_file()


def thresholds_of(model_dir: Path) -> tuple[float, float]:
    if has_engine_files(model_dir):
        from eeball.nn import export as E
        m1, m2 = E.read_eenn(model_dir / "ball_stage1.eenn")[1], E.read_eenn(model_dir / "ball_stage2.eenn")[1]
        return float(m1["exit_threshold"]), float(m2["accept_threshold"])
    t = json.loads((model_dir / "thresholds.json").read_text())
    return float(t["exit_threshold"]), float(t["accept_threshold"])


def infer_engine(model_dir: Path, patches: np.ndarray, repeat: int = 1, level: str | None = None,
                 timing: bool = False):
    """-> (exit_conf [N], out [N, 3] = confidence, x, y, info dict) from the C++ engine (eeball.native);
    stage 2 runs on every patch. info: n, level, thresholds; with timing, also the mean microseconds
    per patch of stage1, stage2 and full (the median of `repeat` passes)."""
    from eeball import native
    net = native.network(model_dir, level)
    e, conf, centre = net.infer(patches)
    info = (net.time_stages(patches, repeat) if timing else
            {"n": len(e), "level": net.level, "exit_threshold": net.exit_threshold,
             "accept_threshold": net.accept_threshold})
    return e, np.column_stack([conf, centre]), info


def infer_keras(model_dir_or_file: Path, patches: np.ndarray):
    import keras
    from eeball.nn import model as M  # noqa: F401 - registers BallHead
    p = Path(model_dir_or_file)
    f = p / "ball_ee_cnn.keras" if p.is_dir() else p
    ee = keras.models.load_model(f, compile=False)
    e, out = ee.predict(patches.astype(np.float32), batch_size=4096, verbose=0)
    return e[:, 0], out


def keras_timing(model_dir: Path, n: int = 300) -> dict:
    """Batch-1 Keras stage times (only used when no engine is available)."""
    import time
    import keras
    from eeball.nn import model as M
    ee = keras.models.load_model(Path(model_dir) / "ball_ee_cnn.keras", compile=False)
    s1, s2 = M.split_stages(ee)
    x = np.zeros((1, 32, 32, 3), np.float32)
    f = s1(x)[0]
    for _ in range(20):
        s1(x), s2(f)
    t = time.perf_counter()
    for _ in range(n):
        s1(x)
    a = (time.perf_counter() - t) / n * 1e6
    t = time.perf_counter()
    for _ in range(n):
        s2(f)
    b = (time.perf_counter() - t) / n * 1e6
    return {"stage1_us": a, "stage2_us": b, "full_us": a + b, "level": "keras eager batch 1"}


FP_BUDGETS = (0, 1, 3, 10)


def at_equal_fp(label, score, passed_exit, source, budgets=FP_BUDGETS) -> dict:
    """Recall of the EE-CNN (its exit as it is) at the lowest acceptance threshold that lets at most k
    negatives through, for each k of `budgets`: networks compared at the same number of false
    positives on one split, not each at the operating point its own calibration chose.
    -> {str(k): {"threshold", "fp", "recall", "recall_candidates"}}."""
    label = np.asarray(label).astype(int)
    passed_exit = np.asarray(passed_exit, bool)  # an exited patch is never accepted
    f32 = np.asarray(score).dtype == np.float32  # the engine's confidences: a threshold the engine can hold
    score = np.asarray(score, np.float64)
    neg = np.sort(score[(label == 0) & passed_exit])[::-1]
    pos = label == 1
    cand = pos & (np.asarray(source) == D.SOURCE_CANDIDATE)
    res = {}
    for k in budgets:
        # accepted: score >= threshold, just above the (k+1)-th highest negative that passed the exit
        if k >= len(neg):
            t = float("-inf")
        elif f32:  # the smallest float32 above the (k+1)-th negative: the same counts, usable as a parameter
            t = float(np.nextafter(np.float32(neg[k]), np.float32(np.inf)))
        else:
            t = float(np.nextafter(neg[k], np.inf))
        acc = passed_exit & (score >= t)
        res[str(k)] = {"threshold": t, "fp": int((acc & (label == 0)).sum()),
                       "recall": float(acc[pos].mean()) if pos.any() else None,
                       "recall_candidates": float(acc[cand].mean()) if cand.any() else None}
    return res


def mirrored(patches: np.ndarray) -> np.ndarray:
    """The patches with their columns reversed (EarlyExitBallDetector's mirrorCheck)."""
    return np.ascontiguousarray(patches[:, :, ::-1, :])


def mirror_scores(conf: np.ndarray, conf_mirrored: np.ndarray, gate: float):
    """EarlyExitBallDetector with mirrorCheck: from the gate on, the mean of the patch's and its mirror
    image's confidence (float32, as the engine adds them); below it the candidate is rejected (score -1).
    -> (score, looked)."""
    conf = np.asarray(conf, np.float32)
    looked = conf >= np.float32(gate)
    mean = np.float32(0.5) * (conf + np.asarray(conf_mirrored, np.float32))
    return np.where(looked, mean, np.float32(-1.0)).astype(np.float32), looked


def evaluate_split(d: dict, exit_conf, out, exit_t, accept, timing, budgets=FP_BUDGETS, looked=None) -> dict:
    """looked: with mirrorCheck, the patches that reached the gate (the others cannot be accepted)."""
    passed = exit_conf >= exit_t if looked is None else (exit_conf >= exit_t) & looked
    label = d["label"].astype(int)
    res = MET.tables(label, out[:, 0], out[:, 1:3], np.nan_to_num(d["center"]), exit_conf, accept, exit_t)
    cnn, ee = res["cnn"], res["ee_cnn"]
    by_source = {}
    for name, code in (("candidates", D.SOURCE_CANDIDATE), ("jittered", D.SOURCE_JITTER)):
        m = d["source"] == code
        if m.any():
            t = MET.tables(label[m], out[m, 0], out[m, 1:3], np.nan_to_num(d["center"][m]), exit_conf[m], accept,
                           exit_t)
            by_source[name] = {"patches": int(m.sum()), "positives": int(label[m].sum()),
                               "recall": t["ee_cnn"]["recall"], "fp": t["ee_cnn"]["fp"],
                               "early_exit_rate": t["ee_cnn"]["early_exit_rate"]}
    by_vis = {}
    for v in (0.25, 0.5, 0.75, 1.0):
        m = (label == 1) & np.isclose(d["visibility"], v)
        if m.any():
            by_vis[str(v)] = {"positives": int(m.sum()),
                              "recall": float(((out[m, 0] >= accept) & (exit_conf[m] >= exit_t)).mean())}
    t1, t2, tf_ = timing.get("stage1_us"), timing.get("stage2_us"), timing.get("full_us")
    r = {"tp": ee["tp"], "fp": ee["fp"], "tn": ee["tn"], "fn": ee["fn"], "precision": ee["precision"],
         "recall": ee["recall"], "recall_without_exit": cnn["recall"], "early_exits": ee["early_exits"],
         "early_exit_rate": ee["early_exit_rate"], "recall_cost_points": ee["recall_cost_points"],
         "center_error_px_mean": cnn["center_error_px_mean"], "center_error_px_std": cnn["center_error_px_std"],
         "patches": int(len(label)), "positives": int(label.sum()), "negatives": int((label == 0).sum()),
         "cnn": cnn, "ee_cnn": ee, "by_source": by_source, "recall_by_visibility": by_vis,
         "at_equal_fp": at_equal_fp(label, out[:, 0], passed, d["source"], budgets)}
    if t1 is not None:
        mean = MET.expected_time(ee["early_exit_rate"], t1, t2)
        r["time_us"] = {"stage1": t1, "stage2": t2, "full_cnn": tf_, "ee_full": t1 + t2, "expected_mean": mean,
                        "saving_vs_full_cnn": 1 - mean / tf_ if tf_ else None, "measured_on": timing.get("level")}
    return r


def plots(folder: Path, d: dict, exit_conf, out, exit_t, accept):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    folder.mkdir(parents=True, exist_ok=True)
    label = d["label"].astype(int)
    conf = out[:, 0].astype(np.float64)
    # precision-recall over the acceptance threshold (CNN alone)
    order = np.argsort(-conf)
    tp = np.cumsum(label[order] == 1)
    fp = np.cumsum(label[order] == 0)
    prec, rec = tp / np.maximum(1, tp + fp), tp / max(1, label.sum())
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot(rec, prec)
    r_acc = ((conf >= accept) & (label == 1)).sum() / max(1, label.sum())
    p_acc = ((conf >= accept) & (label == 1)).sum() / max(1, (conf >= accept).sum())
    ax.plot([r_acc], [p_acc], "o", label=f"accept threshold {accept:.4g}")
    ax.set_xlabel("recall")
    ax.set_ylabel("precision")
    ax.set_ylim(min(0.9, float(prec[int(0.99 * len(prec))])), 1.001)
    ax.set_title("validation: precision-recall (CNN)")
    ax.legend(loc="lower left")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(folder / "precision_recall.png", dpi=110)
    plt.close(fig)
    # exit threshold vs exit share and recall loss
    ts = np.unique(np.concatenate([np.linspace(0, 1, 201), np.quantile(exit_conf, np.linspace(0, 1, 201))]))
    share, loss = C.exit_curve(exit_conf, conf, label, accept, ts)
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot(ts, 100 * share, label="exit share [%]")
    ax.set_xlabel("exit threshold")
    ax.set_ylabel("early exits [% of patches]")
    ax2 = ax.twinx()
    ax2.plot(ts, loss, "r", label="recall loss [points]")
    ax2.set_ylabel("recall loss [points]", color="r")
    ax2.set_ylim(0, max(1.0, min(5.0, float(loss.max()))))
    ax.axvline(exit_t, color="k", ls="--", lw=0.8)
    ax.set_title(f"validation: exit threshold {exit_t:.4g}")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(folder / "exit_threshold.png", dpi=110)
    plt.close(fig)
    # centre error histogram on true positives
    tpm = (label == 1) & (conf >= accept)
    err = np.sqrt(((out[tpm, 1:3] - d["center"][tpm]) ** 2).sum(1))
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.hist(err, bins=np.linspace(0, 4, 81))
    ax.set_xlabel("centre error [px, patch coordinates]")
    ax.set_ylabel("true positives")
    ax.set_title(f"validation: {err.mean():.3f} +- {err.std():.3f} px" if len(err) else "validation")
    fig.tight_layout()
    fig.savefig(folder / "center_error.png", dpi=110)
    plt.close(fig)
    return [str(folder / n) for n in ("precision_recall.png", "exit_threshold.png", "center_error.png")]


def pct(x):
    return f"{100 * x:.2f}%"


def markdown(res: dict) -> str:
    lines = ["Original CNN:", "", "| | TP | FP | TN | FN | P | R |", "|---|---|---|---|---|---|---|"]
    for split in ("training", "validation"):
        if split in res:
            c = res[split]["cnn"]
            lines.append(f"| {split} | {c['tp']} | {c['fp']} | {c['tn']} | {c['fn']} | {pct(c['precision'])} | "
                         f"{pct(c['recall'])} |")
    lines += ["", "EE-CNN (#EE: early exits):", "", "| | TP | FP | TN | FN | P | R | #EE |",
              "|---|---|---|---|---|---|---|---|"]
    for split in ("training", "validation"):
        if split in res:
            e, c = res[split]["ee_cnn"], res[split]["cnn"]
            lines.append(f"| {split} | {e['tp']} | {e['fp']} | {e['tn']} | {e['fn']} | {pct(e['precision'])} | "
                         f"{pct(e['recall'])} ({100 * (e['recall'] - c['recall']):+.2f} pt) | {e['early_exits']} "
                         f"({pct(e['early_exit_rate'])}) |")
    lines.append("")
    for split in ("training", "validation"):
        if split in res:
            r = res[split]
            lines.append(f"- {split}: centre error {r['center_error_px_mean']:.3f} +- {r['center_error_px_std']:.3f} px "
                         f"(true positives)")
            if "time_us" in r:
                t = r["time_us"]
                lines.append(f"- {split}: stage 1 {t['stage1']:.2f} us, stage 2 {t['stage2']:.2f} us, full CNN "
                             f"{t['full_cnn']:.2f} us -> expected mean {t['expected_mean']:.2f} us per patch "
                             f"({-100 * t['saving_vs_full_cnn']:+.1f} % vs. the full CNN; {t['measured_on']})")
    for split in ("training", "validation"):
        if split in res and res[split].get("at_equal_fp"):
            lines += ["", f"{split}: at equal false positives (the lowest threshold letting at most k negatives "
                          "through, the exit as it is):", "",
                      "| k | threshold | FP | recall | recall on the robot's candidates |", "|---:|---:|---:|---:|---:|"]
            for k, r in res[split]["at_equal_fp"].items():
                cand = "-" if r["recall_candidates"] is None else pct(r["recall_candidates"])
                rec = "-" if r["recall"] is None else pct(r["recall"])
                lines.append(f"| {k} | {r['threshold']:.4f} | {r['fp']} | {rec} | {cand} |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", default=str(paths.models_dir()))
    ap.add_argument("--dataset", required=True)
    ap.add_argument("--backend", choices=["engine", "keras"], default="engine")
    ap.add_argument("--splits", default="training,validation")
    ap.add_argument("--plots", help="folder for the PNG plots (default: none)")
    ap.add_argument("--report", help="write the markdown tables to this file")
    ap.add_argument("--repeat", type=int, default=25, help="engine timing passes over 4,000 patches (the median pass reported)")
    ap.add_argument("--budgets", default=",".join(map(str, FP_BUDGETS)),
                    help="false-positive budgets of at_equal_fp (default 0,1,3,10)")
    ap.add_argument("--mirror-gate", type=float,
                    help="evaluate EarlyExitBallDetector's mirrorCheck: from this confidence on, the mean with the "
                         "mirror image's confidence decides (below it: rejected)")
    ap.add_argument("--mirror-threshold", type=float,
                    help="with --mirror-gate: the acceptance threshold on that mean (default: the model's)")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    model = Path(a.model)
    exit_t, accept = thresholds_of(model)
    budgets = tuple(int(b) for b in a.budgets.split(","))
    if a.mirror_threshold is not None and a.mirror_gate is None:
        sys.exit("--mirror-threshold needs --mirror-gate")
    if a.mirror_gate is not None and a.mirror_threshold is not None:
        accept = a.mirror_threshold
    splits = {"training": ["train", "calib"], "validation": ["val"]}
    res = {"model": str(model), "backend": a.backend, "dataset": str(a.dataset), "exit_threshold": exit_t,
           "accept_threshold": accept}
    if a.mirror_gate is not None:
        res["mirror"] = {"gate": a.mirror_gate, "accept_threshold_on_mean": accept}
    timing = None
    for name in a.splits.split(","):
        d = D.concat([D.load_split(a.dataset, s) for s in splits[name]
                      if list(Path(a.dataset).glob(f"{s}-*.npz"))])
        if a.backend == "engine":
            e, out, _ = infer_engine(model, d["patches"])
            # stage times: the median of --repeat passes over 4,000 patches (never the fastest)
            timing = timing or infer_engine(model, d["patches"][:4000], repeat=a.repeat, timing=True)[2]
        else:
            e, out = infer_keras(model, d["patches"])
            if timing is None:
                timing = (infer_engine(model, d["patches"][:4000], repeat=a.repeat, timing=True)[2]
                          if has_engine_files(model) else keras_timing(model))
        looked = None
        if a.mirror_gate is not None:
            om = (infer_engine(model, mirrored(d["patches"]))[1] if a.backend == "engine"
                  else infer_keras(model, mirrored(d["patches"]))[1])
            score, looked = mirror_scores(out[:, 0], om[:, 0], a.mirror_gate)
            out = out.copy()
            out[:, 0] = score  # the centre stays the patch's own (as the detector reports it)
        res[name] = evaluate_split(d, e, out, exit_t, accept, timing, budgets, looked)
        if looked is not None:
            # the patches the detector looks at again: past the exit and at the gate
            res[name]["mirror_looked_share"] = float((looked & (e >= exit_t)).mean())
        res[name]["class_table"] = D.class_table(d)
        if name == "validation" and a.plots:
            res["plots"] = plots(Path(a.plots), d, e, out, exit_t, accept)
    md = markdown(res)
    if a.report:
        Path(a.report).write_text(md)
    if a.json:
        print(json.dumps(res, default=float))
    else:
        print(f"model {model} ({a.backend}), exit threshold {exit_t:.6g}, accept threshold {accept:.6g}")
        print(md)


if __name__ == "__main__":
    main()
