"""eeball.training.lr_schedule: the cosine decay's end points, midpoint, monotony and clamping."""

import pytest

from eeball.training.lr_schedule import cosine_lr


def test_cosine_end_points_and_midpoint():
    assert cosine_lr(3e-3, 6e-5, 0.0) == pytest.approx(3e-3)
    assert cosine_lr(3e-3, 6e-5, 1.0) == pytest.approx(6e-5)
    assert cosine_lr(3e-3, 6e-5, 0.5) == pytest.approx((3e-3 + 6e-5) / 2)
    # a quarter of the way: floor + (lr0 - floor) * (1 + cos(pi / 4)) / 2
    assert cosine_lr(1.0, 0.0, 0.25) == pytest.approx(0.8535534, rel=1e-6)


def test_cosine_decreases_and_clamps():
    values = [cosine_lr(1e-2, 1e-4, i / 20) for i in range(21)]
    assert all(a > b for a, b in zip(values, values[1:]))
    assert cosine_lr(1e-2, 1e-4, -0.5) == pytest.approx(1e-2)
    assert cosine_lr(1e-2, 1e-4, 1.7) == pytest.approx(1e-4)
