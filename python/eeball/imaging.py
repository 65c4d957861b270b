"""Building spl.image_t messages from numpy images (test publishers, the demo)."""
from __future__ import annotations

import math

import numpy as np

from eeball.bus.lcmtypes import spl

# NAO V6 opening angles (docs/architecture.md, "NAO V6 facts")
HFOV_DEG, VFOV_DEG = 56.3, 43.7


def intrinsics(width: int, height: int):
    fx = (width / 2) / math.tan(math.radians(HFOV_DEG) / 2)
    fy = (height / 2) / math.tan(math.radians(VFOV_DEG) / 2)
    return fx, fy, width / 2, height / 2


def pitched_pose(pitch_deg: float = 20.0, height_m: float = 0.5, yaw_deg: float = 0.0):
    """Camera-to-robot rotation (row-major 9) and translation for a camera at
    height_m, looking pitch_deg below the horizon and yaw_deg to the left."""
    p, y = math.radians(pitch_deg), math.radians(yaw_deg)
    ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    r = rz @ ry
    return [float(v) for v in r.reshape(-1)], [0.0, 0.0, float(height_m)]


def rgb_to_yuyv(rgb: np.ndarray) -> np.ndarray:
    """HxWx3 uint8 RGB to packed YUYV (HxWx2): full-range BT.601 YCbCr as in JPEG (U = Cb,
    V = Cr), like the NAO camera; the simulator's packer (eeball.sim.yuv) does the work."""
    from eeball.sim import yuv  # noqa: PLC0415  (the simulator is only loaded when wanted)
    h, w = rgb.shape[:2]
    return yuv.rgb_to_yuyv(np.ascontiguousarray(rgb)).reshape(h, w, 2)


def image_msg(yuyv: np.ndarray, *, frame_id: int, camera: int = 0, utime: int = 0,
              pose=None, fx=None, fy=None, cx=None, cy=None):
    """An image_t (FORMAT_YUYV) for a packed HxWx2 YUYV array."""
    h, w = yuyv.shape[:2]
    m = spl().image_t()
    m.utime = utime
    m.frame_id = frame_id
    m.camera = camera
    m.width, m.height = w, h
    m.row_stride = 2 * w
    m.pixel_format = spl().image_t.FORMAT_YUYV
    dfx, dfy, dcx, dcy = intrinsics(w, h)
    m.fx = dfx if fx is None else fx
    m.fy = dfy if fy is None else fy
    m.cx = dcx if cx is None else cx
    m.cy = dcy if cy is None else cy
    rot, trans = pose if pose is not None else pitched_pose()
    m.rotation, m.translation = list(rot), list(trans)
    data = np.ascontiguousarray(yuyv, dtype=np.uint8).tobytes()
    m.size = len(data)
    m.data = data
    return m


def field_frame(width: int = 640, height: int = 480, seed: int = 0) -> np.ndarray:
    """A plain test frame: green carpet with noise and one white line (YUYV)."""
    rng = np.random.default_rng(seed)
    rgb = np.empty((height, width, 3), np.uint8)
    rgb[:] = (40, 140, 50)
    rgb = np.clip(rgb.astype(np.int16) + rng.integers(-12, 12, rgb.shape), 0, 255).astype(np.uint8)
    rgb[height * 2 // 3: height * 2 // 3 + 6, :] = 235
    return rgb_to_yuyv(rgb)
