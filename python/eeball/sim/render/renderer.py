"""The renderer: ground and hall by one vectorised ray cast per pixel plus cv2.remap
into pre-rendered textures; robots, goals, nets and the ball ray-cast only inside
their image bounding boxes; ground truth from the same ray casts. Each part is a module
of this package: rays (shared ray grids and boxes), ground, robots, props (goals, clutter,
nets) and ball."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import effects as E
from ..camera import CameraView, Intrinsics, default_intrinsics, make_view
from ..kinematics import RobotState
from ..scene import Scene
from .ball import draw_ball
from .ground import draw_ground
from .props import GOAL_BOXES, GOALS, NETS, draw_group, draw_net
from .rays import field_dirs, image_rect, pixel_grid
from .robots import draw_own_body, draw_robot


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
        ry, rz, _, _ = pixel_grid(intr)
        o = [float(a) for a in view.t_f]
        dX, dY, dZ = field_dirs(view.R_f, ry, rz)
        lig = scene.lighting

        img, depth = draw_ground(scene, view, rng, clean, o, dX, dY, dZ)
        obj = np.zeros((h, w), np.int16)
        # --- robots, goals (opaque), then nets (transparent), then the ball
        goals_seen = [image_rect(view, gb, w, h) is not None for gb in GOAL_BOXES]
        draw_group([p for p in GOALS if goals_seen[p.obj - 100]], view, img, depth, obj,
                    dX, dY, dZ, lig, max_px=60000)
        for robot in scene.robots:
            draw_robot(robot, view, img, depth, obj, dX, dY, dZ, lig)
        for cl in scene.clutter:
            draw_group(cl.prims, view, img, depth, obj, dX, dY, dZ, lig, max_px=20000)
        if scene.own is not None:       # our own legs, feet, chest, arms (never the head)
            draw_own_body(scene, view, img, depth, obj, dX, dY, dZ, lig)
        for k, (P, A, B) in enumerate(NETS):
            if not goals_seen[k // 4]:
                continue
            draw_net(P, A, B, view, img, depth, dX, dY, dZ, o, lig, intr)
        gt, alpha = draw_ball(scene, view, img, depth, obj, lig, exposure_time, intr)

        rgb, packed = E.apply(img, effects, rng)
        return Frame(rgb, packed, view.image_fields(), gt, effects.to_dict(), view, alpha,
                     scene.body if isinstance(scene.body, RobotState) else None, obj)
