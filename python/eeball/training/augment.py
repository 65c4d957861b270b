"""Augmentation that grows with training (docs/training.md, "Augmentation").

Batched TensorFlow ops, usable inside tf.data. Images are float32 [B, 32, 32, 3] in 0..255,
targets the [B, 5] rows of loss.py (label, cx, cy, visibility, concealed); every geometric
transform moves (cx, cy) with the image.

Schedule (strength(epoch) -> AugmentParams):
  phase 1 (from epoch 0, ramping to full strength over `ramp` epochs): affine (scale, translation,
          rotation, shear) about the patch centre, left-right flip;
  phase 2 (from epoch `photometric_from`, ramping likewise): brightness, contrast, colour
          (per-channel gain, saturation), motion blur, JPEG artefacts.
A positive whose centre would leave the patch keeps its original geometry (its label must not
change).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, asdict

import numpy as np
import tensorflow as tf

C = 16.0  # patch centre in patch pixel coordinates (pixel centres at i + 0.5)


@dataclass
class AugmentParams:
    p_affine: float = 0.0
    scale: float = 0.0          # scale factor in [1 - scale, 1 + scale]
    translate: float = 0.0      # px
    rotate_deg: float = 0.0
    shear: float = 0.0
    flip: float = 0.0           # probability of a left-right flip
    p_photo: float = 0.0
    brightness: float = 0.0     # additive, in 0..255 units
    contrast: float = 0.0       # factor in [1 - c, 1 + c]
    colour: float = 0.0         # per-channel gain in [1 - c, 1 + c]
    saturation: float = 0.0     # factor in [1 - s, 1 + s]
    p_blur: float = 0.0
    blur_px: float = 0.0        # max motion-blur length
    p_jpeg: float = 0.0
    jpeg_min_quality: int = 95

    def as_dict(self):
        return asdict(self)


def schedule(epoch: int, ramp: int = 4, photometric_from: int = 3) -> AugmentParams:
    """Augmentation of an epoch: affine from the start, photometric added later, both ramping."""
    a = min(1.0, (epoch + 1) / ramp)
    p = AugmentParams(p_affine=0.8 * a, scale=0.15 * a, translate=2.5 * a, rotate_deg=25.0 * a, shear=0.1 * a,
                      flip=0.5)
    if epoch >= photometric_from:
        b = min(1.0, (epoch - photometric_from + 1) / ramp)
        p.p_photo, p.brightness, p.contrast = 0.8 * b, 30.0 * b, 0.3 * b
        p.colour, p.saturation = 0.12 * b, 0.3 * b
        p.p_blur, p.blur_px = 0.25 * b, 4.0 * b
        p.p_jpeg, p.jpeg_min_quality = 0.25 * b, int(round(95 - 65 * b))
    return p


def affine_matrices(scale, rot, shear, tx, ty, flip):
    """Forward maps out = A (in - C) + C + t (patch pixel coordinates), per sample.
    Returns A [B, 2, 2], t [B, 2]. flip mirrors x before the rest."""
    cos, sin = tf.cos(rot), tf.sin(rot)
    f = 1.0 - 2.0 * flip  # -1 when flipped
    # A = S * R * Sh * F with Sh = [[1, shear], [0, 1]], F = diag(f, 1)
    a00 = scale * (cos * f)
    a01 = scale * (cos * shear - sin)
    a10 = scale * (sin * f)
    a11 = scale * (sin * shear + cos)
    A = tf.stack([tf.stack([a00, a01], -1), tf.stack([a10, a11], -1)], -2)
    return A, tf.stack([tx, ty], -1)


def apply_affine(images, targets, A, t):
    """Warp images by out = A (in - C) + C + t and move the centre labels the same way."""
    b = tf.shape(images)[0]
    det = A[:, 0, 0] * A[:, 1, 1] - A[:, 0, 1] * A[:, 1, 0]
    i00, i01 = A[:, 1, 1] / det, -A[:, 0, 1] / det
    i10, i11 = -A[:, 1, 0] / det, A[:, 0, 0] / det
    # output pixel index (u, v) has coordinate (u + .5, v + .5); input index = coord - .5
    ox, oy = 0.5 - C - t[:, 0], 0.5 - C - t[:, 1]
    a0, a1 = i00, i01
    a2 = i00 * ox + i01 * oy + C - 0.5
    b0, b1 = i10, i11
    b2 = i10 * ox + i11 * oy + C - 0.5
    z = tf.zeros([b])
    transforms = tf.stack([a0, a1, a2, b0, b1, b2, z, z], 1)
    out = tf.raw_ops.ImageProjectiveTransformV3(images=images, transforms=transforms,
                                                output_shape=tf.constant([32, 32]), fill_value=0.0,
                                                interpolation="BILINEAR", fill_mode="NEAREST")
    cx, cy = targets[:, 1] - C, targets[:, 2] - C
    nx = A[:, 0, 0] * cx + A[:, 0, 1] * cy + C + t[:, 0]
    ny = A[:, 1, 0] * cx + A[:, 1, 1] * cy + C + t[:, 1]
    new_t = tf.concat([targets[:, :1], nx[:, None], ny[:, None], targets[:, 3:]], 1)
    return out, new_t


def _u(shape, lo, hi, seed):
    return tf.random.stateless_uniform(shape, seed, lo, hi)


def geometric(images, targets, p: AugmentParams, seed):
    b = tf.shape(images)[0]
    s = tf.random.experimental.stateless_split(seed, 7)
    on = tf.cast(_u([b], 0, 1, s[0]) < p.p_affine, tf.float32)
    scale = 1.0 + on * _u([b], -p.scale, p.scale + 1e-9, s[1])
    rot = on * _u([b], -1.0, 1.0, s[2]) * (p.rotate_deg * math.pi / 180)
    shear = on * _u([b], -p.shear, p.shear + 1e-9, s[3])
    txy = on[:, None] * _u([b, 2], -p.translate, p.translate + 1e-9, s[4])
    flip = tf.cast(_u([b], 0, 1, s[5]) < p.flip, tf.float32)
    A, t = affine_matrices(scale, rot, shear, txy[:, 0], txy[:, 1], flip)
    out, new_t = apply_affine(images, targets, A, t)
    pos = targets[:, 0] > 0.5
    inside = (new_t[:, 1] >= 0) & (new_t[:, 1] < 32) & (new_t[:, 2] >= 0) & (new_t[:, 2] < 32)
    keep = pos & ~inside  # a positive would lose its ball: leave it as it was
    out = tf.where(keep[:, None, None, None], images, out)
    new_t = tf.where(keep[:, None], targets, new_t)
    return out, new_t


def blur_kernels(max_len: float) -> np.ndarray:
    """Bank of line kernels [7, 7, 1, K]: 4 directions x lengths 3, 5 and 7 px (clipped to max_len)."""
    ks = []
    for length in (3, 5, 7):
        length = min(length, max(2.0, max_len))
        for a in (0.0, math.pi / 4, math.pi / 2, 3 * math.pi / 4):
            k = np.zeros((7, 7), np.float64)
            for f in np.linspace(-0.5, 0.5, 15):
                x, y = 3 + f * (length - 1) * math.cos(a), 3 + f * (length - 1) * math.sin(a)
                x0, y0 = int(math.floor(x)), int(math.floor(y))
                fx, fy = x - x0, y - y0
                for dx, dy, w in ((0, 0, (1 - fx) * (1 - fy)), (1, 0, fx * (1 - fy)), (0, 1, (1 - fx) * fy),
                                  (1, 1, fx * fy)):
                    if 0 <= x0 + dx < 7 and 0 <= y0 + dy < 7:
                        k[y0 + dy, x0 + dx] += w
            ks.append(k / k.sum())
    return np.stack(ks, -1)[:, :, None, :].astype(np.float32)


def motion_blur(images, which, max_len: float = 7.0):
    """Motion blur with kernel `which` (int [B], index into blur_kernels) per sample."""
    bank = tf.constant(np.transpose(blur_kernels(max_len)[:, :, 0, :], [2, 0, 1]))  # [K, 7, 7]
    b = tf.shape(images)[0]
    kern = tf.gather(bank, which)                                                   # [B, 7, 7]
    kern = tf.repeat(tf.transpose(kern, [1, 2, 0]), 3, axis=2)[:, :, :, None]      # [7, 7, B*3, 1]
    x = tf.reshape(tf.transpose(images, [1, 2, 0, 3]), [1, 32, 32, -1])            # [1, 32, 32, B*3]
    x = tf.pad(x, [[0, 0], [3, 3], [3, 3], [0, 0]], mode="SYMMETRIC")
    y = tf.nn.depthwise_conv2d(x, kern, [1, 1, 1, 1], "VALID")                      # [1, 32, 32, B*3]
    return tf.transpose(tf.reshape(y, [32, 32, b, 3]), [2, 0, 1, 3])


def photometric(images, p: AugmentParams, seed):
    b = tf.shape(images)[0]
    s = tf.random.experimental.stateless_split(seed, 10)
    on = tf.cast(_u([b, 1, 1, 1], 0, 1, s[0]) < p.p_photo, tf.float32)
    x = images
    mean = tf.reduce_mean(x, axis=[1, 2, 3], keepdims=True)
    contrast = 1.0 + on * _u([b, 1, 1, 1], -p.contrast, p.contrast + 1e-9, s[1])
    x = (x - mean) * contrast + mean
    gray = tf.reduce_mean(x, axis=3, keepdims=True)
    sat = 1.0 + on * _u([b, 1, 1, 1], -p.saturation, p.saturation + 1e-9, s[2])
    x = (x - gray) * sat + gray
    gain = 1.0 + on * _u([b, 1, 1, 3], -p.colour, p.colour + 1e-9, s[3])
    x = x * gain + on * _u([b, 1, 1, 1], -p.brightness, p.brightness + 1e-9, s[4])
    x = tf.clip_by_value(x, 0.0, 255.0)
    if p.p_blur > 0 and p.blur_px > 0:
        blur_on = _u([b], 0, 1, s[5]) < p.p_blur
        which = tf.random.stateless_uniform([b], s[6], 0, 12, dtype=tf.int32)
        x = tf.where(blur_on[:, None, None, None], motion_blur(x, which, p.blur_px), x)
    if p.p_jpeg > 0:
        jpeg_on = _u([b], 0, 1, s[8]) < p.p_jpeg
        q = tf.cast(_u([b], float(p.jpeg_min_quality), 96.0, s[9]), tf.int32)

        def one(args):
            img, qq, do = args
            return tf.cond(do, lambda: tf.image.adjust_jpeg_quality(img / 255.0, qq) * 255.0, lambda: img)
        x = tf.map_fn(one, (x, q, jpeg_on), fn_output_signature=tf.float32)
    return x


def augment(images, targets, p: AugmentParams, seed):
    """images float32 [B, 32, 32, 3] 0..255, targets [B, 5], seed: int32 [2] tensor."""
    s = tf.random.experimental.stateless_split(seed, 2)
    if p.p_affine > 0 or p.flip > 0:
        images, targets = geometric(images, targets, p, s[0])
    if p.p_photo > 0:
        images = photometric(images, p, s[1])
    return images, targets


def numpy_augment(images: np.ndarray, targets: np.ndarray, p: AugmentParams, seed: int = 0):
    x, t = augment(tf.constant(images, tf.float32), tf.constant(targets, tf.float32), p,
                   tf.constant([seed, 0], tf.int32))
    return x.numpy(), t.numpy()
