"""Keras builders for the paper's ball CNN and its Early Exit.

Architecture (paper, table "CNN"): every SeparableConv2D/Conv2D has no bias and is
followed by BatchNormalization and LeakyReLU, padding='same':

    input 32x32x3 (uint8 RGB scaled by 1/255 inside the model)
    SeparableConv2D(8, 3x3, s2, dm1)*  -> Conv2D(4, 1x1)
    SeparableConv2D(16, 3x3, s2, dm2)  -> Conv2D(8, 1x1)
    SeparableConv2D(20, 3x3, s2, dm4)  -> Conv2D(12, 1x1)
    SeparableConv2D(32, 3x3, s2, dm8)  -> Conv2D(16, 1x1)
    Flatten(64) -> Dense(3) -> [sigmoid(logit0), x, y]          6,686 parameters

Early exit (table "EarlyExit") after the first block (*, 16x16x8):
    MaxPooling2D(2x2, s2) -> Flatten(512) -> Dense(1, sigmoid)  513 parameters

A capacity experiment (not the shipped default, and not what the C++ engine runs): `stage2_width`
multiplies the filters of every block after the exit (conv1 .. conv4), so the first block, the exit and
stage 1's cost stay the paper's; `widen_stage2` embeds a trained CNN in the wider one so that both
compute the same function before fine-tuning.
"""
from __future__ import annotations

import keras
import numpy as np
from keras import layers

LEAKY_ALPHA = 0.1
INPUT_SCALE = 1.0 / 255.0
BN_EPSILON = 1e-3  # Keras default

# (name, kind, filters, depth_multiplier) in network order
BLOCKS = [
    ("sep1", "sep", 8, 1),
    ("conv1", "conv", 4, None),
    ("sep2", "sep", 16, 2),
    ("conv2", "conv", 8, None),
    ("sep3", "sep", 20, 4),
    ("conv3", "conv", 12, None),
    ("sep4", "sep", 32, 8),
    ("conv4", "conv", 16, None),
]
FEATURE_LAYER = "sep1_act"  # the early exit is attached after this layer
CNN_PARAMS = 6686
EXIT_PARAMS = 513


@keras.saving.register_keras_serializable(package="eeball")
class BallHead(keras.layers.Layer):
    """[logit, x, y] -> [sigmoid(logit), x, y]; x, y are linear patch pixel coordinates."""

    def call(self, inputs):
        conf = keras.ops.sigmoid(inputs[:, 0:1])
        return keras.ops.concatenate([conf, inputs[:, 1:3]], axis=-1)

    def compute_output_shape(self, input_shape):
        return input_shape


def _block(x, name, kind, filters, dm, alpha):
    if kind == "sep":
        x = layers.SeparableConv2D(filters, 3, strides=2, padding="same", depth_multiplier=dm,
                                   use_bias=False, name=name)(x)
    else:
        x = layers.Conv2D(filters, 1, padding="same", use_bias=False, name=name)(x)
    x = layers.BatchNormalization(epsilon=BN_EPSILON, name=name + "_bn")(x)
    return layers.LeakyReLU(negative_slope=alpha, name=name + "_act")(x)


def build_cnn(alpha: float = LEAKY_ALPHA, stage2_width: int = 1) -> keras.Model:
    """The paper's CNN: uint8-valued RGB patch (float tensor 0..255) -> [confidence, x, y].
    stage2_width > 1: the capacity experiment's variant (module docstring)."""
    if stage2_width < 1:
        raise ValueError(f"stage2_width must be >= 1, got {stage2_width}")
    inp = keras.Input((32, 32, 3), name="patch")
    x = layers.Rescaling(INPUT_SCALE, name="scale")(inp)
    for i, (name, kind, filters, dm) in enumerate(BLOCKS):
        x = _block(x, name, kind, filters * (stage2_width if i > 0 else 1), dm, alpha)
    x = layers.Flatten(name="flatten")(x)
    x = layers.Dense(3, name="dense")(x)
    out = BallHead(name="head")(x)
    return keras.Model(inp, out, name="ball_cnn")


def stage2_width_of(cnn: keras.Model) -> int:
    """The stage2_width a CNN of this family was built with (1 = the paper's)."""
    return cnn.get_layer("conv1").filters // BLOCKS[1][2]


def _embed(new: np.ndarray, old: np.ndarray, in_axis: int | None, n_in_old: int) -> np.ndarray:
    """new with old in its leading corner and zeros where old output units would read new inputs."""
    out = np.array(new, copy=True)
    if in_axis is not None:  # old units must not see the new inputs
        idx = [slice(None)] * out.ndim
        idx[in_axis] = slice(n_in_old, None)
        idx[-1] = slice(0, old.shape[-1])
        out[tuple(idx)] = 0.0
    out[tuple(slice(0, n) for n in old.shape)] = old
    return out


def widen_stage2(cnn: keras.Model, width: int, seed: int = 0) -> keras.Model:
    """A CNN of stage2_width `width` computing the same function as `cnn` (stage2_width 1): the trained
    units keep their weights, the new units start from a fresh initialisation, and every weight from a new
    unit into a trained one (and into the head) is zero, so the new units only change the output once
    training moves those weights. BatchNorm of new units: gamma 1, beta 0, mean 0, variance 1."""
    if stage2_width_of(cnn) != 1:
        raise ValueError("widen_stage2 widens the paper's CNN (stage2_width 1)")
    keras.utils.set_random_seed(seed)
    wide = build_cnn(stage2_width=width)
    for layer in cnn.layers:
        w_old = layer.get_weights()
        if not w_old:
            continue
        target = wide.get_layer(layer.name)
        w_new = target.get_weights()
        if isinstance(layer, layers.SeparableConv2D):
            cin = w_old[0].shape[2]
            dm = w_old[0].shape[3]
            # depthwise (3,3,C,dm): channel c of the input feeds outputs c*dm .. c*dm+dm-1, so the trained
            # inputs' outputs come first; pointwise (1,1,C*dm,F)
            w_new = [_embed(w_new[0], w_old[0], None, 0), _embed(w_new[1], w_old[1], 2, cin * dm)]
        elif isinstance(layer, layers.Conv2D):
            w_new = [_embed(w_new[0], w_old[0], 2, w_old[0].shape[2])]
        elif isinstance(layer, layers.BatchNormalization):
            n = w_old[0].shape[0]
            w_new = [np.concatenate([o, nw[n:]]) for o, nw in zip(w_old, w_new)]
        elif isinstance(layer, layers.Dense):
            # Flatten of (2,2,C): row (cell, c) of the kernel; the new channels' rows are zero
            c_old, c_new = cnn.get_layer("conv4").filters, wide.get_layer("conv4").filters
            k = np.zeros((4, c_new, w_old[0].shape[1]), w_old[0].dtype)
            k[:, :c_old] = w_old[0].reshape(4, c_old, -1)
            w_new = [k.reshape(4 * c_new, -1), w_old[1]]
        else:
            raise ValueError(f"widen_stage2: unexpected layer with weights {layer.name}")
        target.set_weights(w_new)
    return wide


def build_ee_cnn(base: keras.Model) -> keras.Model:
    """EE-CNN: the (trained) base frozen, plus the early-exit head on FEATURE_LAYER.

    Outputs [exit_confidence, cnn_output]. Only the exit's Dense layer is trainable.
    """
    base.trainable = False
    feat = base.get_layer(FEATURE_LAYER).output
    x = layers.MaxPooling2D(2, strides=2, name="exit_pool")(feat)
    x = layers.Flatten(name="exit_flatten")(x)
    exit_conf = layers.Dense(1, activation="sigmoid", name="exit_dense")(x)
    return keras.Model(base.input, [exit_conf, base.output], name="ball_ee_cnn")


def stage2_layer_names() -> list[str]:
    names = []
    for name, _, _, _ in BLOCKS[1:]:
        names += [name, name + "_bn", name + "_act"]
    return names + ["flatten", "dense", "head"]


def split_stages(ee_model: keras.Model) -> tuple[keras.Model, keras.Model]:
    """Split the EE-CNN at the exit.

    stage1: patch -> [features 16x16x8, exit confidence]
    stage2: features 16x16x8 -> [confidence, x, y]   (shares the layers/weights)
    """
    feat = ee_model.get_layer(FEATURE_LAYER).output
    exit_conf = ee_model.get_layer("exit_dense").output
    stage1 = keras.Model(ee_model.input, [feat, exit_conf], name="ball_stage1")
    inp = keras.Input((16, 16, 8), name="features")
    x = inp
    for name in stage2_layer_names():
        x = ee_model.get_layer(name)(x)
    stage2 = keras.Model(inp, x, name="ball_stage2")
    return stage1, stage2


def layer_sequence(model: keras.Model) -> list[tuple[str, str]]:
    """(class name, layer name) of every layer after the input, for tests/docs."""
    return [(l.__class__.__name__, l.name) for l in model.layers if not isinstance(l, keras.layers.InputLayer)]
