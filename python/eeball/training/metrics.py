"""Confusion tables of the paper (original CNN and EE-CNN) and the centre error."""
from __future__ import annotations

import numpy as np


def tables(label, conf, xy, center, exit_conf=None, accept=0.5, exit_t=None) -> dict:
    """label [N] 0/1, conf [N] CNN confidence, xy [N, 2] predicted centre, center [N, 2] truth,
    exit_conf [N] early-exit confidence (None: no exit). Returns counts, precision, recall,
    centre error (on true positives), early exits."""
    label = np.asarray(label).astype(bool)
    acc = np.asarray(conf) >= accept
    out = {"cnn": _counts(label, acc)}
    tp = label & acc
    err = np.abs(np.asarray(xy) - np.asarray(center))
    l2 = np.sqrt((err ** 2).sum(1))
    out["cnn"]["center_error_px_mean"] = float(l2[tp].mean()) if tp.any() else float("nan")
    out["cnn"]["center_error_px_std"] = float(l2[tp].std()) if tp.any() else float("nan")
    out["cnn"]["center_error_l1_px_mean"] = float(err[tp].sum(1).mean()) if tp.any() else float("nan")
    lp = label
    out["cnn"]["center_error_all_positives_px_mean"] = float(l2[lp].mean()) if lp.any() else float("nan")
    if exit_conf is not None:
        exits = np.asarray(exit_conf) < exit_t
        ee = _counts(label, acc & ~exits)
        ee["early_exits"] = int(exits.sum())
        ee["early_exit_rate"] = float(exits.mean()) if len(exits) else 0.0
        ee["recall_cost_points"] = 100 * (out["cnn"]["recall"] - ee["recall"])
        ee["exited_positives"] = int((exits & label).sum())
        out["ee_cnn"] = ee
    return out


def _counts(label, pred) -> dict:
    tp = int((label & pred).sum())
    fp = int((~label & pred).sum())
    tn = int((~label & ~pred).sum())
    fn = int((label & ~pred).sum())
    return {"tp": tp, "fp": fp, "tn": tn, "fn": fn,
            "precision": tp / (tp + fp) if tp + fp else 1.0,
            "recall": tp / (tp + fn) if tp + fn else 0.0}


def expected_time(exit_rate: float, t_stage1: float, t_stage2: float) -> float:
    """Mean time per patch: stage 1 always, stage 2 for the patches that do not exit."""
    return t_stage1 + (1 - exit_rate) * t_stage2
