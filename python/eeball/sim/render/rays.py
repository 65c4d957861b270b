"""Rays and image rectangles shared by every part of the renderer: per-pixel ray directions
(cached per intrinsics), coarse grids for large objects, the image boxes of field-frame objects,
writing hits and compositing coarse renderings, and the surface shading model."""
from __future__ import annotations

import math

import cv2
import numpy as np

from ..camera import CameraView, Intrinsics

LOW = 8          # low-resolution grid step for smooth per-pixel quantities


_grid_cache: dict = {}


def pixel_grid(intr: Intrinsics):
    g = _grid_cache.get(intr)
    if g is None:
        u = np.arange(intr.width, dtype=np.float64) + 0.5
        v = np.arange(intr.height, dtype=np.float64) + 0.5
        ry = (-(u - intr.cx) / intr.fx).astype(np.float32)
        rz = (-(v - intr.cy) / intr.fy).astype(np.float32)
        ul = np.arange(0, intr.width + LOW, LOW, dtype=np.float64)
        vl = np.arange(0, intr.height + LOW, LOW, dtype=np.float64)
        ryl = (-(ul - intr.cx) / intr.fx).astype(np.float32)
        rzl = (-(vl - intr.cy) / intr.fy).astype(np.float32)
        g = (ry, rz, ryl, rzl)
        _grid_cache[intr] = g
    return g


def field_dirs(Rf, ry, rz):
    """Field-frame ray directions (unnormalised, camera-x = 1) as three (H, W) arrays."""
    Rf = Rf.astype(np.float32)
    out = []
    for k in range(3):
        out.append(Rf[k, 0] + Rf[k, 1] * ry[None, :] + Rf[k, 2] * rz[:, None])
    return out


def grid_rays(view: CameraView, dX, dY, dZ, rect, max_px: int):
    """Ray directions over an image rectangle (r0, r1, c0, c1): the full-resolution ones when it has at
    most max_px pixels, else on a coarse grid of step s (cell centres). Returns (s, DX, DY, DZ)."""
    r0, r1, c0, c1 = rect
    s = max(1, int(math.ceil(math.sqrt((r1 - r0) * (c1 - c0) / max_px))))
    if s == 1:
        return s, dX[r0:r1, c0:c1], dY[r0:r1, c0:c1], dZ[r0:r1, c0:c1]
    intr = view.intr
    hc, wc = -(-(r1 - r0) // s), -(-(c1 - c0) // s)
    u = c0 + (np.arange(wc) + 0.5) * s
    v = r0 + (np.arange(hc) + 0.5) * s
    DX, DY, DZ = field_dirs(view.R_f, (-(u - intr.cx) / intr.fx).astype(np.float32),
                       (-(v - intr.cy) / intr.fy).astype(np.float32))
    return s, DX, DY, DZ


def write_hits(img, depth, obj, rect, idx, col, tm, oid):
    """Writes full-resolution hits into an image rectangle: colour, depth and object id of the pixels idx
    (flat indices within the rectangle)."""
    r0, r1, c0, c1 = rect
    sub = img[r0:r1, c0:c1].reshape(-1, 3)
    sub[idx] = col
    img[r0:r1, c0:c1] = sub.reshape(r1 - r0, c1 - c0, 3)
    dsub = depth[r0:r1, c0:c1].ravel()
    dsub[idx] = tm
    depth[r0:r1, c0:c1] = dsub.reshape(r1 - r0, c1 - c0)
    osub = obj[r0:r1, c0:c1].ravel()
    osub[idx] = oid
    obj[r0:r1, c0:c1] = osub.reshape(r1 - r0, c1 - c0)


def ray_plane_t(DX, DY, DZ, n, num: float):
    """Ray parameter of each pixel's ray (direction DX, DY, DZ) at the plane with normal n, where
    num = (P - o) . n; -1 (behind the camera: not drawn) for a ray parallel to the plane. Without
    that, a parallel ray gave t = inf and inf * 0 = NaN further on, and NaN pixels in the frame."""
    dn = DX * n[0] + DY * n[1] + DZ * n[2]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = num / dn
    return np.where(np.isfinite(t), t, -1.0)


def image_rect(view: CameraView, pts: np.ndarray, w: int, h: int, pad: int = 1):
    """Image rectangle (r0, r1, c0, c1) covering field points, clipped; None when behind."""
    pc = view.field_to_cam(pts)
    front = pc[:, 0] > 0.02
    if not front.any():
        return None
    if not front.all():
        return 0, h, 0, w
    uv = view.project_cam(pc)
    c0 = int(math.floor(uv[:, 0].min())) - pad
    c1 = int(math.ceil(uv[:, 0].max())) + pad
    r0 = int(math.floor(uv[:, 1].min())) - pad
    r1 = int(math.ceil(uv[:, 1].max())) + pad
    c0, c1, r0, r1 = max(c0, 0), min(c1, w), max(r0, 0), min(r1, h)
    if c0 >= c1 or r0 >= r1:
        return None
    return r0, r1, c0, c1


_EDGES = np.array([(i, i ^ b) for i in range(8) for b in (1, 2, 4) if i < i ^ b])
_NEAR = 0.02


def image_rects(view: CameraView, corners: np.ndarray, w: int, h: int, pad: int = 1) -> list:
    """Image rectangles (r0, r1, c0, c1) of K boxes given by their 8 corners (K, 8, 3),
    in the bit order of Prim.corners (x: 4, y: 2, z: 1), clipped to the image; None where a
    box is behind the camera or outside the image. A box that crosses the camera's near
    plane is clipped to it: its rectangle is that of its front corners and of the points
    where its edges cross the plane (exact for the box, so conservative for its content)."""
    K = len(corners)
    pc = view.field_to_cam(corners.reshape(-1, 3)).reshape(K, 8, 3)
    front = pc[..., 0] > _NEAR
    a, b = pc[:, _EDGES[:, 0]], pc[:, _EDGES[:, 1]]
    cross = front[:, _EDGES[:, 0]] != front[:, _EDGES[:, 1]]
    with np.errstate(divide="ignore", invalid="ignore"):
        f = (_NEAR - a[..., 0]) / (b[..., 0] - a[..., 0])
    q = a + np.where(cross, f, 0.0)[..., None] * (b - a)
    q[..., 0] = np.where(cross, _NEAR, 1.0)
    uv = view.project_cam(np.concatenate([pc, q], 1))
    valid = np.concatenate([front, cross], 1)
    big = 1e7
    with np.errstate(invalid="ignore"):
        u = uv[..., 0]
        v = uv[..., 1]
        c0 = np.maximum(np.floor(np.where(valid, u, big).min(1)) - pad, 0)
        c1 = np.minimum(np.ceil(np.where(valid, u, -big).max(1)) + pad, w)
        r0 = np.maximum(np.floor(np.where(valid, v, big).min(1)) - pad, 0)
        r1 = np.minimum(np.ceil(np.where(valid, v, -big).max(1)) + pad, h)
    ok = front.any(1) & (c0 < c1) & (r0 < r1)
    return [(int(r0[k]), int(r1[k]), int(c0[k]), int(c1[k])) if ok[k] else None for k in range(K)]


def composite_coarse(img, depth, obj, r0, r1, c0, c1, col, dep, ob, s):
    """Upsample a coarse object rendering (colour, depth, id; cell k covers pixels
    [r0 + k s, r0 + (k + 1) s)) into the image with soft edges and a per-pixel depth
    test, only over the cells near a hit."""
    fin = np.isfinite(dep)
    rows = np.nonzero(fin.any(axis=1))[0]
    if len(rows) == 0:
        return
    cols = np.nonzero(fin.any(axis=0))[0]
    ka, kb = max(int(rows[0]) - 1, 0), min(int(rows[-1]) + 2, dep.shape[0])
    la, lb = max(int(cols[0]) - 1, 0), min(int(cols[-1]) + 2, dep.shape[1])
    win = (slice(ka, kb), slice(la, lb))
    dep, col, ob, fin = dep[win], col[win], ob[win], fin[win]
    R0, C0 = r0 + ka * s, c0 + la * s
    R1, C1 = min(r1, r0 + kb * s), min(c1, c0 + lb * s)
    size = ((lb - la) * s, (kb - ka) * s)
    crop = (slice(0, R1 - R0), slice(0, C1 - C0))
    # a slight blur on the coarse grid (premultiplied colour and coverage alike) turns
    # the upsampled cells into smooth, slightly out-of-focus edges instead of stairs
    hit_c = cv2.GaussianBlur(fin.astype(np.float32), (0, 0), 0.6)
    col_c = cv2.GaussianBlur(np.ascontiguousarray(col), (0, 0), 0.6)
    hit_up = cv2.resize(hit_c, size, interpolation=cv2.INTER_LINEAR)[crop]
    col_up = cv2.resize(col_c, size, interpolation=cv2.INTER_LINEAR)[crop]
    # misses take their nearest hit's depth so that the soft edge passes the z-test
    dfill = cv2.erode(np.where(fin, dep, 1e9).astype(np.float32), np.ones((3, 3), np.uint8))
    dep_up = cv2.resize(dfill, size, interpolation=cv2.INTER_NEAREST)[crop]
    ob_up = cv2.resize(np.ascontiguousarray(ob), size, interpolation=cv2.INTER_NEAREST)[crop]
    dview = depth[R0:R1, C0:C1]
    alpha = hit_up * (dep_up < dview)
    col_up = col_up / np.maximum(hit_up, 1e-3)[..., None]
    sub = img[R0:R1, C0:C1]
    sub += alpha[..., None] * (col_up - sub)
    m = alpha > 0.5
    np.copyto(dview, dep_up, where=m)
    np.copyto(obj[R0:R1, C0:C1], ob_up, where=m)


def shade_surface(n, dd, alb, ks, z, lig):
    """Lambert + ambient (occluded near the ground) + Blinn specular; all (N, 3) float32."""
    vdir = -dd / np.linalg.norm(dd, axis=1, keepdims=True)
    sun = lig.sun_dir.astype(np.float32)
    lam = np.maximum(n @ sun, 0)
    hv = sun[None, :] + vdir
    hv /= np.linalg.norm(hv, axis=1, keepdims=True)
    spec = ks * np.maximum((n * hv).sum(1), 0) ** 30
    ao = 0.55 + 0.45 * np.clip(z / 0.15, 0, 1)
    shade = (lig.ambient * ao + lig.diffuse * lam) * lig.brightness
    c = alb * shade[:, None] + spec[:, None]
    return c * np.asarray(lig.tint, np.float32)
