"""eeball.training.loss: every term of the composite loss against hand-computed values."""
import math

import numpy as np
import pytest

tf = pytest.importorskip("tensorflow")
from eeball.training import loss as L


def t(x):
    return tf.constant(np.asarray(x, np.float32))


def test_focal_loss_matches_hand_computed_values():
    # gamma = 2, alpha = 0.5: FL = -alpha_t (1 - p_t)^2 log p_t
    got = L.focal(t([1, 0, 1, 0]), t([0.8, 0.8, 0.1, 0.1])).numpy()
    want = [0.5 * 0.2 ** 2 * -math.log(0.8), 0.5 * 0.8 ** 2 * -math.log(0.2),
            0.5 * 0.9 ** 2 * -math.log(0.1), 0.5 * 0.1 ** 2 * -math.log(0.9)]
    assert got == pytest.approx(want, rel=1e-5)
    assert got[0] == pytest.approx(0.00446287, rel=1e-5)
    assert got[1] == pytest.approx(0.51502, rel=1e-4)


def test_focal_loss_with_gamma_0_is_weighted_cross_entropy():
    y, p = t([1, 0]), t([0.3, 0.6])
    got = L.focal(y, p, gamma=0.0, alpha=0.25).numpy()
    assert got == pytest.approx([0.25 * -math.log(0.3), 0.75 * -math.log(0.4)], rel=1e-5)


def test_focal_loss_is_finite_at_saturated_predictions():
    got = L.focal(t([1, 0]), t([0.0, 1.0])).numpy()
    assert np.all(np.isfinite(got)) and np.all(got > 5)


def test_sample_weights_favour_clear_fully_visible_balls():
    # w = 1 + y * 3 * v * (1 - 0.5 c)
    got = L.sample_weights(t([1, 1, 1, 1, 0]), t([1.0, 1.0, 0.5, 0.25, 0.0]), t([0, 1, 1, 0, 0])).numpy()
    assert got == pytest.approx([4.0, 2.5, 1.75, 1.75, 1.0])
    assert got[0] == got.max()


def test_cell_weights_per_confusion_cell_and_no_gradient():
    y = t([1, 1, 0, 0])
    p = tf.Variable(np.array([0.9, 0.2, 0.7, 0.1], np.float32))
    with tf.GradientTape() as tape:
        w = L.cell_weights(y, p, **L.CNN_CELLS)
        s = tf.reduce_sum(w * p)
    assert w.numpy() == pytest.approx([1, 1, 1000, 1])  # TP, FN, FP, TN
    assert tape.gradient(s, p).numpy() == pytest.approx(w.numpy())  # only through p, not through w
    assert L.cell_weights(y, p, **L.EXIT_CELLS).numpy() == pytest.approx([1, 100, 1, 1])


def test_position_loss_is_manhattan_on_positives_only():
    y_true = t([[1, 10, 10, 1, 0], [1, 20, 5, 1, 0], [0, 16, 16, 0, 0]])
    xy = t([[11, 12], [19.5, 5.5], [100, -100]])
    # (|1| + |2| + |0.5| + |0.5|) / 2 positives; the negative's 168 px are ignored
    assert float(L.position_loss(y_true, xy)) == pytest.approx(2.0)
    assert float(L.position_loss(t([[0, 1, 1, 0, 0]]), t([[9, 9]]))) == 0.0


def test_cnn_loss_combines_the_terms_with_wc_1_and_wp_05():
    y_true = t([[1, 16, 16, 1.0, 0], [0, 16, 16, 0, 0], [0, 16, 16, 0, 0]])
    y_pred = t([[0.8, 17, 15, 0], [0.6, 0, 0, 0], [0.1, 0, 0, 0]])[:, :3]
    fl = [0.5 * 0.2 ** 2 * -math.log(0.8), 0.5 * 0.6 ** 2 * -math.log(0.4), 0.5 * 0.1 ** 2 * -math.log(0.9)]
    w = [4.0 * 1, 1.0 * 1000, 1.0 * 1]  # visible TP, FP, TN
    conf = sum(a * b for a, b in zip(w, fl)) / 3
    pos = (1 + 1) / 1
    assert float(L.make_cnn_loss()(y_true, y_pred)) == pytest.approx(1.0 * conf + 0.5 * pos, rel=1e-5)


def test_false_positive_gradient_is_1000_times_that_of_an_unweighted_negative():
    y_true = t([[0, 16, 16, 0, 0]])
    p = tf.Variable([[0.6, 16.0, 16.0]])
    with tf.GradientTape() as tape:
        a = L.make_cnn_loss()(y_true, p)
    g_fp = tape.gradient(a, p).numpy()[0, 0]
    with tf.GradientTape() as tape:
        b = L.make_cnn_loss(cells=dict(w_tp=1, w_fn=1, w_fp=1, w_tn=1))(y_true, p)
    g_plain = tape.gradient(b, p).numpy()[0, 0]
    assert g_fp == pytest.approx(1000 * g_plain, rel=1e-5)
    assert float(a) == pytest.approx(1000 * 0.5 * 0.6 ** 2 * -math.log(0.4), rel=1e-5)


def test_exit_loss_weights_missed_balls_by_100():
    y_true = t([[1, 16, 16, 1.0, 0], [0, 16, 16, 0, 0]])
    e = t([[0.3], [0.7]])
    fn = 100 * 4.0 * 0.5 * 0.7 ** 2 * -math.log(0.3)   # missed visible ball
    fp = 1 * 1.0 * 0.5 * 0.7 ** 2 * -math.log(0.3)     # a kept background patch costs little
    assert float(L.make_exit_loss()(y_true, e)) == pytest.approx((fn + fp) / 2, rel=1e-5)


def test_exit_loss_on_cnn_decisions_treats_balls_the_cnn_rejects_as_background():
    # [ball the CNN accepts, ball the CNN rejects, background the CNN accepts]; CNN accept threshold 0.6
    y_true = t([[1, 16, 16, 1.0, 0], [1, 16, 16, 1.0, 0], [0, 16, 16, 0, 0]])
    pred = t([[0.3, 0.9], [0.3, 0.2], [0.3, 0.9]])   # [exit confidence, CNN confidence]
    kept_ball = 100 * 4.0 * 0.5 * 0.7 ** 2 * -math.log(0.3)   # the exit rejects a CNN true positive
    as_background = 1 * 1.0 * 0.5 * 0.3 ** 2 * -math.log(0.7)  # exiting a ball the CNN misses is right
    got = float(L.make_exit_loss(cnn_accept=0.6)(y_true, pred))
    assert got == pytest.approx((kept_ball + 2 * as_background) / 3, rel=1e-5)
    # the CNN-decision targets keep the other label columns and carry no gradient into the CNN output
    with tf.GradientTape() as tape:
        tape.watch(pred)
        targets = L.cnn_decision_targets(y_true, pred[:, 1], 0.6)
    np.testing.assert_array_equal(targets.numpy()[:, 0], [1, 0, 0])
    np.testing.assert_array_equal(targets.numpy()[:, 1:], y_true.numpy()[:, 1:])
    assert tape.gradient(targets, pred) is None
