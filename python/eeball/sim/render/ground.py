"""The ground and the hall: one vectorised ray cast per pixel onto the ground plane plus one
cv2.remap into the pre-rendered field textures (a mip level per pixel), light pools and the grass
hue on a coarse grid, soft shadows of everything standing on the field, and the hall's walls
and ceiling from its panorama."""
from __future__ import annotations

import math

import cv2
import numpy as np

from .. import effects as E
from .. import field as F
from .. import hall as H
from ..camera import CameraView
from ..scene import Scene
from .rays import LOW, field_dirs, image_rect, pixel_grid

_MIP_SCALE = np.array([1.0 / (1 << k) for k in range(F.MIP_LEVELS)], np.float32)


def draw_ground(scene: Scene, view: CameraView, rng: np.random.Generator, clean: bool, o, dX, dY, dZ):
    """-> (img (H, W, 3) float32 linear colour, depth (H, W) float32): the ground plane and the hall
    behind it; o: the camera's position, dX, dY, dZ: the per-pixel ray directions."""
    intr = view.intr
    w, h = intr.width, intr.height
    ry, rz, ryl, rzl = pixel_grid(intr)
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
    dXl, dYl, dZl = field_dirs(view.R_f, ryl, rzl)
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
        g = cv2.transform(acc, ground_matrix(scene) * 255.0)
        light = up(light3_l * np.float32(1 / 255.0), r0, r1)
        if not clean:
            apply_shadows(scene, view, light, X, Y, r0, w, lig)
        np.multiply(g, light, out=img[r0:r1])
    if len(wrows):
        a0, a1 = int(wrows[0]), int(wrows[-1]) + 1
        draw_walls(scene, img, ground, a0, a1, dXl, dYl, dZl, o, up)
    return img, depth


def ground_matrix(scene) -> np.ndarray:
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


def draw_walls(scene, img, ground, a0, a1, dXl, dYl, dZl, o, up):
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


def apply_shadows(scene, view, light, X, Y, r0, w, lig):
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
        rect = image_rect(view, pts, w, h + r0)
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
