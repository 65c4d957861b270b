"""The renderer: ground and hall by one vectorised ray cast per pixel plus cv2.remap
into pre-rendered textures; robots, goals, nets and the ball ray-cast only inside
their image bounding boxes; ground truth from the same ray casts."""
from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from . import effects as E
from . import field as F
from . import hall as H
from .camera import CameraView, Intrinsics, default_intrinsics, make_view
from .kinematics import RobotState
from .objects import ball_pattern, axis_angle, goal_prims, net_planes
from .camera import rot_z
from .ownbody import body_boxes, own_body_prims
from .scene import Scene

_GOALS = goal_prims()
_NETS = net_planes()
_MIP_SCALE = np.array([1.0 / (1 << k) for k in range(F.MIP_LEVELS)], np.float32)
_GOAL_BOXES = [np.array([[s * x, y, z] for x in (F.FIELD_LENGTH / 2 - 0.1, F.FIELD_LENGTH / 2 + F.GOAL_DEPTH + 0.05)
                         for y in (-1.0, 1.0) for z in (0.0, F.GOAL_HEIGHT + 0.1)]) for s in (-1, 1)]
LOW = 8          # low-resolution grid step for smooth per-pixel quantities


@dataclass
class Frame:
    rgb: np.ndarray          # uint8 RGB as delivered (after the YUYV round trip)
    yuyv: np.ndarray         # (H, 2W) uint8
    fields: dict             # image_t fields (camera, size, intrinsics, pose)
    gt: dict                 # ground truth
    effects: dict
    view: CameraView
    ball_alpha: np.ndarray | None = None   # (H, W) ball coverage (debug / tests)
    robot_state: object = None             # kinematics.RobotState the pose was computed from (scenarios)
    obj: np.ndarray | None = None          # (H, W) object id per pixel before the ball (debug / tests)


_grid_cache: dict = {}


def _grid(intr: Intrinsics):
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


def _dirs(Rf, ry, rz):
    """Field-frame ray directions (unnormalised, camera-x = 1) as three (H, W) arrays."""
    Rf = Rf.astype(np.float32)
    out = []
    for k in range(3):
        out.append(Rf[k, 0] + Rf[k, 1] * ry[None, :] + Rf[k, 2] * rz[:, None])
    return out


def _grid_rays(view: CameraView, dX, dY, dZ, rect, max_px: int):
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
    DX, DY, DZ = _dirs(view.R_f, (-(u - intr.cx) / intr.fx).astype(np.float32),
                       (-(v - intr.cy) / intr.fy).astype(np.float32))
    return s, DX, DY, DZ


def _write_hits(img, depth, obj, rect, idx, col, tm, oid):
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


def _ray_plane_t(DX, DY, DZ, n, num: float):
    """Ray parameter of each pixel's ray (direction DX, DY, DZ) at the plane with normal n, where
    num = (P - o) . n; -1 (behind the camera: not drawn) for a ray parallel to the plane. Without
    that, a parallel ray gave t = inf and inf * 0 = NaN further on, and NaN pixels in the frame."""
    dn = DX * n[0] + DY * n[1] + DZ * n[2]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = num / dn
    return np.where(np.isfinite(t), t, -1.0)


def _rect(view: CameraView, pts: np.ndarray, w: int, h: int, pad: int = 1):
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


def _rects(view: CameraView, corners: np.ndarray, w: int, h: int, pad: int = 1) -> list:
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


class Renderer:
    def __init__(self, intrinsics: dict | None = None):
        self.intrinsics = intrinsics or {}

    def intr(self, camera: int) -> Intrinsics:
        return self.intrinsics.get(camera) or default_intrinsics(camera)

    # ------------------------------------------------------------------ main
    def render(self, scene: Scene, camera: int, rng: np.random.Generator,
               effects: E.EffectParams | None = None, clean: bool = False,
               exposure_time: float | None = None) -> Frame:
        intr = self.intr(camera)
        view = make_view(scene.body, camera, scene.robot_pose, intr)
        if effects is None:
            effects = E.EffectParams.clean() if clean else E.EffectParams.sample(rng)
        if exposure_time is None:
            exposure_time = 0.0 if clean else float(rng.uniform(0.004, 0.03))
        w, h = intr.width, intr.height
        ry, rz, ryl, rzl = _grid(intr)
        o = [float(a) for a in view.t_f]
        dX, dY, dZ = _dirs(view.R_f, ry, rz)
        lig = scene.lighting

        # --- ground plane per pixel (only in the rows that can see the ground); a ray hits
        # the hall floor or carpet when its ground point lies inside the walls, else a wall
        Rf = view.R_f
        row_min_dz = Rf[2, 0] + Rf[2, 2] * rz + min(Rf[2, 1] * ry[0], Rf[2, 1] * ry[-1])
        band = np.nonzero(row_min_dz < 0)[0]
        depth = np.full((h, w), np.inf, np.float32)   # walls: nothing is ever behind them
        ground = np.zeros((h, w), bool)
        img = np.empty((h, w, 3), np.float32)
        grows = band[:0]
        if len(band):
            b0, b1 = int(band[0]), int(band[-1]) + 1
            with np.errstate(divide="ignore", invalid="ignore"):
                tg = np.float32(-o[2]) / dZ[b0:b1]
                tg[~(tg > 0)] = np.inf
                Xb = o[0] + tg * dX[b0:b1]
                Yb = o[1] + tg * dY[b0:b1]
                gm = (np.abs(Xb) < scene.wall_x) & (np.abs(Yb) < scene.wall_y)
            ground[b0:b1] = gm
            depth[b0:b1] = tg
            grows = b0 + np.nonzero(gm.any(axis=1))[0]
        wrows = np.nonzero(~ground.all(axis=1))[0]

        # smooth per-pixel quantities on a coarse grid: mip level, light pools
        dXl, dYl, dZl = _dirs(view.R_f, ryl, rzl)
        with np.errstate(divide="ignore", invalid="ignore"):
            tgl = np.where(dZl < -1e-4, -o[2] / dZl, 30.0).astype(np.float32)
        tgl = np.minimum(tgl, 30.0)
        norm = np.sqrt(dXl ** 2 + dYl ** 2 + dZl ** 2)
        sin_g = np.maximum(np.abs(dZl) / norm, 0.01)
        fp = tgl / intr.fx * norm / np.sqrt(sin_g)
        lev_l = np.log2(np.maximum(fp / F.TEXEL, 1e-3)) + 0.3
        Xl, Yl = o[0] + tgl * dXl, o[1] + tgl * dYl
        light_l = np.full_like(Xl, lig.brightness * (lig.ambient + lig.diffuse * max(lig.sun_dir[2], 0)))
        for sx, sy, sig, gain in lig.spots:
            light_l *= 1 + gain * np.exp(-((Xl - sx) ** 2 + (Yl - sy) ** 2) / (2 * sig * sig))
        # grass hue (slow): a per-channel factor on the same coarse grid
        hmap = F.hue_map(scene.field_variant)
        hue_l = cv2.remap(hmap, ((Xl + F.CARPET_X) / F.HUE_TEXEL - 0.5).astype(np.float32),
                          ((F.CARPET_Y - Yl) / F.HUE_TEXEL - 0.5).astype(np.float32),
                          cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=0)
        hv = np.array([0.9, 0.25, -0.6], np.float32) * scene.grass_hue_amp
        light3_l = light_l[..., None] * (1 + hue_l[..., None] * hv) * np.asarray(lig.tint, np.float32)
        crop = (slice(0, (h + LOW - 1) // LOW + 1), slice(0, (w + LOW - 1) // LOW + 1))
        size_up = (int(lev_l[crop].shape[1] * LOW), int(lev_l[crop].shape[0] * LOW))

        def up(a, r0=0, r1=h):
            return cv2.resize(a[crop], size_up, interpolation=cv2.INTER_LINEAR)[
                LOW // 2 + r0:LOW // 2 + r1, LOW // 2:LOW // 2 + w]
        X = Y = None
        if len(grows):
            r0, r1 = int(grows[0]), int(grows[-1]) + 1
            X = Xb[r0 - b0:r1 - b0]
            Y = Yb[r0 - b0:r1 - b0]
            lev = np.clip(up(lev_l, r0, r1), 0, F.MIP_LEVELS - 1)
            # one mip level per pixel, chosen with a random dither (no seams, no blending),
            # all levels in one atlas: a single remap
            L = (lev + E.dither_window(rng, r1 - r0, w)).astype(np.int8)
            np.minimum(L, F.MIP_LEVELS - 1, out=L)
            atlas, offs = F.field_atlas(scene.field_variant)
            scale = _MIP_SCALE[L]
            col0 = (np.clip(X, -F.CARPET_X - F.CLAMP, F.CARPET_X + F.CLAMP) + F.CARPET_X) * (1 / F.TEXEL)
            row0 = (F.CARPET_Y - np.clip(Y, -F.CARPET_Y - F.CLAMP, F.CARPET_Y + F.CLAMP)) * (1 / F.TEXEL)
            col0 *= scale
            col0 += (offs[:, 0] - 0.5)[L]
            row0 *= scale
            row0 += (offs[:, 1] - 0.5)[L]
            acc = cv2.remap(atlas, col0, row0, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                            borderValue=(0, 0, 0))
            g = cv2.transform(acc, self._ground_matrix(scene) * 255.0)
            light = up(light3_l * np.float32(1 / 255.0), r0, r1)
            if not clean:
                self._shadows(scene, view, light, X, Y, r0, w, lig)
            np.multiply(g, light, out=img[r0:r1])
        if len(wrows):
            a0, a1 = int(wrows[0]), int(wrows[-1]) + 1
            self._walls(scene, img, ground, a0, a1, dXl, dYl, dZl, o, up)
        obj = np.zeros((h, w), np.int16)
        # --- robots, goals (opaque), then nets (transparent), then the ball
        goals_seen = [_rect(view, gb, w, h) is not None for gb in _GOAL_BOXES]
        self._group([p for p in _GOALS if goals_seen[p.obj - 100]], view, img, depth, obj,
                    dX, dY, dZ, lig, max_px=60000)
        for robot in scene.robots:
            self._robot(robot, view, img, depth, obj, dX, dY, dZ, lig)
        for cl in scene.clutter:
            self._group(cl.prims, view, img, depth, obj, dX, dY, dZ, lig, max_px=20000)
        if scene.own is not None:       # our own legs, feet, chest, arms (never the head)
            self._own_body(scene, view, img, depth, obj, dX, dY, dZ, lig)
        for k, (P, A, B) in enumerate(_NETS):
            if not goals_seen[k // 4]:
                continue
            self._net(P, A, B, view, img, depth, dX, dY, dZ, o, lig, intr)
        gt, alpha = self._ball(scene, view, img, depth, obj, lig, exposure_time, intr)

        rgb, packed = E.apply(img, effects, rng)
        return Frame(rgb, packed, view.image_fields(), gt, effects.to_dict(), view, alpha,
                     scene.body if isinstance(scene.body, RobotState) else None, obj)

    # ------------------------------------------------------------------ parts
    def _own_body(self, scene, view, img, depth, obj, dX, dY, dZ, lig, max_px=5000):
        """Our own body: only built when one of its two bounding boxes is in view; all its
        ellipsoids (each with its own rotation) intersected at once on a coarse grid (it
        is close to the lens and out of focus anyway), nearest hit kept, shaded once."""
        h, w = depth.shape
        x, y, th = scene.robot_pose
        boxes = body_boxes(scene.body) @ rot_z(th).T + np.array([x, y, 0.0])
        if all(r is None for r in _rects(view, boxes, w, h)):
            return
        prims = own_body_prims(scene.body, scene.own, scene.robot_pose, view.t)
        rects = _rects(view, np.stack([p.corners() for p in prims]), w, h)
        live = [k for k, r in enumerate(rects) if r is not None]
        if not live:
            return
        prims = [prims[k] for k in live]
        r0 = min(rects[k][0] for k in live)
        r1 = max(rects[k][1] for k in live)
        c0 = min(rects[k][2] for k in live)
        c1 = max(rects[k][3] for k in live)
        s, DX, DY, DZ = _grid_rays(view, dX, dY, dZ, (r0, r1, c0, c1), max_px)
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
        col = self._shade(n, dd, alb, ks, float(o[2]) + tm * dd[:, 2], lig)
        oid = np.int16(prims[0].obj)
        if s == 1:
            _write_hits(img, depth, obj, (r0, r1, c0, c1), idx, col, tm, oid)
            return
        cg = np.zeros((gh * gw, 3), np.float32)
        cg[idx] = col
        dep = np.where(hit, tb, np.float32(np.inf)).reshape(gh, gw).astype(np.float32)
        self._composite_coarse(img, depth, obj, r0, r1, c0, c1, cg.reshape(gh, gw, 3), dep,
                               np.where(hit, oid, np.int16(0)).reshape(gh, gw), s)

    @staticmethod
    def _ground_matrix(scene) -> np.ndarray:
        """Texture channels (grass*(1-line), line, carpet) -> RGB (0..1)."""
        G = np.asarray(scene.grass_rgb, np.float64)
        L = np.asarray(scene.line_rgb, np.float64)
        Fl = np.asarray(scene.floor_rgb, np.float64)
        M = np.zeros((3, 4))
        M[:, 0] = G / 128
        M[:, 1] = L / 255
        M[:, 2] = -Fl / 255
        M[:, 3] = Fl
        return M.astype(np.float32)

    def _walls(self, scene, img, ground, a0, a1, dXl, dYl, dZl, o, up):
        """Hall walls: panorama coordinates on the coarse grid, upsampled, one remap."""
        WX, WY = scene.wall_x, scene.wall_y
        with np.errstate(divide="ignore", invalid="ignore"):
            tx = np.maximum((WX - o[0]) / dXl, (-WX - o[0]) / dXl)
            ty = np.maximum((WY - o[1]) / dYl, (-WY - o[1]) / dYl)
        t = np.minimum(tx, ty)
        xw = o[0] + t * dXl
        yw = o[1] + t * dYl
        zw = o[2] + t * dZl
        s = np.where(tx <= ty,
                     np.where(xw > 0, yw + WY, 3 * WY + 2 * WX - yw),
                     np.where(yw > 0, 2 * WY + WX - xw, 4 * WY + 3 * WX + xw))
        pano = H.hall_panorama(scene.hall_variant)
        # the hall is sampled at half resolution (it is far and blurred anyway) and
        # upsampled; the ground/wall boundary stays exact (full-resolution mask)
        w = ground.shape[1]
        q = LOW // 2
        n = (dXl.shape[1] * q, dXl.shape[0] * q)
        h0, h1 = a0 // 2, (a1 + 1) // 2

        def half(a):
            return cv2.resize(a.astype(np.float32), n, interpolation=cv2.INTER_LINEAR)[
                q // 2 + h0:q // 2 + h1, q // 2:q // 2 + w // 2]
        mx = half((scene.hall_offset + 200.0 - s) / H.PANO_TEXEL - 0.5)
        zh = half(zw)
        my = np.clip((H.PANO_HEIGHT - zh) / H.PANO_TEXEL - 0.5, 0, pano.shape[0] - 1)
        colh = cv2.remap(pano, mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_WRAP)
        col = cv2.resize(colh, (w, 2 * (h1 - h0)), interpolation=cv2.INTER_LINEAR)[a0 - 2 * h0:a1 - 2 * h0]
        tint = np.asarray(scene.lighting.tint, np.float32)
        sl = slice(a0, a1)
        wall = ~ground[sl]
        np.multiply(col, tint * np.float32(scene.hall_brightness / 255.0), out=img[sl],
                    where=wall[..., None])
        ceil = None
        if (zw > scene.wall_height).any():
            zf = cv2.resize(zh, (w, 2 * (h1 - h0)), interpolation=cv2.INTER_LINEAR)[a0 - 2 * h0:a1 - 2 * h0]
            ceil = (zf > scene.wall_height) & wall
        if ceil is not None and ceil.any():
            cz = np.clip((zf - scene.wall_height) / 3.0, 0, 1)
            ceil_col = np.asarray(scene.ceiling_rgb, np.float32) * tint * (1 - 0.5 * cz)[..., None]
            np.copyto(img[sl], ceil_col, where=ceil[..., None])

    def _shadows(self, scene, view, light, X, Y, r0, w, lig):
        h = light.shape[0]
        sun = lig.sun_dir
        off = -np.array(sun[:2]) / max(sun[2], 0.2)
        casters = []
        for r in scene.robots:
            c, a, b = r.footprint()
            casters.append((c + off * 0.08, a * 1.25, b * 1.25, lig.shadow_strength, r.theta))
        if scene.own is not None:
            x, y, th = scene.robot_pose
            c = np.array([x + 0.02 * math.cos(th), y + 0.02 * math.sin(th)])
            casters.append((c + off * 0.08, 0.175, 0.175, lig.shadow_strength, th))
        for cl in scene.clutter:
            if cl.kind not in ("disc", "board"):
                casters.append((np.array([cl.x, cl.y]) + off * 0.1, 0.7 * cl.radius, 0.7 * cl.radius,
                                lig.shadow_strength * 0.6, 0.0))
        if scene.ball is not None:
            bc = np.array([scene.ball.x, scene.ball.y])
            casters.append((bc, 0.03, 0.03, 0.7, 0.0))
            casters.append((bc + off * scene.ball.radius, 0.05, 0.05, lig.shadow_strength * 0.8, 0.0))
        shade = None
        for c, a, b, strength, th in casters:
            ext = 2.3 * max(a, b)
            pts = np.array([[c[0] + sx * ext, c[1] + sy * ext, 0.0] for sx in (-1, 1) for sy in (-1, 1)])
            rect = _rect(view, pts, w, h + r0)
            if rect is None:
                continue
            ra, rb, c0, c1 = rect
            ra, rb = max(ra - r0, 0), max(rb - r0, 0)
            if ra >= rb:
                continue
            # soft shadows are smooth: big ones are evaluated every 4th pixel and upsampled
            stp = 4 if (rb - ra) > 48 and (c1 - c0) > 48 else 1
            with np.errstate(invalid="ignore", over="ignore"):
                dx = X[ra:rb:stp, c0:c1:stp] - float(c[0])
                dy = Y[ra:rb:stp, c0:c1:stp] - float(c[1])
                ct, st = math.cos(th), math.sin(th)
                p1 = ct / a * dx + st / a * dy
                p2 = (-st / b) * dx + (ct / b) * dy
                q = p1 * p1 + p2 * p2
                f = 1 - strength * np.exp(-0.5 * q)
            if stp > 1:
                f = cv2.resize(np.nan_to_num(f, nan=1.0).astype(np.float32), (c1 - c0, rb - ra),
                               interpolation=cv2.INTER_LINEAR)
            if shade is None:
                shade = np.ones(light.shape[:2], np.float32)
            shade[ra:rb, c0:c1] *= f
        if shade is not None:
            light *= shade[..., None]

    def _robot(self, robot, view, img, depth, obj, dX, dY, dZ, lig, max_px=30000):
        """One robot: its ellipsoids (sharing the robot's rotation) are intersected in the
        robot's image box (a coarser grid when the box is large), nearest hit kept, then
        shaded once (deferred)."""
        h, w = depth.shape
        rect = _rect(view, robot.bounds(), w, h)
        if rect is None:
            return
        r0, r1, c0, c1 = rect
        Rb, C, S, alb_k, ks_k, head_k = robot.part_arrays()
        K = len(C)
        s, DX, DY, DZ = _grid_rays(view, dX, dY, dZ, (r0, r1, c0, c1), max_px)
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
        col = self._shade(n, dd, alb, ks_k[kk], float(o[2]) + tm * dd[:, 2], lig)
        if s == 1:
            _write_hits(img, depth, obj, (r0, r1, c0, c1), idx, col, tm, robot.obj)
            return
        cg = np.zeros((gh * gw, 3), np.float32)
        cg[idx] = col
        dep = np.where(hit, tbest, np.float32(np.inf))
        self._composite_coarse(img, depth, obj, r0, r1, c0, c1, cg.reshape(gh, gw, 3), dep,
                               np.where(hit, np.int16(robot.obj), np.int16(0)), s)

    @staticmethod
    def _composite_coarse(img, depth, obj, r0, r1, c0, c1, col, dep, ob, s):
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

    @staticmethod
    def _shade(n, dd, alb, ks, z, lig):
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

    def _group(self, prims, view, img, depth, obj, dX, dY, dZ, lig, max_px=12000):
        """Ray-cast a group of primitives (one robot, the goals) inside its bounding box;
        large boxes are cast on a coarser grid and upsampled."""
        h, w = depth.shape
        if not prims:
            return
        rects = _rects(view, np.stack([p.corners() for p in prims]), w, h)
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
            DX, DY, DZ = _dirs(view.R_f, ry, rz)
            col = np.zeros((hc, wc, 3), np.float32)
            dep = np.full((hc, wc), np.inf, np.float32)
            ob = np.zeros((hc, wc), np.int16)
        for p, pr in live:
            a0, a1 = (pr[0] - r0) // s, -(-(pr[1] - r0) // s)
            b0, b1 = (pr[2] - c0) // s, -(-(pr[3] - c0) // s)
            sl = (slice(a0, a1), slice(b0, b1))
            self._cast(p, o, DX[sl], DY[sl], DZ[sl], col[sl], dep[sl], ob[sl], lig)
        if s > 1:
            self._composite_coarse(img, depth, obj, r0, r1, c0, c1, col, dep, ob, s)

    @staticmethod
    def _cast(p, o, DX, DY, DZ, col, dep, ob, lig):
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

    def _net(self, P, A, B, view, img, depth, dX, dY, dZ, o, lig, intr):
        h, w = depth.shape
        pts = np.array([P, P + A, P + B, P + A + B])
        rect = _rect(view, pts, w, h)
        if rect is None:
            return
        r0, r1, c0, c1 = rect
        st = 2 if (r1 - r0) * (c1 - c0) > 20000 else 1      # big: every other pixel, upsampled
        sl = (slice(r0, r1, st), slice(c0, c1, st))
        n = [float(a) for a in np.cross(A, B)]
        P, A, B = [float(a) for a in P], [float(a) for a in A], [float(a) for a in B]
        DX, DY, DZ = dX[sl], dY[sl], dZ[sl]
        t = _ray_plane_t(DX, DY, DZ, n, sum((P[k] - o[k]) * n[k] for k in range(3)))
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

    def _ball(self, scene, view, img, depth, obj, lig, exposure_time, intr):
        w, h = intr.width, intr.height
        gt = {"ball_in_scene": scene.ball is not None, "ball_visible": False, "center": [-1.0, -1.0],
              "radius": 0.0, "bbox": [0.0, 0.0, 0.0, 0.0], "visibility": 0.0, "concealed": False,
              "ball_in_front": False, "visible_fraction": 0.0, "visible_pixels": 0.0}
        br, bv = scene.ball_robot()
        gt["ball_robot"] = [float(a) for a in br]
        gt["ball_velocity"] = [float(a) for a in bv]
        gt["robot_pose"] = [float(a) for a in scene.robot_pose]
        if scene.ball is None:
            return gt, None
        b = scene.ball
        R = b.radius
        c = b.centre
        cc = view.field_to_cam(c)
        dist = float(np.linalg.norm(cc))
        if cc[0] <= R * 1.05:
            gt["ball_in_front"] = False
            return gt, None
        gt["ball_in_front"] = True
        uv = view.project_cam(cc)
        gt["center"] = [float(uv[0]), float(uv[1])]
        gt["radius"] = float(intr.fx * R / math.sqrt(max(dist * dist - R * R, 1e-9)))
        # exact silhouette extents: project the circle where the line of sight touches the sphere
        ax = cc / dist
        e1 = np.cross(ax, [0.0, 0.0, 1.0])
        if np.linalg.norm(e1) < 1e-6:
            e1 = np.cross(ax, [0.0, 1.0, 0.0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(ax, e1)
        rt = R * math.sqrt(max(dist * dist - R * R, 0)) / dist
        ct = cc * (1 - R * R / (dist * dist))
        ang = np.linspace(0, 2 * np.pi, 72, endpoint=False)
        ring = ct + rt * (np.cos(ang)[:, None] * e1 + np.sin(ang)[:, None] * e2)
        ruv = view.project_cam(ring)
        gt["bbox"] = [float(ruv[:, 0].min()), float(ruv[:, 1].min()), float(ruv[:, 0].max()),
                      float(ruv[:, 1].max())]
        vel = np.array([b.vx, b.vy, 0.0])
        speed = float(np.linalg.norm(vel))
        # sample pattern: stratified sub-pixel offsets, times spread over the exposure
        motion_px = speed * exposure_time * intr.fx / max(cc[0], 0.05)
        if motion_px < 1.0:
            ns = 4
        else:
            ns = int(min(12 if gt["radius"] < 12 else 8, 4 + 2 * math.ceil(motion_px)))
        pad = int(math.ceil(motion_px / 2)) + 2
        u0 = int(math.floor(gt["bbox"][0])) - pad
        u1 = int(math.ceil(gt["bbox"][2])) + pad
        v0 = int(math.floor(gt["bbox"][1])) - pad
        v1 = int(math.ceil(gt["bbox"][3])) + pad
        if (u1 - u0) * (v1 - v0) > 700 * 700:
            return gt, None
        uu = np.arange(u0, u1, dtype=np.float64)
        vv = np.arange(v0, v1, dtype=np.float64)
        inside = ((uu >= 0) & (uu < w))[None, :] & ((vv >= 0) & (vv < h))[:, None]
        ui = np.clip(uu.astype(np.int64), 0, w - 1)
        vi = np.clip(vv.astype(np.int64), 0, h - 1)
        dep = depth[np.ix_(vi, ui)]
        objs = obj[np.ix_(vi, ui)]
        o = view.t_f
        omega = np.cross([0.0, 0.0, 1.0], vel) / R
        wnorm = float(np.linalg.norm(omega))
        sun = lig.sun_dir
        shape = (len(vv), len(uu))
        cover_all = np.zeros(shape, np.float32)
        cover_vis = np.zeros(shape, np.float32)
        hidden = np.zeros(shape, np.float32)
        col_acc = np.zeros(shape + (3,), np.float32)
        # rays of the pixel corners (u0 + i, v0 + j); a sub-pixel offset is linear in them
        Rf = view.R_f
        ry = -(uu - intr.cx) / intr.fx
        rz = -(vv - intr.cy) / intr.fy
        du = Rf[:, 1] * (-1.0 / intr.fx)
        dv = Rf[:, 2] * (-1.0 / intr.fy)
        D0 = [(Rf[k, 0] + Rf[k, 1] * ry[None, :] + Rf[k, 2] * rz[:, None]).astype(np.float32)
              for k in range(3)]
        g = int(math.ceil(math.sqrt(ns)))
        rng_off = np.random.default_rng(ns)   # fixed stratified jitter
        jit = rng_off.random((ns, 2)) if ns > 4 else np.full((ns, 2), 0.5)
        sunf = sun.astype(np.float32)
        tint = np.asarray(lig.tint, np.float32)

        def shade_ball(n, dvis, Rs):
            black = ball_pattern(n @ Rs.astype(np.float32))
            alb = np.where(black, np.float32(b.black), np.float32(b.white))
            lam = np.maximum(n @ sunf, 0)
            vdir = -dvis / np.linalg.norm(dvis, axis=1, keepdims=True)
            hv = sunf + vdir
            hv /= np.linalg.norm(hv, axis=1, keepdims=True)
            spec = 0.25 * np.maximum((n * hv).sum(1), 0) ** 25
            ao = 0.6 + 0.4 * np.clip(n[:, 2] + 0.6, 0, 1)
            sh = (lig.ambient * ao + lig.diffuse * lam) * lig.brightness
            return (alb * sh)[:, None] * tint + spec[:, None]

        # a big static ball is shaded once per pixel (coverage still from every sample)
        shared = speed == 0 and gt["radius"] > 12
        for s in range(ns):
            ox = ((s % g) + jit[s, 0]) / g
            oy = (((s // g) % g) + jit[s, 1]) / g
            tau = ((s + 0.5) / ns - 0.5) * exposure_time if speed > 0 else 0.0
            cs = c + vel * tau
            Rs = axis_angle(omega, wnorm * tau) @ b.rotation if wnorm > 0 else b.rotation
            d = [D0[k] + np.float32(ox * du[k] + oy * dv[k]) for k in range(3)]
            oc = [float(x) for x in (o - cs)]
            bq = d[0] * oc[0] + d[1] * oc[1] + d[2] * oc[2]
            aq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
            cq = oc[0] ** 2 + oc[1] ** 2 + oc[2] ** 2 - R * R
            disc = bq * bq - aq * cq
            hit = disc >= 0
            t = (-bq - np.sqrt(np.maximum(disc, 0))) / aq
            hit &= t > 0
            front = t < dep
            vis = hit & inside & front
            cover_all += hit
            cover_vis += vis
            hidden += hit & inside & ~front & (objs > 0)
            if not shared and vis.any():
                tv = t[vis]
                dvis = np.stack([d[0][vis], d[1][vis], d[2][vis]], 1)
                n = (dvis * tv[:, None] - np.asarray(cs - o, np.float32)) * np.float32(1.0 / R)
                col_acc[vis] += shade_ball(n, dvis, Rs)
        if shared and cover_vis.any():
            m = cover_vis > 0
            d = [(D0[k] + np.float32(0.5 * du[k] + 0.5 * dv[k]))[m] for k in range(3)]
            dvis = np.stack(d, 1)
            oc = np.asarray(o - c, np.float32)
            bq = dvis @ oc
            aq = (dvis * dvis).sum(1)
            disc = bq * bq - aq * float(oc @ oc - R * R)
            t = (-bq - np.sqrt(np.maximum(disc, 0))) / aq   # closest approach on a miss
            n = dvis * t[:, None] + oc
            n /= np.linalg.norm(n, axis=1, keepdims=True)
            col_acc[m] = shade_ball(n.astype(np.float32), dvis, b.rotation) * cover_vis[m][:, None]
        total = cover_all.sum() / ns
        visible = cover_vis.sum() / ns
        alpha = cover_vis / ns
        # composite into the image (in-image part)
        iu0, iu1 = max(u0, 0), min(u1, w)
        iv0, iv1 = max(v0, 0), min(v1, h)
        full_alpha = np.zeros((h, w), np.float32)
        if iu0 < iu1 and iv0 < iv1:
            a = alpha[iv0 - v0:iv1 - v0, iu0 - u0:iu1 - u0].astype(np.float32)
            cpre = (col_acc[iv0 - v0:iv1 - v0, iu0 - u0:iu1 - u0] / ns).astype(np.float32)
            sub = img[iv0:iv1, iu0:iu1]
            img[iv0:iv1, iu0:iu1] = sub * (1 - a[..., None]) + cpre
            full_alpha[iv0:iv1, iu0:iu1] = a
        frac = visible / total if total > 0 else 0.0
        gt["visible_fraction"] = float(frac)
        gt["visible_pixels"] = float(visible)
        gt["ball_visible"] = bool(visible >= 1.0)
        q = round(frac * 4) / 4
        if gt["ball_visible"] and q == 0:
            q = 0.25
        gt["visibility"] = float(q) if gt["ball_visible"] else 0.0
        gt["concealed"] = bool(hidden.sum() / ns >= 1.0)
        return gt, full_alpha


def warm_up() -> None:
    """Build every cached texture (field variants, hall panoramas, noise bank) now."""
    for v in range(F.N_FIELD_VARIANTS):
        F.field_atlas(v)
        F.hue_map(v)
    for v in range(H.N_HALL_VARIANTS):
        H.hall_panorama(v)
    E.noise_bank()
    E.dither_window(np.random.default_rng(0), 1, 1)
