"""NAO V6 forward kinematics, the same chain as src/eeball/kinematics/NaoKinematics.h.

Frames: torso frame x forward, y left, z up, origin at the torso centre; robot ground frame:
origin on the ground below the torso, z up along gravity, x forward (torso yaw 0); camera
frame x along the optical axis, y left, z up (messages/image_t.lcm). Every joint rotates
positively about its axis (roll x, pitch y, yaw z; HipYawPitch about (0, 1, -1)/sqrt(2) in the
left leg and (0, 1, 1)/sqrt(2) in the right leg, both by LHipYawPitch).

    torso -> ground:  R = RotY(imu pitch) * RotX(imu roll); translation (0, 0, h), h the height
                      of the torso over the supporting sole (double support: the lower sole)
    camera -> torso:  Trans(0, 0, neckOffsetZ) * RotZ(HeadYaw) * RotY(HeadPitch)
                      * Trans(cameraOffset) * RotY(cameraTilt)
    leg (sole -> torso): Trans(0, +-hipOffsetY, -hipOffsetZ) * Rot(axis, LHipYawPitch) * RotX(HipRoll)
                      * RotY(HipPitch) * Trans(0, 0, -thigh) * RotY(KneePitch) * Trans(0, 0, -tibia)
                      * RotY(AnklePitch) * RotX(AnkleRoll) * Trans(0, 0, -footHeight)

A pose is (R, t) with p_outer = R @ p_inner + t. Nothing here is random: the simulator
renders every frame with camera_to_ground(state, camera) of the state it publishes.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

# LoLA order (messages/robot_state_t.lcm); RHipYawPitch is LHipYawPitch (one motor).
JOINT_NAMES = (
    "HeadYaw", "HeadPitch",
    "LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw",
    "LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll",
    "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll",
    "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw",
    "LHand", "RHand",
)
NUM_JOINTS = 25
J = {name: i for i, name in enumerate(JOINT_NAMES)}
HEAD_YAW, HEAD_PITCH = J["HeadYaw"], J["HeadPitch"]
L_HIP_YAW_PITCH = J["LHipYawPitch"]
LEG = {True: [J[n] for n in ("LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll")],
       False: [J[n] for n in ("RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll")]}

SUPPORT_LEFT, SUPPORT_RIGHT, SUPPORT_BOTH = 0, 1, 2
CAMERA_TOP, CAMERA_BOTTOM = 0, 1

# joint ranges of the NAO V6 used by the motion model (rad)
HEAD_YAW_RANGE = (math.radians(-119.5), math.radians(119.5))
HEAD_PITCH_RANGE = (math.radians(-38.5), math.radians(29.5))


@dataclass(frozen=True)
class NaoDimensions:
    """Link lengths and camera mounts of a NAO V6 (the values of NaoKinematics.h), m and rad."""
    neck_offset_z: float = 0.1265
    hip_offset_y: float = 0.050
    hip_offset_z: float = 0.085
    thigh_length: float = 0.100
    tibia_length: float = 0.1029
    foot_height: float = 0.04519
    top_camera_offset: tuple = (0.05871, 0.0, 0.06364)
    top_camera_tilt: float = 0.0209
    bottom_camera_offset: tuple = (0.05071, 0.0, 0.01774)
    bottom_camera_tilt: float = 0.6929


NAO_V6 = NaoDimensions()


@dataclass
class RobotState:
    """One robot_state_t: joints (LoLA order, rad), IMU, support foot, odometry."""
    utime: int = 0
    seq: int = 0
    joints: np.ndarray = field(default_factory=lambda: np.zeros(NUM_JOINTS))
    torso_roll: float = 0.0
    torso_pitch: float = 0.0
    gyro: tuple = (0.0, 0.0, 0.0)
    accelerometer: tuple = (0.0, 0.0, 9.81)
    support_foot: int = SUPPORT_BOTH
    odometry_x: float = 0.0
    odometry_y: float = 0.0
    odometry_rotation: float = 0.0

    @staticmethod
    def from_dict(d: dict) -> "RobotState":
        """{"joints": {"HeadYaw": ..}, "imu": {"roll": .., "pitch": ..}} (camera_matrix's STATE.json)."""
        s = RobotState()
        for name, v in d.get("joints", {}).items():
            s.joints[J[name]] = float(v)
        imu = d.get("imu", {})
        s.torso_roll, s.torso_pitch = float(imu.get("roll", 0.0)), float(imu.get("pitch", 0.0))
        sup = d.get("support", "both")
        s.support_foot = {"left": SUPPORT_LEFT, "right": SUPPORT_RIGHT, "both": SUPPORT_BOTH}.get(sup, sup)
        return s

    def to_dict(self) -> dict:
        """What the pose depends on, as camera_matrix's STATE.json and the camera process's
        frames.jsonl sidecar read it (utime, joints, imu, support)."""
        return {"utime": int(self.utime), "joints": {n: float(v) for n, v in zip(JOINT_NAMES, self.joints)},
                "imu": {"roll": float(self.torso_roll), "pitch": float(self.torso_pitch)},
                "support": ("left", "right", "both")[self.support_foot]}

    def float32(self) -> "RobotState":
        """The state as robot_state_t carries it (floats), so the rendered pose is the one the
        receiver computes."""
        f = lambda v: float(np.float32(v))  # noqa: E731
        return RobotState(self.utime, self.seq, self.joints.astype(np.float32).astype(np.float64),
                          f(self.torso_roll), f(self.torso_pitch), tuple(f(v) for v in self.gyro),
                          tuple(f(v) for v in self.accelerometer), int(self.support_foot),
                          float(self.odometry_x), float(self.odometry_y), float(self.odometry_rotation))

    def finite(self) -> bool:
        return bool(np.all(np.isfinite(self.joints)) and math.isfinite(self.torso_roll)
                    and math.isfinite(self.torso_pitch))


def interpolate(a: RobotState, b: RobotState, utime: int) -> RobotState:
    """The state at utime between a and b (a.utime <= utime <= b.utime): joints, IMU and
    odometry linearly (the rotation on the shorter arc), support foot of the nearer state,
    as RobotStateBuffer::at does."""
    if b.utime == a.utime:
        return a
    w = (utime - a.utime) / (b.utime - a.utime)
    lin = lambda x, y: x + w * (y - x)  # noqa: E731
    dr = math.remainder(b.odometry_rotation - a.odometry_rotation, 2 * math.pi)
    return RobotState(int(utime), a.seq, a.joints + w * (b.joints - a.joints),
                      lin(a.torso_roll, b.torso_roll), lin(a.torso_pitch, b.torso_pitch),
                      tuple(lin(x, y) for x, y in zip(a.gyro, b.gyro)),
                      tuple(lin(x, y) for x, y in zip(a.accelerometer, b.accelerometer)),
                      a.support_foot if w < 0.5 else b.support_foot,
                      lin(a.odometry_x, b.odometry_x), lin(a.odometry_y, b.odometry_y),
                      a.odometry_rotation + w * dr)


# ----------------------------------------------------------------------------- rotations

def rot_x(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])


def rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def rot_axis(axis, a: float) -> np.ndarray:
    """Rodrigues: rotation by a about the unit vector axis."""
    k = np.asarray(axis, float)
    k = k / np.linalg.norm(k)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(a) * kx + (1 - math.cos(a)) * (kx @ kx)


HIP_YAW_PITCH_AXIS = {True: np.array([0.0, 1.0, -1.0]) / math.sqrt(2), False: np.array([0.0, 1.0, 1.0]) / math.sqrt(2)}


# ----------------------------------------------------------------------------- chain

def sole_in_torso(state: RobotState, left: bool, d: NaoDimensions = NAO_V6) -> tuple[np.ndarray, np.ndarray]:
    """The sole (its centre below the ankle, on the sole's plane) in the torso frame."""
    q = state.joints
    hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll = (q[i] for i in LEG[left])
    R = rot_axis(HIP_YAW_PITCH_AXIS[left], q[L_HIP_YAW_PITCH]) @ rot_x(hip_roll) @ rot_y(hip_pitch)
    t = np.array([0.0, d.hip_offset_y if left else -d.hip_offset_y, -d.hip_offset_z])
    t = t + R @ np.array([0.0, 0.0, -d.thigh_length])
    R = R @ rot_y(knee)
    t = t + R @ np.array([0.0, 0.0, -d.tibia_length])
    R = R @ rot_y(ankle_pitch) @ rot_x(ankle_roll)
    t = t + R @ np.array([0.0, 0.0, -d.foot_height])
    return R, t


def torso_rotation(state: RobotState) -> np.ndarray:
    return rot_y(state.torso_pitch) @ rot_x(state.torso_roll)


def sole_heights(state: RobotState, d: NaoDimensions = NAO_V6) -> tuple[float, float]:
    """Torso height over the left and the right sole (m), along gravity."""
    R = torso_rotation(state)
    return tuple(float(-(R @ sole_in_torso(state, left, d)[1])[2]) for left in (True, False))


def torso_height(state: RobotState, d: NaoDimensions = NAO_V6) -> float:
    hl, hr = sole_heights(state, d)
    if state.support_foot == SUPPORT_LEFT:
        return hl
    if state.support_foot == SUPPORT_RIGHT:
        return hr
    return max(hl, hr)        # double support: the lower sole is the ground


def torso_to_ground(state: RobotState, d: NaoDimensions = NAO_V6) -> tuple[np.ndarray, np.ndarray]:
    return torso_rotation(state), np.array([0.0, 0.0, torso_height(state, d)])


def head_in_torso(state: RobotState, d: NaoDimensions = NAO_V6) -> tuple[np.ndarray, np.ndarray]:
    q = state.joints
    return rot_z(q[HEAD_YAW]) @ rot_y(q[HEAD_PITCH]), np.array([0.0, 0.0, d.neck_offset_z])


def camera_in_torso(state: RobotState, camera: int, d: NaoDimensions = NAO_V6) -> tuple[np.ndarray, np.ndarray]:
    Rh, th = head_in_torso(state, d)
    if camera == CAMERA_TOP:
        off, tilt = d.top_camera_offset, d.top_camera_tilt
    else:
        off, tilt = d.bottom_camera_offset, d.bottom_camera_tilt
    return Rh @ rot_y(tilt), th + Rh @ np.asarray(off, float)


def camera_to_ground(state: RobotState, camera: int, d: NaoDimensions = NAO_V6) -> tuple[np.ndarray, np.ndarray]:
    """camera -> robot ground frame (R, t): what image_t.rotation/translation hold."""
    Rt, tt = torso_to_ground(state, d)
    Rc, tc = camera_in_torso(state, camera, d)
    return Rt @ Rc, Rt @ tc + tt


# ----------------------------------------------------------------------------- helpers for the motion model

def leg_for_height(height_above_hip: float, d: NaoDimensions = NAO_V6) -> float:
    """Knee-bend half angle a (hip pitch -a, knee 2a, ankle -a) that puts the ankle
    height_above_hip - footHeight below the hip; clipped to a straight leg."""
    reach = height_above_hip - d.foot_height
    # thigh at -a and tibia at +a from vertical: vertical extent cos(a) * (thigh + tibia)
    c = min(1.0, max(0.2, reach / (d.thigh_length + d.tibia_length)))
    return math.acos(c)
