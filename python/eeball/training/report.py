"""A network's REPORT (experiments/<date>-<subject>/README.md) from an evaluation (eeball-evaluate --json), the training summary
(RUN/summary.json) and the dataset manifest.

    python -m eeball.training.report --eval EVAL.json [--eval-keras EVAL_KERAS.json] --run RUN --dataset DIR --out REPORT.md

Sections of an existing REPORT.md that this does not write (the frame-level evaluation, notes
written by hand) are kept, each after the section it followed.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path


def pct(x):
    return f"{100 * x:.2f} %"


def tables(ev: dict) -> list[str]:
    out = ["**Original CNN**", "", "| | TP | FP | TN | FN | P | R |", "|---|---:|---:|---:|---:|---:|---:|"]
    for s in ("training", "validation"):
        c = ev[s]["cnn"]
        out.append(f"| {s} | {c['tp']} | {c['fp']} | {c['tn']} | {c['fn']} | {pct(c['precision'])} | {pct(c['recall'])} |")
    out += ["", "**EE-CNN** (#EE: patches rejected by the early exit)", "",
            "| | TP | FP | TN | FN | P | R | #EE |", "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for s in ("training", "validation"):
        e, c = ev[s]["ee_cnn"], ev[s]["cnn"]
        out.append(f"| {s} | {e['tp']} | {e['fp']} | {e['tn']} | {e['fn']} | {pct(e['precision'])} | "
                   f"{pct(e['recall'])} ({100 * (e['recall'] - c['recall']):+.2f} pt) | {e['early_exits']} "
                   f"({pct(e['early_exit_rate'])}) |")
    return out


def sections(text: str) -> list[tuple[str, str]]:
    """(heading, text) per "## " section, the part before the first as heading ""."""
    out, head, buf = [], "", []
    for line in text.splitlines(keepends=True):
        if line.startswith("## "):
            out.append((head, "".join(buf)))
            head, buf = line.strip(), []
        buf.append(line)
    out.append((head, "".join(buf)))
    return out


def keep_sections(new: str, old: str) -> str:
    """new, with the "## " sections of old that new does not have, each placed after the last
    section of new that came before it in old (the title part counts as one)."""
    made = sections(new)
    have = {h for h, _ in made}
    after: dict[str, list[str]] = {}
    prev = ""
    for head, text in sections(old):
        if head and head not in have:
            after.setdefault(prev, []).append(text if text.endswith("\n") else text + "\n")
        elif head in have:
            prev = head
    out = []
    for head, text in made:
        out.append(text if text.endswith("\n") or not after.get(head) else text + "\n")
        out += after.get(head, [])
    return "".join(out)


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--eval", required=True)
    ap.add_argument("--eval-keras")
    ap.add_argument("--run", required=True)
    ap.add_argument("--dataset", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--eval-command", default="")
    ap.add_argument("--train-command", default="")
    a = ap.parse_args(argv)
    ev = json.loads(Path(a.eval).read_text())
    run = json.loads((Path(a.run) / "summary.json").read_text())
    man = json.loads((Path(a.dataset) / "manifest.json").read_text())
    v, t = ev["validation"], ev["training"]
    L = ["# Shipped ball networks: evaluation report", "",
         "Files: `ball_stage1.eenn`, `ball_stage2.eenn` (C++ engine, thresholds in their metadata), "
         "`ball_ee_cnn.keras`, `ball_{full,stage1,stage2}.{tflite,onnx}` (speed peers), `test_vectors.bin` "
         "(engine parity, 1,024 calibration patches), `thresholds.json`. Trained by `eeball-train` "
         "(docs/training.md) on the simulated dataset below.", "",
         f"- exit threshold **{ev['exit_threshold']:.9g}** (stage 1 rejects when exit confidence < it), "
         f"acceptance threshold **{ev['accept_threshold']:.9g}** (a ball when confidence >= it); both chosen "
         "on the calibration split (training frames), never on validation.",
         f"- backend of the tables: **{ev['backend']}**" + (" (C++ engine, modules/cnn, via "
                                                           "eeball.native)" if ev['backend'] == 'engine' else ""),
         ""]
    L += ["## Dataset", "", "| | Ball | No ball | Total | frames | seed |", "|---|---:|---:|---:|---:|---:|"]
    tf_, vf = man["training_frames"], man["validation_frames"]
    L.append(f"| Training (train + calib) | {tf_['ball']} ({pct(tf_['ball_share'])}) | {tf_['no_ball']} "
             f"({pct(tf_['no_ball_share'])}) | {tf_['total']} | {tf_['frames']} | {tf_['seed']} |")
    for s in ("train", "calib"):
        x = man["splits"][s]
        L.append(f"| &nbsp; {s} | {x['ball']} ({pct(x['ball_share'])}) | {x['no_ball']} ({pct(x['no_ball_share'])}) "
                 f"| {x['total']} | {x['frames']} | {x['seed']} |")
    L.append(f"| Validation | {vf['ball']} ({pct(vf['ball_share'])}) | {vf['no_ball']} ({pct(vf['no_ball_share'])}) "
             f"| {vf['total']} | {vf['frames']} | {vf['seed']} |")
    L += ["", f"Positives: {tf_['real_positive']} / {vf['real_positive']} real candidates (training / validation), "
          f"the rest jittered ball-centred candidates (docs/training.md). Candidates per frame "
          f"{tf_['candidates_per_frame_mean']:.1f} ± {tf_['candidates_per_frame_std']:.1f} (max "
          f"{tf_['candidates_per_frame_max']}). Build: `{man.get('build_command', man.get('command', ''))}`"
          + (f"; validation rebuilt with `{man['val_build_command']}`" if "val_build_command" in man else "")
          + f" ({man['build_seconds'] / 60:.0f} min).", ""]
    L += ["## Results", ""] + tables(ev) + [""]
    L += [f"- centre error (Euclidean, patch px, true positives): validation **{v['center_error_px_mean']:.3f} ± "
          f"{v['center_error_px_std']:.3f}**, training {t['center_error_px_mean']:.3f} ± {t['center_error_px_std']:.3f}",
          f"- recall cost of the exit on validation: {v['recall_cost_points']:.2f} points; early exits "
          f"{pct(v['early_exit_rate'])} of all validation patches"]
    if "time_us" in v:
        tt = v["time_us"]
        L.append(f"- stage times measured here ({tt['measured_on']}, this x86 machine, not a NAO): stage 1 "
                 f"{tt['stage1']:.2f} µs, stage 2 {tt['stage2']:.2f} µs, full CNN {tt['full_cnn']:.2f} µs; expected "
                 f"mean per patch with the validation exit share {tt['expected_mean']:.2f} µs "
                 f"({100 * tt['saving_vs_full_cnn']:.1f} % less than the full CNN)")
    bs = v.get("by_source", {})
    if bs:
        L.append("- validation recall (EE-CNN) by source: " + ", ".join(
            f"{k} {pct(x['recall'])} of {x['positives']} balls (FP {x['fp']})" for k, x in bs.items()))
    bv = v.get("recall_by_visibility", {})
    if bv:
        L.append("- validation recall by visibility: " + ", ".join(f"{k}: {pct(x['recall'])} ({x['positives']})"
                                                               for k, x in bv.items()))
    if a.eval_keras:
        k = json.loads(Path(a.eval_keras).read_text())["validation"]
        L.append(f"- Keras backend on validation: TP {k['tp']} FP {k['fp']} TN {k['tn']} FN {k['fn']}, exits "
                 f"{k['early_exits']} (engine: TP {v['tp']} FP {v['fp']} TN {v['tn']} FN {v['fn']}, exits {v['early_exits']})")
    targets = [("precision 100 % (0 FP)", v["fp"] == 0), ("recall >= 90 %", v["recall"] >= 0.9),
               ("early exits >= 45 %", v["early_exit_rate"] >= 0.45),
               ("exit recall cost <= 0.3 pt", v["recall_cost_points"] <= 0.3 + 1e-9),
               ("centre error <= 0.45 px", v["center_error_px_mean"] <= 0.45)]
    L += ["", "Targets on validation: " + "; ".join(f"{n}: {'met' if ok else 'NOT met'}" for n, ok in targets), ""]
    c1, c2 = run["cnn"], run["exit"]
    cnn_line = (f"CNN loaded from `{c1['loaded']}` (eeball-train --cnn: phase 1 not run here)" if "loaded" in c1 else
                f"CNN: {c1['epochs']} epochs (kept {c1['best_epoch']}, calibration loss {c1['best_calib_loss']:.4f}), "
                f"{c1['seconds'] / 60:.1f} min")
    L += ["## Training", "",
          f"- {cnn_line}; exit: {c2['epochs']} epochs (kept {c2['best_epoch']}), {c2['seconds'] / 60:.1f} min; "
          f"this run {run['seconds'] / 60:.1f} min on this machine (2 cores, no GPU)",
          f"- loss: focal gamma {run['loss']['gamma']}, alpha {run['loss']['alpha']}, w_c {run['loss']['w_c']}, "
          f"w_p {run['loss']['w_p']}, CNN cells {run['loss']['cnn_cells']}, exit cells {run['loss']['exit_cells']}, "
          f"sample weight 1 + {run['loss']['beta']} v (1 - {run['loss']['kappa']} c), exit targets "
          f"{run['loss'].get('exit_target', 'label')} (eeball-train --exit-target)",
          f"- calibration: {json.dumps(run['thresholds']['calibration'])}",
          f"- seed {run['args']['seed']}, batch {run['args']['batch']}, lr {run['args']['lr']}", "",
          "## Commands", "", "```", a.train_command, a.eval_command, "```", ""]
    text = "\n".join(L)
    out = Path(a.out)
    if out.is_file():
        text = keep_sections(text, out.read_text())
    out.write_text(text)


if __name__ == "__main__":
    main()
