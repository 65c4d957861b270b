"""YUYV (YUV 4:2:2) packing and unpacking as the NAO camera delivers it: full-range
BT.601 YCbCr as in JPEG/JFIF, U = Cb and V = Cr (OpenCV's ``COLOR_RGB2YCrCb``, whose
channel order is Y, Cr, Cb), the project-wide convention (README, messages/image_t.lcm,
modules/infrastructure/ImageConversion):

  Y = 0.299 R + 0.587 G + 0.114 B,  U = 128 + 0.564 (B - Y),  V = 128 + 0.713 (R - Y)
  R = Y + 1.402 (V - 128),  G = Y - 0.344 (U - 128) - 0.714 (V - 128),  B = Y + 1.772 (U - 128)

all in 0..255. The chroma of each horizontal pixel pair is the rounded mean of the
pair; decoding repeats it for both pixels. Not used: OpenCV's ``COLOR_RGB2YUV``
(analogue-YUV scaling 0.492 / 0.877) and ``COLOR_YUV2RGB_YUYV`` (limited range 16..235).
"""
from __future__ import annotations

import cv2
import numpy as np

ENCODE = cv2.COLOR_RGB2YCrCb   # channels Y, Cr (= V), Cb (= U)
DECODE = cv2.COLOR_YCrCb2RGB


def rgb_to_yuv422(rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """uint8 RGB (H, W, 3), W even -> (Y (H, W), U (H, W/2), V (H, W/2)), uint8; the chroma
    of each horizontal pixel pair is (a + b + 1) >> 1."""
    yuv = cv2.cvtColor(rgb, ENCODE)
    h, w = yuv.shape[:2]
    q = yuv.reshape(h, w // 2, 6)
    a, b = q[:, :, [2, 1]], q[:, :, [5, 4]]   # (U, V) = (Cb, Cr) of each pixel of the pair
    uv = (a | b) - ((a ^ b) >> 1)          # = (a + b + 1) >> 1 without overflow, as the C++
    return yuv[:, :, 0], uv[:, :, 0], uv[:, :, 1]


def pack_yuyv(y: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    h, w = y.shape
    out = np.empty((h, w // 2, 4), np.uint8)
    out[:, :, 0] = y[:, 0::2]
    out[:, :, 1] = u
    out[:, :, 2] = y[:, 1::2]
    out[:, :, 3] = v
    return out.reshape(h, w * 2)


def rgb_to_yuyv(rgb: np.ndarray) -> np.ndarray:
    """uint8 RGB (H, W, 3) -> YUYV bytes as (H, 2W) uint8 (Y0 U Y1 V per pixel pair)."""
    return pack_yuyv(*rgb_to_yuv422(rgb))


def yuyv_to_rgb(yuyv: np.ndarray, width: int | None = None, height: int | None = None) -> np.ndarray:
    """YUYV (H, 2W) uint8 (or flat bytes with width/height) -> uint8 RGB (H, W, 3)."""
    a = np.frombuffer(yuyv, np.uint8) if isinstance(yuyv, (bytes, bytearray)) else np.asarray(yuyv)
    if a.ndim == 1:
        a = a.reshape(height, width * 2)
    h, w2 = a.shape
    q = a.reshape(h, w2 // 4, 4)
    y = q[:, :, 0::2].reshape(h, w2 // 2)
    uv = cv2.resize(np.ascontiguousarray(q[:, :, 1::2]), (w2 // 2, h), interpolation=cv2.INTER_NEAREST)
    return cv2.cvtColor(cv2.merge([np.ascontiguousarray(y), uv[:, :, 1], uv[:, :, 0]]), DECODE)  # Y, Cr, Cb


def planes_to_rgb(y: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Y (H, W), U and V (H, W/2) -> uint8 RGB, each pair's chroma repeated; the same as
    yuyv_to_rgb(pack_yuyv(y, u, v))."""
    h, w = y.shape
    full = np.empty((h, w // 2, 2, 3), np.uint8)
    full[:, :, :, 0] = y.reshape(h, w // 2, 2)
    full[:, :, :, 1] = v[:, :, None]   # Cr
    full[:, :, :, 2] = u[:, :, None]   # Cb
    return cv2.cvtColor(full.reshape(h, w, 3), DECODE)
