"""Matching percepts against the simulator's ground truth (demo, e2e benchmark)."""
from __future__ import annotations

import math


def percept_matches(percept, gt) -> bool:
    """A seen percept is correct when it lies on the ground-truth ball: its centre within
    the ball's image radius (at least 3 px) of the true centre."""
    if not gt.ball_visible:
        return False
    d = math.hypot(percept.center_x - gt.center_x, percept.center_y - gt.center_y)
    return d <= max(3.0, gt.radius_px)


def detectable(gt, min_visibility: float = 0.25, min_radius: float = 3.0) -> bool:
    """Balls the detector is expected to find (the candidate stage's criterion)."""
    return gt.ball_visible and gt.visibility >= min_visibility and gt.radius_px >= min_radius


def confusion(pairs) -> dict:
    """pairs: (percept, gt) per frame. Returns tp/fp/fn/tn, precision and recall."""
    tp = fp = fn = tn = 0
    for p, g in pairs:
        if p.seen:
            if percept_matches(p, g):
                tp += 1
            else:
                fp += 1
        elif detectable(g):
            fn += 1
        else:
            tn += 1
    precision = tp / (tp + fp) if tp + fp else 1.0
    recall = tp / (tp + fn) if tp + fn else 1.0
    return {"tp": tp, "fp": fp, "fn": fn, "tn": tn, "precision": precision, "recall": recall}


def percentile(values, q: float) -> float:
    if not values:
        return float("nan")
    s = sorted(values)
    k = (len(s) - 1) * q / 100.0
    lo, hi = math.floor(k), math.ceil(k)
    return s[lo] + (s[hi] - s[lo]) * (k - lo)
