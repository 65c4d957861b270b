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


def build_cnn(alpha: float = LEAKY_ALPHA) -> keras.Model:
    """The paper's CNN: uint8-valued RGB patch (float tensor 0..255) -> [confidence, x, y]."""
    inp = keras.Input((32, 32, 3), name="patch")
    x = layers.Rescaling(INPUT_SCALE, name="scale")(inp)
    for name, kind, filters, dm in BLOCKS:
        x = _block(x, name, kind, filters, dm, alpha)
    x = layers.Flatten(name="flatten")(x)
    x = layers.Dense(3, name="dense")(x)
    out = BallHead(name="head")(x)
    return keras.Model(inp, out, name="ball_cnn")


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
