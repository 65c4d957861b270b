"""``image_t`` pixels -> RGB (and JPEG for the recording).

YUYV is full-range BT.601 YCbCr as in JPEG, U = Cb, V = Cr (messages/image_t.lcm, the same
conversion as eeball.sim.yuv): OpenCV's YCrCb conversion with each pixel pair's chroma
repeated; OpenCV's ``COLOR_YUV2RGB_YUYV`` would be limited range. A message whose fields do
not describe its data is not shown (``decode`` returns None), never an exception."""
from __future__ import annotations

import cv2
import numpy as np

FORMAT_YUYV, FORMAT_RGB8, FORMAT_BGR8, FORMAT_GRAY8, FORMAT_MJPEG = 0, 1, 2, 3, 4
BYTES_PER_PIXEL = {FORMAT_YUYV: 2, FORMAT_RGB8: 3, FORMAT_BGR8: 3, FORMAT_GRAY8: 1}
MAX_SIDE = 8192


def yuyv_to_rgb(yuyv: np.ndarray) -> np.ndarray:
    """(H, 2W) uint8 YUYV -> (H, W, 3) uint8 RGB."""
    h, w2 = yuyv.shape
    y = np.ascontiguousarray(yuyv[:, 0::2])
    uv = cv2.resize(np.ascontiguousarray(yuyv.reshape(h, w2 // 4, 4)[:, :, 1::2]), (w2 // 2, h),
                    interpolation=cv2.INTER_NEAREST)                 # each pair's (U, V) repeated
    return cv2.cvtColor(cv2.merge([y, uv[:, :, 1], uv[:, :, 0]]), cv2.COLOR_YCrCb2RGB)   # Y, Cr, Cb


def _rows(msg, bpp: int) -> np.ndarray | None:
    w, h, stride = int(msg.width), int(msg.height), int(msg.row_stride)
    if not (0 < w <= MAX_SIDE and 0 < h <= MAX_SIDE) or stride < w * bpp:
        return None
    data = bytes(msg.data)
    if len(data) < stride * (h - 1) + w * bpp:
        return None
    buf = np.frombuffer(data, np.uint8)
    if len(buf) < stride * h:
        buf = np.concatenate([buf, np.zeros(stride * h - len(buf), np.uint8)])
    return buf[: stride * h].reshape(h, stride)[:, : w * bpp]


def decode(msg) -> np.ndarray | None:
    """RGB (H, W, 3) uint8 of an image_t, or None when it cannot be decoded."""
    fmt = int(msg.pixel_format)
    if fmt == FORMAT_MJPEG:
        img = cv2.imdecode(np.frombuffer(bytes(msg.data), np.uint8), cv2.IMREAD_COLOR)
        return None if img is None else cv2.cvtColor(img, cv2.COLOR_BGR2RGB)
    bpp = BYTES_PER_PIXEL.get(fmt)
    if bpp is None or (fmt == FORMAT_YUYV and int(msg.width) % 2):
        return None
    rows = _rows(msg, bpp)
    if rows is None:
        return None
    h, w = rows.shape[0], int(msg.width)
    if fmt == FORMAT_YUYV:
        return yuyv_to_rgb(np.ascontiguousarray(rows))
    if fmt == FORMAT_GRAY8:
        return cv2.cvtColor(np.ascontiguousarray(rows), cv2.COLOR_GRAY2RGB)
    img = np.ascontiguousarray(rows).reshape(h, w, 3)
    return img if fmt == FORMAT_RGB8 else cv2.cvtColor(img, cv2.COLOR_BGR2RGB)


def jpeg(rgb: np.ndarray, quality: int) -> bytes:
    ok, buf = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, int(quality)])
    if not ok:
        raise RuntimeError("JPEG encoding failed")
    return buf.tobytes()
