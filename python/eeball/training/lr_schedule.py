"""Learning-rate schedule of the training phases (docs/training.md, "Training")."""
from __future__ import annotations

import math


def cosine_lr(lr0: float, floor: float, progress: float) -> float:
    """Cosine decay from lr0 (progress 0) to floor (progress 1); progress outside [0, 1] is clamped.
    train.py measures progress as the share of the phase's time budget spent."""
    p = min(max(progress, 0.0), 1.0)
    return floor + (lr0 - floor) * 0.5 * (1.0 + math.cos(math.pi * p))
