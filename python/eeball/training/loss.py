"""The paper's composite loss with dynamic weighting (docs/training.md, "Loss").

Label tensor y_true, one row per patch (float32, shape [N, 5]):
    [label (1 ball / 0 no ball), cx, cy (ball centre in patch px, 0..32), visibility (0, .25 .. 1),
     concealed (0/1)]
Prediction y_pred of the CNN: [N, 3] = [confidence (sigmoid), x, y]; of the exit: [N, 1].

Formulas (p = predicted confidence, clipped to [eps, 1 - eps], y = label):
    p_t    = p if y == 1 else 1 - p
    alpha_t= alpha if y == 1 else 1 - alpha
    FL     = -alpha_t * (1 - p_t)^gamma * log(p_t)                   (Lin et al., gamma=2, alpha=0.5)
    w_s    = 1 + beta * v * (1 - kappa * c)   for positives, 1 for negatives   (beta=3, kappa=0.5)
    yhat   = stop_gradient(p >= 0.5)
    w_cell = w_tp (y=1, yhat=1) | w_fn (y=1, yhat=0) | w_fp (y=0, yhat=1) | w_tn (y=0, yhat=0)
             CNN: w_fp = 1000, others 1.    Early exit: w_fn = 100, others 1.
    Early exit targets (eeball-train --exit-target cnn, the default): y = label AND (CNN conf >= accept).
    L_conf = sum(w_s * w_cell * FL) / N
    L_pos  = sum(y * (|x - cx| + |y - cy|)) / max(1, sum(y))           (Manhattan, patch px)
    L      = w_c * L_conf + w_p * L_pos                                 (w_c = 1.0, w_p = 0.5)
"""
from __future__ import annotations

import tensorflow as tf

EPS = 1e-7
GAMMA = 2.0
ALPHA = 0.5
BETA = 3.0      # visibility term of the per-sample weight
KAPPA = 0.5     # concealment discount of that term
W_C = 1.0
W_P = 0.5
CNN_CELLS = dict(w_tp=1.0, w_fn=1.0, w_fp=1000.0, w_tn=1.0)
EXIT_CELLS = dict(w_tp=1.0, w_fn=100.0, w_fp=1.0, w_tn=1.0)


def focal(y, p, gamma=GAMMA, alpha=ALPHA):
    """Per-sample focal loss; y, p shape [N]."""
    p = tf.clip_by_value(p, EPS, 1.0 - EPS)
    p_t = y * p + (1.0 - y) * (1.0 - p)
    a_t = y * alpha + (1.0 - y) * (1.0 - alpha)
    return -a_t * tf.pow(1.0 - p_t, gamma) * tf.math.log(p_t)


def sample_weights(y, visibility, concealed, beta=BETA, kappa=KAPPA):
    """Dataset-property weight: a clear, fully visible, unconcealed ball costs most when missed."""
    return 1.0 + y * beta * visibility * (1.0 - kappa * concealed)


def cell_weights(y, p, w_tp=1.0, w_fn=1.0, w_fp=1.0, w_tn=1.0, threshold=0.5):
    """Confusion-matrix-cell weight from the current (thresholded, no-gradient) prediction."""
    yhat = tf.stop_gradient(tf.cast(p >= threshold, p.dtype))
    return (y * yhat * w_tp + y * (1.0 - yhat) * w_fn
            + (1.0 - y) * yhat * w_fp + (1.0 - y) * (1.0 - yhat) * w_tn)


def confidence_loss(y_true, p, cells, gamma=GAMMA, alpha=ALPHA, beta=BETA, kappa=KAPPA):
    y = y_true[:, 0]
    w = sample_weights(y, y_true[:, 3], y_true[:, 4], beta, kappa) * cell_weights(y, p, **cells)
    return tf.reduce_mean(w * focal(y, p, gamma, alpha))


def position_loss(y_true, xy):
    y = y_true[:, 0]
    l1 = tf.abs(xy[:, 0] - y_true[:, 1]) + tf.abs(xy[:, 1] - y_true[:, 2])
    return tf.reduce_sum(y * l1) / tf.maximum(1.0, tf.reduce_sum(y))


def make_cnn_loss(w_c=W_C, w_p=W_P, cells=None, **kw):
    cells = dict(CNN_CELLS if cells is None else cells)

    def cnn_loss(y_true, y_pred):
        y_true = tf.cast(y_true, tf.float32)
        y_pred = tf.cast(y_pred, tf.float32)
        return (w_c * confidence_loss(y_true, y_pred[:, 0], cells, **kw)
                + w_p * position_loss(y_true, y_pred[:, 1:3]))
    return cnn_loss


def cnn_decision_targets(y_true, cnn_conf, accept):
    """Exit targets from the frozen CNN: a patch is positive only if it is a ball AND the CNN accepts it.
    The exit's cost is the CNN's true positives it rejects; a ball the CNN rejects anyway costs nothing
    when it exits, so it is trained as background instead of as the hardest positive."""
    keep = tf.stop_gradient(tf.cast(cnn_conf >= accept, tf.float32))
    return tf.concat([y_true[:, :1] * keep[:, None], y_true[:, 1:]], axis=1)


def make_exit_loss(cells=None, cnn_accept=None, **kw):
    """Exit loss on y_pred [N, 1] (targets: the labels) or, with cnn_accept, on y_pred [N, 2] =
    [exit confidence, CNN confidence] (targets: cnn_decision_targets)."""
    cells = dict(EXIT_CELLS if cells is None else cells)

    def exit_loss(y_true, y_pred):
        y_true = tf.cast(y_true, tf.float32)
        y_pred = tf.cast(y_pred, tf.float32)
        if cnn_accept is not None:
            y_true = cnn_decision_targets(y_true, y_pred[:, 1], cnn_accept)
        return confidence_loss(y_true, y_pred[:, 0], cells, **kw)
    return exit_loss
