"""NAO V6 camera model: intrinsics, the kinematic chain to the cameras, projection.

Conventions (messages/image_t.lcm):
  robot ground frame: origin on the ground below the torso, x forward, y left, z up;
  camera frame: x along the optical axis, y left, z up;
  u = cx - fx * y / x,  v = cy - fy * z / x;  pixel (i, j) covers [i, i+1) x [j, j+1);
  pose: p_robot = R @ p_cam + t.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .kinematics import RobotState, camera_to_ground

CAMERA_TOP = 0
CAMERA_BOTTOM = 1
CAMERA_NAMES = {CAMERA_TOP: "top", CAMERA_BOTTOM: "bottom"}

# NAO V6 kinematics (metres, radians), from the Aldebaran documentation.
NECK_OFFSET_Z = 0.1265                      # torso -> neck (head yaw joint)
TOP_CAMERA_OFFSET = (0.05871, 0.0, 0.06364)  # head -> top camera
TOP_CAMERA_TILT = math.radians(1.2)
BOTTOM_CAMERA_OFFSET = (0.05071, 0.0, 0.01774)
BOTTOM_CAMERA_TILT = math.radians(39.7)
HEAD_PITCH_RANGE = (math.radians(-38.5), math.radians(29.5))  # positive looks down
HEAD_YAW_RANGE = (math.radians(-119.5), math.radians(119.5))

DEFAULT_HFOV = math.radians(56.3)
DEFAULT_VFOV = math.radians(43.7)


def rot_x(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a: float) -> np.ndarray:
    """Rotation about y (left); a positive angle tilts the x axis downwards."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


@dataclass(frozen=True)
class Intrinsics:
    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @staticmethod
    def from_fov(width: int, height: int, hfov: float = DEFAULT_HFOV,
                 vfov: float = DEFAULT_VFOV, cx: float | None = None,
                 cy: float | None = None) -> "Intrinsics":
        return Intrinsics(width, height, (width / 2) / math.tan(hfov / 2),
                          (height / 2) / math.tan(vfov / 2),
                          width / 2 if cx is None else cx, height / 2 if cy is None else cy)


def default_intrinsics(camera: int) -> Intrinsics:
    if camera == CAMERA_TOP:
        return Intrinsics.from_fov(640, 480)
    return Intrinsics.from_fov(320, 240)


@dataclass
class BodyPose:
    """The robot's posture: what the camera pose is computed from."""
    torso_height: float = 0.31   # torso origin above the ground (m)
    torso_pitch: float = 0.0     # forward lean (rad, positive = forward/down)
    torso_roll: float = 0.0      # sideways sway (rad)
    torso_dx: float = 0.0        # torso offset over the ground origin (m), sway
    torso_dy: float = 0.0
    head_yaw: float = 0.0
    head_pitch: float = 0.0      # positive looks down
    walking: bool = False

    def to_dict(self) -> dict:
        return {k: (float(v) if not isinstance(v, bool) else v) for k, v in self.__dict__.items()}


def head_to_robot(body: BodyPose) -> tuple[np.ndarray, np.ndarray]:
    """Rotation and translation of the head frame (after yaw and pitch) in the robot frame."""
    r_torso = rot_x(body.torso_roll) @ rot_y(body.torso_pitch)
    t_torso = np.array([body.torso_dx, body.torso_dy, body.torso_height])
    r_head = r_torso @ rot_z(body.head_yaw) @ rot_y(body.head_pitch)
    t_head = t_torso + r_torso @ np.array([0.0, 0.0, NECK_OFFSET_Z])
    return r_head, t_head


def camera_to_robot(body, camera: int) -> tuple[np.ndarray, np.ndarray]:
    """Camera-to-robot pose (R, t): p_robot = R @ p_cam + t. ``body`` is a BodyPose (the random
    scenes) or a kinematics.RobotState (the scenarios: the NAO V6 chain of NaoKinematics.h)."""
    if isinstance(body, RobotState):
        return camera_to_ground(body, camera)
    r_head, t_head = head_to_robot(body)
    if camera == CAMERA_TOP:
        off, tilt = TOP_CAMERA_OFFSET, TOP_CAMERA_TILT
    else:
        off, tilt = BOTTOM_CAMERA_OFFSET, BOTTOM_CAMERA_TILT
    r = r_head @ rot_y(tilt)
    t = t_head + r_head @ np.asarray(off)
    return r, t


@dataclass
class CameraView:
    """One camera of one frame: intrinsics and the camera-to-robot and camera-to-field poses."""
    camera: int
    intr: Intrinsics
    R: np.ndarray            # camera -> robot
    t: np.ndarray
    robot_pose: tuple        # (x, y, theta) of the robot on the field
    R_f: np.ndarray = field(init=False)   # camera -> field
    t_f: np.ndarray = field(init=False)

    def __post_init__(self):
        x, y, th = self.robot_pose
        rz = rot_z(th)
        self.R_f = rz @ self.R
        self.t_f = rz @ self.t + np.array([x, y, 0.0])

    # --- projection -------------------------------------------------------------
    def robot_to_cam(self, p: np.ndarray) -> np.ndarray:
        return (np.asarray(p, float) - self.t) @ self.R     # R^T (p - t), row vectors

    def field_to_cam(self, p: np.ndarray) -> np.ndarray:
        return (np.asarray(p, float) - self.t_f) @ self.R_f

    def project_cam(self, pc: np.ndarray) -> np.ndarray:
        """Camera-frame points (..., 3) -> pixels (..., 2); undefined for x <= 0."""
        pc = np.asarray(pc, float)
        i = self.intr
        x = pc[..., 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            u = i.cx - i.fx * pc[..., 1] / x
            v = i.cy - i.fy * pc[..., 2] / x
        return np.stack([u, v], -1)

    def project_robot(self, p: np.ndarray) -> np.ndarray:
        return self.project_cam(self.robot_to_cam(p))

    def project_field(self, p: np.ndarray) -> np.ndarray:
        return self.project_cam(self.field_to_cam(p))

    def pixel_ray_cam(self, u, v) -> np.ndarray:
        """Unnormalised camera-frame ray (1, y, z) through image point (u, v)."""
        i = self.intr
        u = np.asarray(u, float)
        v = np.asarray(v, float)
        return np.stack([np.ones_like(u + v), -(u - i.cx) / i.fx, -(v - i.cy) / i.fy], -1)

    def pixel_to_ground_robot(self, u, v) -> np.ndarray:
        """Where the ray through (u, v) meets the ground, robot frame; NaN above the horizon."""
        d = self.pixel_ray_cam(u, v) @ self.R.T
        with np.errstate(divide="ignore", invalid="ignore"):
            s = -self.t[2] / d[..., 2]
        s = np.where(s > 0, s, np.nan)
        return self.t + s[..., None] * d

    def image_fields(self) -> dict:
        i = self.intr
        return {"camera": int(self.camera), "width": int(i.width), "height": int(i.height),
                "fx": float(i.fx), "fy": float(i.fy), "cx": float(i.cx), "cy": float(i.cy),
                "rotation": [float(a) for a in self.R.reshape(-1)],
                "translation": [float(a) for a in self.t]}


def make_view(body, camera: int, robot_pose=(0.0, 0.0, 0.0),
              intr: Intrinsics | None = None) -> CameraView:
    r, t = camera_to_robot(body, camera)
    return CameraView(camera, intr or default_intrinsics(camera), r, t, tuple(robot_pose))


def sample_body(rng: np.random.Generator, walking: bool | None = None) -> BodyPose:
    """A plausible posture: standing or walking height, body sway, head yaw/pitch."""
    if walking is None:
        walking = bool(rng.random() < 0.5)
    if walking:
        th = rng.uniform(0.255, 0.295)
        pitch = math.radians(rng.uniform(1.0, 8.0))
        roll = math.radians(rng.normal(0.0, 2.0))
        dx, dy = rng.normal(0, 0.01), rng.normal(0, 0.015)
    else:
        th = rng.uniform(0.30, 0.335)
        pitch = math.radians(rng.uniform(-1.0, 3.0))
        roll = math.radians(rng.normal(0.0, 0.7))
        dx, dy = rng.normal(0, 0.004), rng.normal(0, 0.004)
    r = rng.random()
    if r < 0.75:
        hp = rng.uniform(-12.0, 29.0)
    else:
        hp = rng.uniform(-38.0, 29.0)
    hy = rng.normal(0.0, 35.0) if rng.random() < 0.8 else rng.uniform(-110.0, 110.0)
    hy = float(np.clip(hy, -119.0, 119.0))
    return BodyPose(th, pitch, roll, dx, dy, math.radians(hy), math.radians(hp), walking)
