"""The ball: exact silhouette and ground truth (centre, radius, box, visibility, concealment),
then a stratified, motion-blurred ray cast of the sphere against the depth of everything drawn
before it, composited with its coverage."""
from __future__ import annotations

import math

import numpy as np

from ..objects import axis_angle, ball_pattern


def draw_ball(scene, view, img, depth, obj, lig, exposure_time, intr):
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
