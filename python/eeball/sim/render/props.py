"""The goals and the clutter (groups of primitives cast inside their bounding boxes) and the
goal nets (transparent planes with an anti-aliased mesh pattern)."""
from __future__ import annotations

import math

import cv2
import numpy as np

from .. import field as F
from ..objects import goal_prims, net_planes
from .rays import composite_coarse, field_dirs, image_rect, image_rects, ray_plane_t

GOALS = goal_prims()
NETS = net_planes()
GOAL_BOXES = [np.array([[s * x, y, z] for x in (F.FIELD_LENGTH / 2 - 0.1, F.FIELD_LENGTH / 2 + F.GOAL_DEPTH + 0.05)
                        for y in (-1.0, 1.0) for z in (0.0, F.GOAL_HEIGHT + 0.1)]) for s in (-1, 1)]


def draw_group(prims, view, img, depth, obj, dX, dY, dZ, lig, max_px=12000):
    """Ray-cast a group of primitives (one robot, the goals) inside its bounding box;
    large boxes are cast on a coarser grid and upsampled."""
    h, w = depth.shape
    if not prims:
        return
    rects = image_rects(view, np.stack([p.corners() for p in prims]), w, h)
    live = [(p, pr) for p, pr in zip(prims, rects) if pr is not None]
    if not live:
        return
    r0 = min(pr[0] for _, pr in live)
    r1 = max(pr[1] for _, pr in live)
    c0 = min(pr[2] for _, pr in live)
    c1 = max(pr[3] for _, pr in live)
    s = max(1, int(math.ceil(math.sqrt((r1 - r0) * (c1 - c0) / max_px))))
    o = [float(a) for a in view.t_f]
    if s == 1:
        DX, DY, DZ = dX[r0:r1, c0:c1], dY[r0:r1, c0:c1], dZ[r0:r1, c0:c1]
        col, dep, ob = img[r0:r1, c0:c1], depth[r0:r1, c0:c1], obj[r0:r1, c0:c1]
    else:
        intr = view.intr
        hc, wc = -(-(r1 - r0) // s), -(-(c1 - c0) // s)
        u = c0 + (np.arange(wc) + 0.5) * s
        v = r0 + (np.arange(hc) + 0.5) * s
        ry = (-(u - intr.cx) / intr.fx).astype(np.float32)
        rz = (-(v - intr.cy) / intr.fy).astype(np.float32)
        DX, DY, DZ = field_dirs(view.R_f, ry, rz)
        col = np.zeros((hc, wc, 3), np.float32)
        dep = np.full((hc, wc), np.inf, np.float32)
        ob = np.zeros((hc, wc), np.int16)
    for p, pr in live:
        a0, a1 = (pr[0] - r0) // s, -(-(pr[1] - r0) // s)
        b0, b1 = (pr[2] - c0) // s, -(-(pr[3] - c0) // s)
        sl = (slice(a0, a1), slice(b0, b1))
        cast_prim(p, o, DX[sl], DY[sl], DZ[sl], col[sl], dep[sl], ob[sl], lig)
    if s > 1:
        composite_coarse(img, depth, obj, r0, r1, c0, c1, col, dep, ob, s)


def cast_prim(p, o, DX, DY, DZ, col, dep, ob, lig):
    if DX.size == 0:
        return
    t, (px, py, pz) = p.intersect(o, DX, DY, DZ)
    m = t < dep
    if not m.any():
        return
    pl = np.stack([px[m], py[m], pz[m]], 1)
    tm = t[m]
    n = p.normal(pl)
    dd = np.stack([DX[m], DY[m], DZ[m]], 1)
    vdir = -dd / np.linalg.norm(dd, axis=1, keepdims=True)
    sun = lig.sun_dir.astype(np.float32)
    lam = np.maximum(n @ sun, 0)
    hv = sun[None, :] + vdir
    hv /= np.linalg.norm(hv, axis=1, keepdims=True)
    ks = 0.35 if p.material in ("plastic", "head") else 0.06
    spec = ks * np.maximum((n * hv).sum(1), 0) ** 30
    alb = np.broadcast_to(p.colour.astype(np.float32), (len(tm), 3)).copy()
    if p.material == "head":
        nl = pl / p.size.astype(np.float32)
        face = (nl[:, 0] > 0.55) & (np.abs(nl[:, 2] + 0.1) < 0.55)
        alb[face] = 0.22
        eye = face & (np.abs(np.abs(nl[:, 1]) - 0.35) < 0.13) & (np.abs(nl[:, 2]) < 0.12)
        alb[eye] = (0.55, 0.7, 0.9)
    z = o[2] + tm * dd[:, 2]
    ao = 0.55 + 0.45 * np.clip(z / 0.15, 0, 1)
    shade = (lig.ambient * ao + lig.diffuse * lam) * lig.brightness
    c = alb * shade[:, None] + spec[:, None]
    c *= np.asarray(lig.tint, np.float32)
    col[m] = c
    dep[m] = tm
    ob[m] = p.obj


def draw_net(P, A, B, view, img, depth, dX, dY, dZ, o, lig, intr):
    h, w = depth.shape
    pts = np.array([P, P + A, P + B, P + A + B])
    rect = image_rect(view, pts, w, h)
    if rect is None:
        return
    r0, r1, c0, c1 = rect
    st = 2 if (r1 - r0) * (c1 - c0) > 20000 else 1      # big: every other pixel, upsampled
    sl = (slice(r0, r1, st), slice(c0, c1, st))
    n = [float(a) for a in np.cross(A, B)]
    P, A, B = [float(a) for a in P], [float(a) for a in A], [float(a) for a in B]
    DX, DY, DZ = dX[sl], dY[sl], dZ[sl]
    t = ray_plane_t(DX, DY, DZ, n, sum((P[k] - o[k]) * n[k] for k in range(3)))
    qx = o[0] + t * DX - P[0]
    qy = o[1] + t * DY - P[1]
    qz = o[2] + t * DZ - P[2]
    la, lb = math.hypot(*A), math.hypot(*B)
    a = (qx * A[0] + qy * A[1] + qz * A[2]) / la
    b = (qx * B[0] + qy * B[1] + qz * B[2]) / lb
    inside = (t > 0) & (t < depth[sl]) & (a >= 0) & (a <= la) & (b >= 0) & (b <= lb)
    if not inside.any():
        return
    sp, th = 0.05, 0.005
    fa = np.abs((a / sp) % 1.0 - 0.5) * sp
    fb = np.abs((b / sp) % 1.0 - 0.5) * sp
    fpx = np.abs(t) / intr.fx
    pat = np.maximum(np.clip((th / 2 + fpx / 2 - (sp / 2 - fa)) / np.maximum(fpx, 1e-4), 0, 1),
                     np.clip((th / 2 + fpx / 2 - (sp / 2 - fb)) / np.maximum(fpx, 1e-4), 0, 1))
    mean = 2 * th / sp
    blend = np.clip(fpx / sp * 2, 0, 1)
    alpha = ((pat * (1 - blend) + mean * blend) * 0.9 * inside).astype(np.float32)
    if st > 1:
        alpha = cv2.resize(alpha, (c1 - c0, r1 - r0), interpolation=cv2.INTER_LINEAR)
    col = np.float32(0.85 * lig.brightness * (lig.ambient + 0.5 * lig.diffuse))
    sub = img[r0:r1, c0:c1]
    sub += alpha[..., None] * (col - sub)
