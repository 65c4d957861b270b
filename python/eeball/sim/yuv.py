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


# ----------------------------------------------------------------------------- NV12 (4:2:0)
# The Booster K1's camera layout: the Y plane (H, W), then one plane of interleaved U, V pairs at
# half width and half height (H/2, W/2, 2); image_t's FORMAT_NV12 with row_stride W is these H * 3/2
# rows of W bytes. The chroma of each 2 x 2 block is the rounded-up mean of the two rows' 4:2:2
# pair chroma, as the C++ (image/Nv12Conversion): an NV12 frame shares its YUYV frame's Y plane.

def _mean_up(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return (a | b) - ((a ^ b) >> 1)          # (a + b + 1) >> 1 without overflow


def yuv422_to_nv12(y: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Y (H, W), U and V (H, W/2) of a 4:2:2 frame, H and W even -> NV12 bytes as (H * 3/2, W) uint8."""
    h, w = y.shape
    if h % 2 or w % 2:
        raise ValueError(f"NV12 needs an even width and height, got {w}x{h}")
    out = np.empty((h * 3 // 2, w), np.uint8)
    out[:h] = y
    uv = out[h:].reshape(h // 2, w // 2, 2)
    uv[:, :, 0] = _mean_up(u[0::2], u[1::2])
    uv[:, :, 1] = _mean_up(v[0::2], v[1::2])
    return out


def unpack_yuyv(yuyv: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """YUYV (H, 2W) uint8 -> (Y (H, W), U (H, W/2), V (H, W/2)), the inverse of pack_yuyv."""
    a = np.asarray(yuyv)
    h, w2 = a.shape
    q = a.reshape(h, w2 // 4, 4)
    return np.ascontiguousarray(q[:, :, 0::2].reshape(h, w2 // 2)), q[:, :, 1], q[:, :, 3]


def yuyv_to_nv12(yuyv: np.ndarray) -> np.ndarray:
    """YUYV (H, 2W) -> NV12 (H * 3/2, W): the same Y plane, each block's chroma the mean of its rows' pairs."""
    return yuv422_to_nv12(*unpack_yuyv(yuyv))


def rgb_to_nv12(rgb: np.ndarray) -> np.ndarray:
    """uint8 RGB (H, W, 3), H and W even -> NV12 bytes as (H * 3/2, W) uint8."""
    return yuv422_to_nv12(*rgb_to_yuv422(rgb))


def nv12_planes(nv12: np.ndarray, width: int | None = None, height: int | None = None):
    """NV12 (H * 3/2, W) uint8 (or flat bytes with width/height) -> (Y (H, W), UV (H/2, W/2, 2)) views."""
    a = np.frombuffer(nv12, np.uint8) if isinstance(nv12, (bytes, bytearray)) else np.asarray(nv12)
    if a.ndim == 1:
        a = a.reshape(height * 3 // 2, width)
    h = a.shape[0] * 2 // 3
    if a.shape[0] != h * 3 // 2 or h % 2 or a.shape[1] % 2:
        raise ValueError(f"not an NV12 buffer of even size: {a.shape}")
    return a[:h], a[h:].reshape(h // 2, a.shape[1] // 2, 2)


def nv12_to_yuyv(nv12: np.ndarray, width: int | None = None, height: int | None = None) -> np.ndarray:
    """NV12 -> YUYV (H, 2W), each block's chroma on both of its rows (the same value at every pixel)."""
    y, uv = nv12_planes(nv12, width, height)
    full = np.repeat(uv, 2, axis=0)
    return pack_yuyv(y, full[:, :, 0], full[:, :, 1])


def nv12_to_rgb(nv12: np.ndarray, width: int | None = None, height: int | None = None) -> np.ndarray:
    """NV12 -> uint8 RGB (H, W, 3), full range, each block's chroma repeated (not OpenCV's
    limited-range COLOR_YUV2RGB_NV12)."""
    return yuyv_to_rgb(nv12_to_yuyv(nv12, width, height))
