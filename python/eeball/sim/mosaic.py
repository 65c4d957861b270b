#!/usr/bin/env python3
"""Generate the simulator page's images (docs/img/): a mosaic of random frames, the same
frames with their ground truth drawn in, and a strip that shows what each imaging
effect does.

  eeball-sim-mosaic [--seed S] [--count 12] [--out docs/img] [--hard-cases-only]

sim_hard_cases.jpg shows the real-hall hard cases (own body, clutter beside the field,
dark/over-exposed/colour-cast/blurred frames).
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import cv2
import numpy as np

from eeball import paths, sim
from eeball.sim import effects as E
from eeball.sim import yuv
from eeball.sim.camera import CAMERA_BOTTOM, CAMERA_TOP, BodyPose
from eeball.sim.objects import Robot, random_rotation
from eeball.sim.render import Renderer
from eeball.sim.scene import Ball, Scene, sample_environment

TILE = (320, 240)
JPEG = [cv2.IMWRITE_JPEG_QUALITY, 92]


def label(img, text, org=(6, 16), scale=0.45):
    cv2.putText(img, text, org, cv2.FONT_HERSHEY_SIMPLEX, scale, (0, 0, 0), 3, cv2.LINE_AA)
    cv2.putText(img, text, org, cv2.FONT_HERSHEY_SIMPLEX, scale, (255, 255, 90), 1, cv2.LINE_AA)


def draw_gt(tile, f, gt):
    s = tile.shape[1] / f["width"]
    if gt.get("ball_in_front") and gt["ball_in_scene"]:
        x0, y0, x1, y1 = [v * s for v in gt["bbox"]]
        col = (255, 60, 255) if gt["ball_visible"] else (120, 120, 120)
        cv2.rectangle(tile, (int(x0), int(y0)), (int(x1), int(y1)), col, 1, cv2.LINE_AA)
        cx, cy = gt["center"][0] * s, gt["center"][1] * s
        cv2.drawMarker(tile, (int(cx), int(cy)), col, cv2.MARKER_CROSS, 8, 1)
        if gt["ball_visible"]:
            label(tile, f"vis {gt['visibility']:.2f}{' concealed' if gt['concealed'] else ''}",
                  (int(min(max(x0, 2), tile.shape[1] - 130)), int(min(max(y1 + 14, 30), tile.shape[0] - 4))),
                  0.4)


def mosaic(seed: int, count: int, out: Path):
    tiles, gts = [], []
    rng = np.random.default_rng(seed)
    for i in range(count):
        cam = CAMERA_TOP if rng.random() < 0.6 else CAMERA_BOTTOM
        rgb, f, gt = sim.render_frame(seed, i, cam)
        t = cv2.resize(rgb, TILE, interpolation=cv2.INTER_AREA if cam == CAMERA_TOP else cv2.INTER_LINEAR)
        tiles.append(t.copy())
        draw_gt(t, f, gt)
        label(t, f"#{i} {'top 640x480' if cam == CAMERA_TOP else 'bottom 320x240'}")
        gts.append(t)
    cols = 4 if count % 4 == 0 else 3
    rows = math.ceil(count / cols)

    def grid(ts):
        blank = np.zeros_like(ts[0])
        ts = ts + [blank] * (rows * cols - len(ts))
        return np.vstack([np.hstack(ts[r * cols:(r + 1) * cols]) for r in range(rows)])
    cv2.imwrite(str(out / "sim_mosaic.jpg"), cv2.cvtColor(grid(tiles), cv2.COLOR_RGB2BGR), JPEG)
    cv2.imwrite(str(out / "sim_ground_truth.jpg"), cv2.cvtColor(grid(gts), cv2.COLOR_RGB2BGR), JPEG)


def demo_scene(seed: int) -> Scene:
    rng = np.random.default_rng([seed, 5])
    s = Scene(robot_pose=(1.6, -0.6, 0.25), body=BodyPose(head_pitch=math.radians(14.0)))
    sample_environment(rng, s)
    s.lighting.spots = [(3.0, 0.0, 1.5, 0.3)]
    c, sn = math.cos(0.25), math.sin(0.25)

    def at(x, y):
        return 1.6 + c * x - sn * y, -0.6 + sn * x + c * y
    s.ball = Ball(*at(1.25, 0.05))
    s.ball.rotation = random_rotation(rng)
    s.robots = [Robot(*at(1.55, 0.32), 2.8, "red", 1), Robot(*at(2.6, -0.7), 3.5, "blue", 2),
                Robot(*at(3.3, 0.9), 2.0, "red", 3)]
    return s


def effects_strip(seed: int, out: Path):
    r = Renderer()
    s = demo_scene(seed)
    base = dict(lens_sigma=0.0, vignette=0.0, noise_y=0.0, noise_c=0.0)
    panels = [
        ("ray-cast render, no effects", None, dict(clean=True)),
        ("+ shadows, light pools", {}, {}),
        ("lens blur (sigma 1.0 px)", dict(lens_sigma=1.0), {}),
        ("head-motion blur (8 px)", dict(motion_len=8.0, motion_angle=0.3), {}),
        ("rolling ball (3 m/s, 25 ms)", {}, dict(rolling=True)),
        ("vignetting + gradient", dict(vignette=0.45, gradient=0.25, gradient_angle=0.5), {}),
        ("exposure x1.5, warm white balance", dict(exposure=1.5, wb=(1.15, 1.0, 0.85)), {}),
        ("exposure x0.6, low saturation", dict(exposure=0.6, saturation=0.6, gamma=1.15), {}),
        ("sensor noise (Y 5, chroma 3)", dict(noise_y=5.0, noise_shot=3.0, noise_c=3.0), {}),
        ("JPEG quality 25", dict(jpeg_quality=25), {}),
        ("all effects, random draw", "random", {}),
    ]
    full, crops = [], []
    for name, eff, opt in panels:
        sc = s
        if opt.get("rolling"):
            sc = demo_scene(seed)
            sc.ball.vx, sc.ball.vy = 0.8, 2.9
        rng = np.random.default_rng(3)
        if opt.get("clean"):
            f = r.render(sc, CAMERA_TOP, rng, clean=True)
        elif eff == "random":
            f = r.render(sc, CAMERA_TOP, rng)
        else:
            p = E.EffectParams(**{**base, **eff})
            f = r.render(sc, CAMERA_TOP, rng, effects=p,
                         exposure_time=0.025 if opt.get("rolling") else 0.0)
        img = f.rgb
        cx, cy = f.gt["center"]
        x0 = int(np.clip(cx - 80, 0, 640 - 160))
        y0 = int(np.clip(cy - 60, 0, 480 - 120))
        crop = cv2.resize(img[y0:y0 + 120, x0:x0 + 160], TILE, interpolation=cv2.INTER_NEAREST)
        t = cv2.resize(img, TILE, interpolation=cv2.INTER_AREA)
        label(t, name)
        label(crop, "zoom x2")
        full.append(t)
        crops.append(crop)
    # YUYV chroma: show the chroma of a zoomed crop before / after 4:2:2
    f = r.render(s, CAMERA_TOP, np.random.default_rng(3), clean=True)
    jersey = s.robots[0]
    cx, cy = f.view.project_field(np.array([jersey.x, jersey.y, 0.37]))
    x0, y0 = int(np.clip(cx - 40, 0, 560)), int(np.clip(cy - 30, 0, 420))
    yuv_full = cv2.cvtColor(f.rgb, yuv.ENCODE)
    t = cv2.resize(f.rgb[y0:y0 + 60, x0:x0 + 80], TILE, interpolation=cv2.INTER_NEAREST)
    label(t, "YUYV 4:2:2 as delivered (x4)")
    chroma = yuv_full[y0:y0 + 60, x0:x0 + 80, 2]
    c2 = cv2.cvtColor(cv2.resize(chroma, TILE, interpolation=cv2.INTER_NEAREST), cv2.COLOR_GRAY2RGB)
    label(c2, "its V: one value per pixel pair")
    full.append(t)
    crops.append(c2)
    rows = []
    for k in range(0, len(full), 2):
        pair = full[k:k + 2] + [np.zeros_like(full[0])] * (2 - len(full[k:k + 2]))
        cp = crops[k:k + 2] + [np.zeros_like(full[0])] * (2 - len(crops[k:k + 2]))
        rows.append(np.hstack([pair[0], cp[0], pair[1], cp[1]]))
    cv2.imwrite(str(out / "sim_effects.jpg"), cv2.cvtColor(np.vstack(rows), cv2.COLOR_RGB2BGR), JPEG)


def hard_cases(seed: int, out: Path):
    """docs/img/sim_hard_cases.jpg: the real-hall hard cases, one per tile, ground truth drawn."""
    from eeball.sim.clutter import make_clutter
    r = Renderer()
    tiles = []

    def scene(pose, pitch, yaw=0.0, k=0):
        rng = np.random.default_rng([seed, 7, k])
        s = Scene(robot_pose=pose, body=BodyPose(head_pitch=math.radians(pitch), head_yaw=math.radians(yaw)))
        sample_environment(rng, s)
        s.lighting.brightness = max(s.lighting.brightness, 0.95)
        return s, rng

    def at(pose, x, y):
        c, sn = math.cos(pose[2]), math.sin(pose[2])
        return pose[0] + c * x - sn * y, pose[1] + sn * x + c * y

    def shot(s, cam, text, eff=None, k=0):
        rng = np.random.default_rng([seed, 8, k])
        p = None if eff is None else E.EffectParams(**{**dict(lens_sigma=0.5, noise_y=1.5, noise_c=1.0), **eff})
        f = r.render(s, cam, rng, effects=p, exposure_time=0.0)
        t = cv2.resize(f.rgb, TILE, interpolation=cv2.INTER_AREA if cam == CAMERA_TOP else cv2.INTER_LINEAR)
        draw_gt(t, f.fields, f.gt)
        label(t, text)
        tiles.append(t)

    P = (0.5, -1.0, 0.3)
    s, rng = scene(P, 29.0, 0.0, 1)
    s.ball = Ball(*at(P, 0.22, 0.04))
    s.ball.rotation = random_rotation(rng)
    shot(s, CAMERA_BOTTOM, "own knees/feet, bottom cam, pitch 29", {}, k=1)
    s, rng = scene(P, 29.0, 40.0, 2)
    s.ball = Ball(*at(P, 0.1, 0.2))
    s.ball.rotation = random_rotation(rng)
    shot(s, CAMERA_BOTTOM, "own arm/leg hides the ball, yaw 40", {}, k=2)
    s, rng = scene(P, 22.0, -35.0, 3)
    s.ball = Ball(*at(P, 0.26, -0.18))
    s.ball.rotation = random_rotation(rng)
    s.robots = [Robot(*at(P, 0.42, -0.42), 2.3, "red", 1)]
    shot(s, CAMERA_BOTTOM, "own legs beside the ball, yaw -35", {}, k=3)
    # beside the touch line: bag, chair, shoes, board with logos
    P2 = (1.0, -2.2, -math.pi / 2 + 0.1)
    s, rng = scene(P2, 8.0, 0.0, 4)
    for kk, (kind, x, y, yaw) in enumerate([("bag", 1.55, -0.55, 0.4), ("chair", 2.1, 0.7, 1.0),
                                            ("shoes", 1.25, 0.15, 0.2), ("board", 2.3, -0.4, 0.0),
                                            ("bin", 2.2, -1.3, 0.0)]):
        fx, fy = at(P2, x, y)
        if kind == "board":
            yaw = math.pi / 2
        s.clutter.append(make_clutter(kind, fx, fy, yaw, rng, 200 + kk))
    s.ball = Ball(*at(P2, 0.9, -0.2))
    s.ball.rotation = random_rotation(rng)
    shot(s, CAMERA_TOP, "bag, chair, shoes, logo board, bin", {}, k=4)
    # dark round objects on the floor near the line
    P3 = (-2.0, 2.4, math.pi / 2 - 0.2)
    s, rng = scene(P3, 18.0, 0.0, 5)
    for kk, (x, y) in enumerate([(0.95, -0.1), (1.4, 0.55), (1.05, 0.9)]):
        s.clutter.append(make_clutter("disc", *at(P3, x, y), 0.0, rng, 200 + kk))
    s.ball = Ball(*at(P3, 0.7, -0.35))
    s.ball.rotation = random_rotation(rng)
    shot(s, CAMERA_TOP, "dark discs on the floor by the line", {}, k=5)
    # imaging: dark hall + under-exposure, over-exposure + colour cast, long blur + noise
    s = demo_scene(seed)
    s.lighting.brightness *= 0.55
    shot(s, CAMERA_TOP, "dark hall, exposure x0.45", dict(exposure=0.45, noise_y=4.0, noise_c=2.5), k=6)
    s = demo_scene(seed)
    shot(s, CAMERA_TOP, "exposure x1.7, colour cast", dict(exposure=1.7, wb=(0.75, 1.05, 1.35)), k=7)
    shot(demo_scene(seed), CAMERA_TOP, "head-motion blur 16 px + noise 8",
         dict(motion_len=16.0, motion_angle=2.4, noise_y=8.0, noise_shot=5.0, noise_c=5.0), k=8)
    grid = np.vstack([np.hstack(tiles[i:i + 4]) for i in range(0, 8, 4)])
    cv2.imwrite(str(out / "sim_hard_cases.jpg"), cv2.cvtColor(grid, cv2.COLOR_RGB2BGR), JPEG)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--count", type=int, default=12)
    ap.add_argument("--out", default=str(paths.root() / "docs" / "img"))
    ap.add_argument("--hard-cases-only", action="store_true",
                    help="write only sim_hard_cases.jpg (the real-hall hard cases)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    hard_cases(args.seed, out)
    if args.hard_cases_only:
        print(f"wrote {out}/sim_hard_cases.jpg")
        return 0
    mosaic(args.seed, args.count, out)
    effects_strip(args.seed, out)
    print(f"wrote {out}/sim_mosaic.jpg, sim_ground_truth.jpg, sim_effects.jpg, sim_hard_cases.jpg")
    return 0


if __name__ == "__main__":
    sys.exit(main())
