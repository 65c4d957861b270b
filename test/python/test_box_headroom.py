"""eeball-lab-box-headroom's pieces on hand-made inputs: which candidate is the ball's, what counts
as cut by the border, the shift into the image, and the tables it sums."""
import numpy as np

from eeball.lab import box_headroom as bh
from eeball.evaluation.matching import Truth


def truth(x=100.0, y=100.0, r=10.0, frac=1.0):
    return Truth({"ball_visible": True, "ball_in_scene": True, "center": [x, y], "radius": r,
                  "visible_fraction": frac, "visibility": frac})


def test_best_holding_takes_the_most_confident_box_that_holds_the_centre():
    out = np.array([[0.9, 0.95, 0, 0],    # high, but its box misses the centre
                    [0.9, 0.40, 0, 0],
                    [0.9, 0.60, 0, 0],
                    [0.1, 0.99, 0, 0]],   # holds the centre, but the exit rejects it
                   np.float32)
    cands = [{"box": [0, 0, 30], "patch": 0}, {"box": [85, 85, 30], "patch": 1},
             {"box": [90, 80, 30], "patch": 2}, {"box": [95, 95, 30], "patch": 3}]
    conf, box = bh.best_holding(cands, truth(), out, exit_t=0.5)
    assert box == (90, 80, 30) and abs(conf - 0.6) < 1e-6
    assert bh.best_holding(cands[:1], truth(), out, 0.5) is None
    assert bh.confidence(out[3], 0.5) == -1.0


def test_border_cut_and_the_shift_inside():
    assert bh.cut_by_border(truth(x=5.0), 640, 480) and bh.cut_by_border(truth(y=475.0), 640, 480)
    assert not bh.cut_by_border(truth(x=10.0, y=10.0), 640, 480)
    assert bh.crosses_border((-4, 10, 30), 640, 480) and bh.crosses_border((620, 460, 30), 640, 480)
    assert not bh.crosses_border((0, 0, 30), 640, 480)
    assert not bh.crosses_border((-10, -10, 500), 640, 480)   # larger than the image: no shift possible
    assert bh.shifted_inside((-4, 460, 30), 640, 480) == (0, 450, 30)
    assert bh.shifted_inside((5, 6, 30), 640, 480) == (5, 6, 30)


def test_summary_groups_add_up():
    def ball(v, r, border, acc):
        return {"visible": v, "radius": r, "border": border,
                "accepted": dict(zip(bh.BOXES, acc))}
    balls = [ball(0.3, 25, True, (False, True, True)), ball(0.6, 22, False, (False, False, True)),
             ball(1.0, 4, False, (True, True, False)), ball(0.9, 10, True, (True, True, True))]
    s = bh.summarise(balls)
    assert s["all"] == {"balls": 4, "candidate": 2, "true_centre": 3, "true_centre_true_side": 3}
    assert sum(g["balls"] for g in s["by_visibility_pct"].values()) == 4
    assert sum(g["balls"] for g in s["by_radius_px"].values()) == 4
    assert s["by_radius_px"]["20+"] == {"balls": 2, "candidate": 0, "true_centre": 1, "true_centre_true_side": 2}
    assert s["partial_r20_by_border"]["cut_by_border"]["balls"] == 1
    assert s["partial_r20_by_border"]["hidden"]["true_centre_true_side"] == 1
    assert "| all | 4 | 2 | 3 | 3 |" in bh.table({**s})
