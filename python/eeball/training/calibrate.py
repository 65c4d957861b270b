"""Threshold calibration on the calibration split (carved from the training frames; never on
validation). docs/training.md, "Thresholds".

acceptance threshold: the lowest threshold with no false positive on calibration, i.e. just above
    the highest confidence of any calibration negative (stage 2 accepts when conf >= threshold).
exit threshold: stage 1 rejects when exit confidence < threshold; the largest threshold whose
    recall cost (positives accepted without the exit but rejected by it, over all positives) is at
    most max_recall_cost (0.3 recall points = 0.003).
"""
from __future__ import annotations

import numpy as np


def _above(x: float) -> float:
    """Smallest float32 strictly above x, plus a relative margin of a few ulps for engine parity."""
    v = np.float32(x)
    for _ in range(4):
        v = np.nextafter(v, np.float32(np.inf), dtype=np.float32)
    return float(v)


def acceptance_threshold(conf: np.ndarray, label: np.ndarray, margin: float = 0.0) -> float:
    neg = conf[label == 0]
    if len(neg) == 0:
        return 0.5
    t = _above(float(neg.max()) + margin)
    return min(t, 1.0)


def exit_threshold(exit_conf: np.ndarray, conf: np.ndarray, label: np.ndarray, accept: float,
                   max_recall_cost: float = 0.003) -> tuple[float, dict]:
    """Largest exit threshold with recall cost <= max_recall_cost. Returns (threshold, info)."""
    pos = label == 1
    n_pos = max(1, int(pos.sum()))
    tp_mask = pos & (conf >= accept)
    # exiting a true positive costs recall; the k-th smallest exit confidence among the TPs
    tp_exit = np.sort(exit_conf[tp_mask].astype(np.float64))
    allowed = int(np.floor(max_recall_cost * n_pos + 1e-9))
    if len(tp_exit) == 0:
        t = float(np.max(exit_conf)) if len(exit_conf) else 0.5
    elif allowed >= len(tp_exit):
        t = _above(float(tp_exit[-1]))
    else:
        # exits all with exit_conf < t: at most `allowed` TPs below t -> t = tp_exit[allowed]
        t = float(np.float32(tp_exit[allowed]))
        if t <= 0:
            t = 0.0
    exits = exit_conf < t
    info = {"exit_share": float(exits.mean()) if len(exits) else 0.0,
            "recall_without_exit": float(tp_mask.sum() / n_pos),
            "recall_with_exit": float((tp_mask & ~exits).sum() / n_pos),
            "recall_cost_points": float(100 * (tp_mask & exits).sum() / n_pos),
            "allowed_exited_tps": allowed}
    return t, info


def exit_curve(exit_conf, conf, label, accept, thresholds):
    """Exit share and recall loss (points) per exit threshold (for plots)."""
    pos = label == 1
    n_pos = max(1, int(pos.sum()))
    tp = pos & (conf >= accept)
    share, loss = [], []
    for t in thresholds:
        e = exit_conf < t
        share.append(float(e.mean()))
        loss.append(float(100 * (tp & e).sum() / n_pos))
    return np.asarray(share), np.asarray(loss)


def thresholds(exit_conf, conf, label, max_recall_cost_points: float = 0.3) -> tuple[float, float, dict]:
    """Both thresholds by the rules above (eeball-train and eeball-calibrate):
    -> (exit threshold, acceptance threshold, calibration info)."""
    accept = acceptance_threshold(conf, label)
    et, info = exit_threshold(exit_conf, conf, label, accept, max_recall_cost_points / 100)
    return et, accept, info


def rule(max_recall_cost_points: float) -> dict:
    """The rules in words, as thresholds.json records them."""
    return {"accept": "lowest threshold with no false positive on calibration",
            "exit": f"largest exit threshold costing <= {max_recall_cost_points} recall points on calibration"}
