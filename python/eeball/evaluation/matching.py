"""Matching percepts against the simulator's ground truth: one counting rule for the demo, the
end-to-end benchmark and the frame-level evaluation (eeball-evaluate-frames).

The rule (symmetric: what cannot be a miss cannot be a hit either):

- a ball **counts** (is a positive, found or not) when it is visible, at least 25 % visible
  (``visible_fraction`` where the truth has it, else the quantised ``visibility``) and at least
  3 px in radius (``detectable``);
- an accept is **on the ball** when the ball is visible and the accept lies within
  max(radius, 4 px) of the true centre (``percept_matches``);
- per frame (the detector accepts at most one candidate per frame):
  - counted ball, accept on it: a hit (``tp``); counted ball, no accept on it: a miss (``fn``);
  - an accept not on the ball (also in a frame with a counted ball, which then is a miss as
    well): a false positive (``fp``, "a frame where something that is not the ball was
    accepted");
  - a ball that does not count (e.g. 10 % visible, 2 px): an accept on it is neither a hit nor a
    false positive (``uncounted_accepts``); no accept on it is neither a miss nor a true negative
    (``uncounted_misses``);
  - no visible ball and no accept: ``tn``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

MIN_VISIBILITY = 0.25
MIN_RADIUS = 3.0
MIN_MATCH_PX = 4.0


class Truth:
    """A ground-truth record shaped like ``sim_ground_truth_t`` (``center_x``, ``center_y``,
    ``radius_px``, ``visibility``, ``ball_visible``, ...), from the simulator's JSON dict
    (frames.jsonl ``ground_truth``, the frame pools), which also has ``visible_fraction``."""

    def __init__(self, d: dict):
        self.ball_visible = bool(d.get("ball_visible"))
        self.ball_in_scene = bool(d.get("ball_in_scene"))
        c = d.get("center") or (math.nan, math.nan)
        self.center_x, self.center_y = float(c[0]), float(c[1])
        self.radius_px = float(d.get("radius", 0.0))
        self.visibility = float(d.get("visibility", 0.0))
        self.visible_fraction = float(d.get("visible_fraction", self.visibility))
        self.ball_robot = d.get("ball_robot") or (math.nan, math.nan)


@dataclass(frozen=True)
class Percept:
    """The part of a percept the rule looks at (``ball_percept_t`` has the same names)."""
    seen: bool
    center_x: float = math.nan
    center_y: float = math.nan


def visible_share(gt) -> float:
    """The exact visible share: ``visible_fraction`` of the simulator's JSON and of ``sim_ground_truth_t``,
    else (a record without it) the quantised ``visibility`` (25 % steps; a visible
    ball is at least 0.25 there)."""
    v = getattr(gt, "visible_fraction", None)
    return float(gt.visibility if v is None else v)


def percept_matches(percept, gt) -> bool:
    """A seen percept lies on the ground-truth ball: within max(radius, 4 px) of the true centre."""
    if not gt.ball_visible:
        return False
    d = math.hypot(percept.center_x - gt.center_x, percept.center_y - gt.center_y)
    return d <= max(MIN_MATCH_PX, gt.radius_px)


def detectable(gt, min_visibility: float = MIN_VISIBILITY, min_radius: float = MIN_RADIUS) -> bool:
    """Balls that count as positives (the candidate stage's criterion): visible, at least 25 %
    visible, at least 3 px in radius."""
    return bool(gt.ball_visible) and visible_share(gt) >= min_visibility and gt.radius_px >= min_radius


@dataclass(frozen=True)
class Outcome:
    """One frame under the rule of this module."""
    counted: bool            # a counted ball (a positive) is in the frame
    hit: bool                # counted and accepted on it
    fp: bool                 # something that is not the ball was accepted
    uncounted_accept: bool   # accepted on a ball that does not count
    uncounted_miss: bool     # a visible ball that does not count, not accepted
    tn: bool                 # no visible ball, nothing accepted

    @property
    def miss(self) -> bool:
        return self.counted and not self.hit


def judge(percept, gt) -> Outcome:
    seen = bool(percept.seen)
    counted = detectable(gt)
    on_ball = seen and percept_matches(percept, gt)
    return Outcome(counted=counted, hit=counted and on_ball, fp=seen and not on_ball,
                   uncounted_accept=on_ball and not counted,
                   uncounted_miss=bool(gt.ball_visible) and not counted and not seen,
                   tn=not seen and not gt.ball_visible)


def confusion(pairs) -> dict:
    """pairs: (percept, gt) per frame. Returns tp (hits), fn (misses: every counted ball not hit,
    also in a frame with a false positive elsewhere), fp (frames with an accept off the ball), tn,
    uncounted_accepts, uncounted_misses, positives (= tp + fn), frames, precision, recall."""
    tp = fp = fn = tn = ua = um = n = 0
    for p, g in pairs:
        o = judge(p, g)
        n += 1
        tp += o.hit
        fn += o.miss
        fp += o.fp
        tn += o.tn
        ua += o.uncounted_accept
        um += o.uncounted_miss
    precision = tp / (tp + fp) if tp + fp else 1.0
    recall = tp / (tp + fn) if tp + fn else 1.0
    return {"tp": tp, "fp": fp, "fn": fn, "tn": tn, "uncounted_accepts": ua, "uncounted_misses": um,
            "positives": tp + fn, "frames": n, "precision": precision, "recall": recall}


def percentile(values, q: float, empty: float = float("nan")) -> float:
    """The q-th percentile (0..100) of values, linear between the two nearest; ``empty`` for no values."""
    if not values:
        return empty
    s = sorted(values)
    k = (len(s) - 1) * q / 100.0
    lo, hi = math.floor(k), math.ceil(k)
    return s[lo] + (s[hi] - s[lo]) * (k - lo)
