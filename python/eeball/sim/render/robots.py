"""Robots: the other robots' ellipsoids and our own body (legs, feet, chest, arms; never the
head), each intersected only inside its image box, on a coarser grid when the box is large, the
nearest hit kept and shaded once."""
from __future__ import annotations

import math

import numpy as np

from ..camera import rot_z
from ..ownbody import body_boxes, own_body_prims
from .rays import composite_coarse, grid_rays, image_rect, image_rects, shade_surface, write_hits


def draw_robot(robot, view, img, depth, obj, dX, dY, dZ, lig, max_px=30000):
    """One robot: its ellipsoids (sharing the robot's rotation) are intersected in the
    robot's image box (a coarser grid when the box is large), nearest hit kept, then
    shaded once (deferred)."""
    h, w = depth.shape
    rect = image_rect(view, robot.bounds(), w, h)
    if rect is None:
        return
    r0, r1, c0, c1 = rect
    Rb, C, S, alb_k, ks_k, head_k = robot.part_arrays()
    K = len(C)
    s, DX, DY, DZ = grid_rays(view, dX, dY, dZ, (r0, r1, c0, c1), max_px)
    gh, gw = DX.shape
    o = view.t_f
    Rf = Rb.astype(np.float32)
    lx = DX * Rf[0, 0] + DY * Rf[1, 0] + DZ * Rf[2, 0]
    ly = DX * Rf[0, 1] + DY * Rf[1, 1] + DZ * Rf[2, 1]
    lz = DX * Rf[0, 2] + DY * Rf[1, 2] + DZ * Rf[2, 2]
    Cl = (C - o) @ Rb                     # part centres from the camera, robot axes
    inv = 1.0 / S
    oxyz = (-Cl * inv).astype(np.float32)  # ray origin in each part's unit-sphere frame
    cc = (oxyz ** 2).sum(1) - 1
    tbest = np.full((gh, gw), np.inf, np.float32)
    kbest = np.zeros((gh, gw), np.int16)
    if K * gh * gw <= 120_000:
        ex = lx.ravel()[None, :] * inv[:, 0:1].astype(np.float32)
        ey = ly.ravel()[None, :] * inv[:, 1:2].astype(np.float32)
        ez = lz.ravel()[None, :] * inv[:, 2:3].astype(np.float32)
        a = ex * ex + ey * ey + ez * ez
        b = ex * oxyz[:, 0:1] + ey * oxyz[:, 1:2] + ez * oxyz[:, 2:3]
        disc = b * b - cc[:, None].astype(np.float32) * a
        with np.errstate(invalid="ignore"):
            t = (-b - np.sqrt(disc)) / a
        t[~((disc >= 0) & (t > 0))] = np.inf
        k = np.argmin(t, axis=0)
        tbest = t[k, np.arange(t.shape[1])].reshape(gh, gw)
        kbest = k.reshape(gh, gw).astype(np.int16)
    else:
        # each part only in its own box: project its bounding-box corners
        sgn = np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)], float)
        corners = C[:, None, :] + (sgn[None, :, :] * S[:, None, :]) @ Rb.T
        pc = view.field_to_cam(corners.reshape(-1, 3)).reshape(K, 8, 3)
        for k in range(K):
            if (pc[k, :, 0] <= 0.02).any():
                if (pc[k, :, 0] <= 0.02).all():
                    continue
                a0, a1, b0, b1 = 0, gh, 0, gw
            else:
                uv = view.project_cam(pc[k])
                a0 = max(int(math.floor((uv[:, 1].min() - r0) / s)) - 1, 0)
                a1 = min(int(math.ceil((uv[:, 1].max() - r0) / s)) + 1, gh)
                b0 = max(int(math.floor((uv[:, 0].min() - c0) / s)) - 1, 0)
                b1 = min(int(math.ceil((uv[:, 0].max() - c0) / s)) + 1, gw)
                if a0 >= a1 or b0 >= b1:
                    continue
            win = (slice(a0, a1), slice(b0, b1))
            ix, iy, iz = (float(q) for q in inv[k])
            ex, ey, ez = lx[win] * ix, ly[win] * iy, lz[win] * iz
            a = ex * ex + ey * ey + ez * ez
            b = ex * oxyz[k, 0] + ey * oxyz[k, 1] + ez * oxyz[k, 2]
            disc = b * b - float(cc[k]) * a
            with np.errstate(invalid="ignore"):
                t = (-b - np.sqrt(disc)) / a
            m = (disc >= 0) & (t > 0) & (t < tbest[win])
            np.copyto(tbest[win], t, where=m)
            kbest[win][m] = k
    hit = np.isfinite(tbest)
    if s == 1:
        hit &= tbest < depth[r0:r1, c0:c1]
    if not hit.any():
        return
    idx = np.nonzero(hit.ravel())[0]
    kk = kbest.ravel()[idx]
    tm = tbest.ravel()[idx]
    L = np.stack([lx.ravel()[idx], ly.ravel()[idx], lz.ravel()[idx]], 1)
    pl = L * tm[:, None] - Cl[kk].astype(np.float32)
    invk = inv[kk].astype(np.float32)
    n = (pl * invk * invk) @ Rf.T
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-9)
    dd = np.stack([DX.ravel()[idx], DY.ravel()[idx], DZ.ravel()[idx]], 1)
    alb = alb_k[kk]
    hm = head_k[kk]
    if hm.any():
        nl = pl[hm] * invk[hm]
        face = (nl[:, 0] > 0.55) & (np.abs(nl[:, 2] + 0.1) < 0.55)
        ah = alb[hm]
        ah[face] = 0.22
        alb[hm] = ah
    col = shade_surface(n, dd, alb, ks_k[kk], float(o[2]) + tm * dd[:, 2], lig)
    if s == 1:
        write_hits(img, depth, obj, (r0, r1, c0, c1), idx, col, tm, robot.obj)
        return
    cg = np.zeros((gh * gw, 3), np.float32)
    cg[idx] = col
    dep = np.where(hit, tbest, np.float32(np.inf))
    composite_coarse(img, depth, obj, r0, r1, c0, c1, cg.reshape(gh, gw, 3), dep,
                           np.where(hit, np.int16(robot.obj), np.int16(0)), s)


def draw_own_body(scene, view, img, depth, obj, dX, dY, dZ, lig, max_px=5000):
    """Our own body: only built when one of its two bounding boxes is in view; all its
    ellipsoids (each with its own rotation) intersected at once on a coarse grid (it
    is close to the lens and out of focus anyway), nearest hit kept, shaded once."""
    h, w = depth.shape
    x, y, th = scene.robot_pose
    boxes = body_boxes(scene.body) @ rot_z(th).T + np.array([x, y, 0.0])
    if all(r is None for r in image_rects(view, boxes, w, h)):
        return
    prims = own_body_prims(scene.body, scene.own, scene.robot_pose, view.t)
    rects = image_rects(view, np.stack([p.corners() for p in prims]), w, h)
    live = [k for k, r in enumerate(rects) if r is not None]
    if not live:
        return
    prims = [prims[k] for k in live]
    r0 = min(rects[k][0] for k in live)
    r1 = max(rects[k][1] for k in live)
    c0 = min(rects[k][2] for k in live)
    c1 = max(rects[k][3] for k in live)
    s, DX, DY, DZ = grid_rays(view, dX, dY, dZ, (r0, r1, c0, c1), max_px)
    gh, gw = DX.shape
    o = view.t_f
    Rs = np.stack([p.R for p in prims])                      # (K, 3, 3) local -> field
    S = np.stack([p.size for p in prims])
    C = np.stack([p.c for p in prims])
    Rsc = (Rs / S[:, None, :]).astype(np.float32)           # field dir -> unit-sphere frame
    D = np.stack([DX.ravel(), DY.ravel(), DZ.ravel()], 1)   # (N, 3)
    L = np.matmul(D, Rsc)                                    # (K, N, 3)
    O = (np.matmul((o[None, :] - C)[:, None, :], Rs)[:, 0] / S).astype(np.float32)
    L2 = L * L
    a = L2[..., 0] + L2[..., 1] + L2[..., 2]
    b = np.matmul(L, O[:, :, None])[..., 0]
    cc = (O * O).sum(1) - 1
    disc = b * b - cc[:, None] * a
    with np.errstate(invalid="ignore"):
        t = (-b - np.sqrt(disc)) / a
    t[~((disc >= 0) & (t > 0))] = np.inf
    kb = np.argmin(t, axis=0)
    ar = np.arange(t.shape[1])
    tb = t[kb, ar]
    hit = np.isfinite(tb)
    if s == 1:
        hit &= tb < depth[r0:r1, c0:c1].ravel()
    if not hit.any():
        return
    idx = np.nonzero(hit)[0]
    kk = kb[idx]
    tm = tb[idx]
    pu = O[kk] + tm[:, None] * L[kk, idx]                    # hit, unit-sphere frame
    n = np.matmul(Rs[kk].astype(np.float32), (pu / S[kk].astype(np.float32))[:, :, None])[..., 0]
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-9)
    dd = D[idx]
    alb = np.stack([p.colour for p in prims]).astype(np.float32)[kk]
    ks = np.array([0.06 if p.material == "matte" else 0.35 for p in prims], np.float32)[kk]
    col = shade_surface(n, dd, alb, ks, float(o[2]) + tm * dd[:, 2], lig)
    oid = np.int16(prims[0].obj)
    if s == 1:
        write_hits(img, depth, obj, (r0, r1, c0, c1), idx, col, tm, oid)
        return
    cg = np.zeros((gh * gw, 3), np.float32)
    cg[idx] = col
    dep = np.where(hit, tb, np.float32(np.inf)).reshape(gh, gw).astype(np.float32)
    composite_coarse(img, depth, obj, r0, r1, c0, c1, cg.reshape(gh, gw, 3), dep,
                           np.where(hit, oid, np.int16(0)).reshape(gh, gw), s)
