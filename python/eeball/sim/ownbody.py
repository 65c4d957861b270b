"""The robot's own body as the cameras see it: feet, shins, knees, thighs, hip, torso,
chest, shoulders and arms (never the neck or the head: the cameras sit inside the head).

The parts are placed from the same posture the camera pose is computed from: a
``camera.BodyPose`` (random scenes: torso height, lean, sway; the legs found by two-link
inverse kinematics with the NAO V6 thigh/tibia lengths, the feet flat on the ground) or a
``kinematics.RobotState`` (scenarios: the leg chain of NaoKinematics.h joint by joint, so a
swing foot is lifted). Parts are ellipsoids (``objects.Prim``), each with its own rotation,
ray-cast by the renderer like any other object (object id ``OWN_OBJ``: a ball behind them is
``concealed``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import kinematics as K
from .camera import BodyPose, rot_x, rot_y, rot_z
from .objects import JERSEY_COLOURS, Prim

OWN_OBJ = 90
THIGH, TIBIA = K.NAO_V6.thigh_length, K.NAO_V6.tibia_length
HIP_Y, HIP_Z, FOOT_H = K.NAO_V6.hip_offset_y, K.NAO_V6.hip_offset_z, K.NAO_V6.foot_height


@dataclass
class OwnBody:
    """Appearance of our own robot (drawn per scene; the posture comes from scene.body)."""
    white: float = 0.86
    grey: float = 0.5
    jersey: str = "blue"
    stance: float = 0.0        # BodyPose only: the left foot this far ahead, the right behind (m)
    arm_out: float = 0.0


def _frame_along(axis: np.ndarray, forward: np.ndarray) -> np.ndarray:
    """Rotation whose z column is along ``axis`` and whose x column is as close to
    ``forward`` as possible."""
    z = axis / max(math.sqrt(axis @ axis), 1e-9)
    x = forward - z * (forward @ z)
    n = math.sqrt(x @ x)
    if n < 1e-6:
        x = np.array([0.0, 0.0, 1.0]) - z * z[2]
        n = math.sqrt(x @ x)
    x = x / n
    y = np.array([z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]])
    return np.stack([x, y, z], 1)


# boxes that hold the whole body (robot frame): the legs below the hip, and the upper body
# in the torso frame; when neither is in a camera's view the parts are not built at all
_LOWER_BOX = (np.array([-0.2, -0.2, 0.0]), np.array([0.25, 0.2, 0.0]))   # z top: the hip
_UPPER_BOX = (np.array([-0.1, -0.2, -0.13]), np.array([0.11, 0.2, 0.115]))


def body_boxes(body) -> np.ndarray:
    """Corners (2, 8, 3), robot frame, in Prim.corners order, of two boxes holding the body."""
    if isinstance(body, K.RobotState):
        Rt, tt = K.torso_to_ground(body)
    else:
        Rt = rot_x(body.torso_roll) @ rot_y(body.torso_pitch)
        tt = np.array([body.torso_dx, body.torso_dy, body.torso_height])
    sg = np.array([[a, b, c] for a in (0, 1) for b in (0, 1) for c in (0, 1)], float)
    lo, hi = _LOWER_BOX
    hi = hi.copy()
    hi[2] = tt[2] - HIP_Z + 0.06
    lower = lo + sg * (hi - lo)
    lo, hi = _UPPER_BOX
    upper = tt + (lo + sg * (hi - lo)) @ Rt.T
    return np.stack([lower, upper])


def _knee_ik(hip: np.ndarray, ankle: np.ndarray, forward: np.ndarray) -> np.ndarray:
    """Knee position of a two-link leg from hip to ankle, bending forward."""
    d = ankle - hip
    L = float(np.linalg.norm(d))
    L = min(max(L, 1e-3), THIGH + TIBIA - 1e-6)
    u = d / max(np.linalg.norm(d), 1e-9)
    a = (THIGH ** 2 - TIBIA ** 2 + L * L) / (2 * L)
    h = math.sqrt(max(THIGH ** 2 - a * a, 0.0))
    f = forward - u * (forward @ u)
    f /= max(np.linalg.norm(f), 1e-9)
    return hip + a * u + h * f


def _legs_bodypose(body: BodyPose, own: OwnBody):
    r_torso = rot_x(body.torso_roll) @ rot_y(body.torso_pitch)
    t_torso = np.array([body.torso_dx, body.torso_dy, body.torso_height])
    legs = []
    for side in (1, -1):
        hip = t_torso + r_torso @ np.array([0.0, side * HIP_Y, -HIP_Z])
        sole = np.array([side * own.stance / 2, side * HIP_Y, 0.0])
        ankle = sole + np.array([0.0, 0.0, FOOT_H])
        knee = _knee_ik(hip, ankle, r_torso[:, 0])
        legs.append((hip, knee, ankle, sole, np.eye(3)))
    return r_torso, t_torso, legs


def _legs_state(state: K.RobotState):
    Rt, tt = K.torso_to_ground(state)
    q = state.joints
    legs = []
    for left in (True, False):
        hip_roll, hip_pitch, knee_a, ankle_pitch, ankle_roll = (q[i] for i in K.LEG[left])
        R = K.rot_axis(K.HIP_YAW_PITCH_AXIS[left], q[K.L_HIP_YAW_PITCH]) @ K.rot_x(hip_roll) @ K.rot_y(hip_pitch)
        hip = np.array([0.0, HIP_Y if left else -HIP_Y, -HIP_Z])
        knee = hip + R @ np.array([0.0, 0.0, -THIGH])
        R = R @ K.rot_y(knee_a)
        ankle = knee + R @ np.array([0.0, 0.0, -TIBIA])
        R = R @ K.rot_y(ankle_pitch) @ K.rot_x(ankle_roll)
        sole = ankle + R @ np.array([0.0, 0.0, -FOOT_H])
        g = lambda p: Rt @ p + tt  # noqa: E731
        legs.append((g(hip), g(knee), g(ankle), g(sole), Rt @ R))
    return Rt, tt, legs


# (name, centre in the torso frame, semi-axes, colour key, material); the arms move out by arm_out
_UPPER = [
    ("hip", (0.0, 0.0, -0.075), (0.055, 0.095, 0.04), "grey", "plastic"),
    ("torso", (-0.01, 0.0, 0.0), (0.065, 0.09, 0.085), "jersey", "matte"),
    ("chest", (0.015, 0.0, 0.03), (0.042, 0.075, 0.055), "white", "plastic"),
    ("shoulder_l", (0.0, 0.1, 0.07), (0.042, 0.042, 0.036), "white", "plastic"),
    ("shoulder_r", (0.0, -0.1, 0.07), (0.042, 0.042, 0.036), "white", "plastic"),
    ("uarm_l", (0.01, 0.112, 0.01), (0.036, 0.033, 0.06), "white", "plastic"),
    ("uarm_r", (0.01, -0.112, 0.01), (0.036, 0.033, 0.06), "white", "plastic"),
    ("farm_l", (0.035, 0.115, -0.08), (0.04, 0.03, 0.06), "grey", "plastic"),
    ("farm_r", (0.035, -0.115, -0.08), (0.04, 0.03, 0.06), "grey", "plastic"),
]


def own_body_robot(body, own: OwnBody) -> list[tuple[str, np.ndarray, np.ndarray, np.ndarray, str, str]]:
    """The parts in the robot ground frame: (name, centre, rotation local->robot, semi-axes,
    colour key, material)."""
    if isinstance(body, K.RobotState):
        Rt, tt, legs = _legs_state(body)
    else:
        Rt, tt, legs = _legs_bodypose(body, own)
    out = []
    for name, c, s, ck, mat in _UPPER:
        c = np.array(c, float)
        if name.startswith(("uarm", "farm")):
            c[1] += np.sign(c[1]) * own.arm_out
        out.append((name, tt + Rt @ c, Rt, np.array(s, float), ck, mat))
    fwd = Rt[:, 0]
    for side, (hip, knee, ankle, sole, Rf) in zip("lr", legs):
        out.append(("thigh_" + side, (hip + knee) / 2, _frame_along(hip - knee, fwd),
                    np.array([0.05, 0.046, np.linalg.norm(hip - knee) / 2 + 0.012]), "white", "plastic"))
        out.append(("knee_" + side, knee + 0.005 * fwd, _frame_along(hip - knee, fwd),
                    np.array([0.03, 0.04, 0.03]), "grey", "plastic"))
        out.append(("shin_" + side, (knee + ankle) / 2, _frame_along(knee - ankle, fwd),
                    np.array([0.048, 0.043, np.linalg.norm(knee - ankle) / 2 + 0.008]), "white", "plastic"))
        out.append(("ankle_" + side, ankle, Rf, np.array([0.035, 0.034, 0.025]), "grey", "plastic"))
        out.append(("foot_" + side, sole + Rf @ np.array([0.025, 0.0, 0.024]), Rf,
                    np.array([0.085, 0.046, 0.022]), "white", "plastic"))
        out.append(("sole_" + side, sole + Rf @ np.array([0.025, 0.0, 0.007]), Rf,
                    np.array([0.082, 0.044, 0.007]), "dark", "matte"))
    return out


def own_body_prims(body, own: OwnBody, robot_pose, camera_robot: np.ndarray | None = None) -> list[Prim]:
    """The parts as field-frame primitives; a part that would contain the camera
    (``camera_robot``, robot frame) is left out."""
    x, y, th = robot_pose
    rz = rot_z(th)
    base = np.array([x, y, 0.0])
    cols = {"white": np.full(3, own.white), "grey": np.full(3, own.grey), "dark": np.full(3, 0.13),
            "jersey": np.asarray(JERSEY_COLOURS[own.jersey], float)}
    out = []
    for name, c, R, s, ck, mat in own_body_robot(body, own):
        if camera_robot is not None:
            q = ((camera_robot - c) @ R) / s
            if q @ q < 1.1:
                continue
        out.append(Prim("ellipsoid", base + rz @ c, rz @ R, s, cols[ck], OWN_OBJ, mat))
    return out


def sample_own(rng, walking: bool) -> OwnBody:
    return OwnBody(white=rng.uniform(0.78, 0.92), grey=rng.uniform(0.4, 0.6),
                   jersey=str(rng.choice(list(JERSEY_COLOURS))),
                   stance=rng.uniform(-0.06, 0.06) if walking else rng.uniform(-0.01, 0.01),
                   arm_out=rng.uniform(0.0, 0.03))
