"""The simulated robot's body over time: what a NAO's motion process would measure.

``BodyModel.step(head_target, walk)`` advances the body by one motion cycle (10 ms, the
100 Hz of ROBOT_STATE) and returns a ``Knot``: the measured robot state (joint angles in
LoLA order, IMU, support foot, odometry; rounded to the float32 that robot_state_t carries)
and the true robot pose on the field.

* Head: HeadYaw/HeadPitch follow a target with a first-order lag (0.15 s) at up to 200 deg/s,
  within the NAO's ranges (yaw +-119.5 deg, pitch -38.5..29.5 deg).
* Standing: knees bent (hip pitch -a, knee 2a, ankle -a, a = 0.45 rad: torso 0.313 m over
  the soles), double support, the torso swaying by a few tenths of a degree.
* Walking: steps of 0.5 s (2 Hz step frequency), the support foot alternating. The swing
  leg bends its knee (the foot lifts ~3 cm) and swings forward, the stance leg extends a
  little mid-stance (the torso rises ~3 mm) and moves back; the torso is lower (a = 0.60 rad,
  ~0.30 m), leans ~3 deg forward, rolls +-2 deg towards the stance foot and pitches +-0.8 deg
  at the step frequency. The stride is defined over the ground and the torso is upright in
  roll when the support changes, so both soles are equally high then: the torso height is
  continuous through every support change.
* Noise: every measured joint N(0, 0.2 deg) (head 0.1 deg), IMU angles N(0, 0.05 deg).
  The simulator renders every frame with the state interpolated from these measured knots,
  so the noise is motion of the robot that the joints also measure (image and robot state agree).
* Odometry: the true motion, measured with a scale error (x +2..5 %, y -2..-5 %, rotation
  +-5 %) and a rotation drift (0.3-0.8 deg/s while walking).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import kinematics as K

DT_US = 10_000                 # one motion cycle: 100 Hz
DT = DT_US / 1e6
STEP_DURATION = 0.5            # s per step
A_STAND, A_WALK = 0.45, 0.60   # knee-bend half angles (rad)
STANCE_EXTENSION = 0.03        # rad less bend mid-stance
SWING_LIFT = 0.25              # rad more bend mid-swing
SWAY_ROLL = 0.05               # rad hip roll sway
TORSO_ROLL_WALK = math.radians(2.0)
TORSO_PITCH_WALK = math.radians(3.0)
TORSO_PITCH_OSC = math.radians(0.8)
LEG_LENGTH = 0.2               # hip to ankle, for the stride angle
HEAD_LAG = 0.15                # s
HEAD_SPEED = math.radians(200.0)
JOINT_NOISE = math.radians(0.2)
HEAD_NOISE = math.radians(0.1)
IMU_NOISE = math.radians(0.05)


_NOISE_SIGMA = np.full(K.NUM_JOINTS, JOINT_NOISE)
_NOISE_SIGMA[[K.HEAD_YAW, K.HEAD_PITCH]] = HEAD_NOISE
_NOISE_SIGMA[[K.J["LHand"], K.J["RHand"]]] = 0.0


@dataclass
class Knot:
    index: int                 # the knot's time is index * DT_US (relative to the scenario start)
    state: K.RobotState        # measured, float32 (utime relative, µs)
    pose: tuple                # true robot pose on the field (x, y, theta)
    walking: bool
    gait: float = 0.0          # 0 standing .. 1 walking at full stride


def _clip(v, lo, hi):
    return lo if v < lo else hi if v > hi else v


def _rotate(x, y, a):
    c, s = math.cos(a), math.sin(a)
    return c * x - s * y, s * x + c * y


class BodyModel:
    def __init__(self, rng: np.random.Generator, pose=(0.0, 0.0, 0.0)):
        self.rng = rng
        self.index = -1
        self.pose = tuple(float(v) for v in pose)
        self.head = [0.0, 0.0]
        self.gait = 0.0            # 0 standing .. 1 walking (ramped)
        self.phase = 0.0           # steps since the walk began (fraction = phase in the step)
        self.cmd = (0.0, 0.0, 0.0)  # smoothed walk command (m/s, m/s, rad/s)
        self.sway0 = rng.uniform(0, 2 * math.pi)
        sgn = lambda: 1.0 if rng.random() < 0.5 else -1.0  # noqa: E731
        self.odo_scale = (1 + rng.uniform(0.02, 0.05), 1 - rng.uniform(0.02, 0.05), 1 + rng.uniform(-0.05, 0.05))
        self.odo_drift = sgn() * math.radians(rng.uniform(0.3, 0.8))
        self.odo = [0.0, 0.0, 0.0]
        self.prev_imu = None
        self.last = None

    def set_head(self, yaw: float, pitch: float):
        self.head = [_clip(float(yaw), *K.HEAD_YAW_RANGE), _clip(float(pitch), *K.HEAD_PITCH_RANGE)]

    def torso_height(self) -> float:
        """About the torso height (for aiming the head): 0.313 m standing, 0.30 m walking."""
        return 0.313 - 0.013 * self.gait

    # ------------------------------------------------------------------ one cycle
    def step(self, head_target=None, walk=None) -> Knot:
        """head_target: (yaw, pitch) or None (hold); walk: (vx, vy, vtheta) or None (stand)."""
        rng, first = self.rng, self.index < 0
        self.index += 1
        t = self.index * DT
        if head_target is not None:
            ty = float(_clip(head_target[0], *K.HEAD_YAW_RANGE))
            tp = float(_clip(head_target[1], *K.HEAD_PITCH_RANGE))
            if first:
                self.head = [ty, tp]
            else:
                k = 1 - math.exp(-DT / HEAD_LAG)
                mv = HEAD_SPEED * DT
                self.head[0] += float(_clip(k * (ty - self.head[0]), -mv, mv))
                self.head[1] += float(_clip(k * (tp - self.head[1]), -mv, mv))

        # gait: ramp in/out over one step; the walk command is smoothed
        target = 1.0 if walk is not None else 0.0
        self.gait = float(_clip(self.gait + np.sign(target - self.gait) * DT / STEP_DURATION, 0.0, 1.0))
        want = walk if walk is not None else (0.0, 0.0, 0.0)
        ks = 1 - math.exp(-DT / 0.3)
        self.cmd = tuple(c + ks * (w - c) for c, w in zip(self.cmd, want))
        g = self.gait
        if g > 0:
            self.phase += DT / STEP_DURATION
        else:
            self.phase = 0.0
        step_no = int(math.floor(self.phase))
        phi = self.phase - step_no
        stance_left = step_no % 2 == 0          # the first step swings the right leg
        bump = math.sin(math.pi * phi)

        # torso (true IMU angles)
        ph = self.sway0 + 2 * math.pi * 0.4 * t
        roll = (1 - g) * math.radians(0.4) * math.sin(ph)
        pitch = math.radians(1.0 + 0.3 * math.sin(1.3 * ph)) * (1 - g)
        side = 1.0 if stance_left else -1.0
        roll += g * (-side * TORSO_ROLL_WALK * bump)
        pitch += g * (TORSO_PITCH_WALK + TORSO_PITCH_OSC * math.sin(2 * math.pi * phi))

        # legs
        a0 = A_STAND + g * (A_WALK - A_STAND)
        stride = math.atan2(max(abs(self.cmd[0]), 0.5 * abs(self.cmd[1])) * STEP_DURATION / 2, LEG_LENGTH)
        stride = g * stride * (1.0 if self.cmd[0] >= 0 else -1.0)
        hip_roll_sway = g * side * SWAY_ROLL * bump
        q = np.zeros(K.NUM_JOINTS)
        for left in (True, False):
            stance = left == stance_left
            if g > 0 and stance:
                a = a0 - g * STANCE_EXTENSION * bump
                delta = -stride * math.cos(math.pi * phi)
            elif g > 0:
                a = a0 + g * SWING_LIFT * bump ** 2
                delta = stride * math.cos(math.pi * phi)
            else:
                a, delta = a0, 0.0
            hr, hp, kn, ap, ar = K.LEG[left]
            q[hp] = -a + delta - pitch            # the stride over the ground, whatever the lean
            q[kn] = 2 * a
            q[ap] = -a - delta                    # the sole parallel to the ground
            q[hr] = hip_roll_sway - roll
            q[ar] = -hip_roll_sway
        q[K.L_HIP_YAW_PITCH] = -0.15 * g * self.cmd[2] * bump
        q[K.HEAD_YAW], q[K.HEAD_PITCH] = self.head
        swing = 0.15 * g * math.sin(math.pi * self.phase)
        q[K.J["LShoulderPitch"]], q[K.J["RShoulderPitch"]] = 1.45 + swing, 1.45 - swing
        q[K.J["LShoulderRoll"]], q[K.J["RShoulderRoll"]] = 0.15, -0.15
        q[K.J["LElbowYaw"]], q[K.J["RElbowYaw"]] = -1.2, 1.2
        q[K.J["LElbowRoll"]], q[K.J["RElbowRoll"]] = -0.5, 0.5
        q[K.J["LHand"]] = q[K.J["RHand"]] = 0.3
        z = rng.standard_normal(K.NUM_JOINTS + 8)
        noise = z[:K.NUM_JOINTS] * _NOISE_SIGMA
        q = q + noise
        roll_m = roll + IMU_NOISE * z[25]
        pitch_m = pitch + IMU_NOISE * z[26]

        support = K.SUPPORT_BOTH if g == 0 else (K.SUPPORT_LEFT if stance_left else K.SUPPORT_RIGHT)

        # true motion and the odometry that measures it
        vx, vy, vth = (g * c for c in self.cmd)
        dx, dy, dth = vx * DT, vy * DT, vth * DT
        x, y, th = self.pose
        ddx, ddy = _rotate(dx, dy, th + dth / 2)
        self.pose = (x + ddx, y + ddy, math.remainder(th + dth, 2 * math.pi))
        sx, sy, sr = self.odo_scale
        mth = self.odo[2] + sr * dth / 2
        odx, ody = _rotate(sx * dx, sy * dy, mth)
        self.odo[0] += odx
        self.odo[1] += ody
        self.odo[2] = math.remainder(self.odo[2] + sr * dth + (self.odo_drift * DT if g > 0 else 0.0), 2 * math.pi)

        gyro = (0.0, 0.0, 0.0) if self.prev_imu is None else (
            (roll - self.prev_imu[0]) / DT, (pitch - self.prev_imu[1]) / DT, vth)
        self.prev_imu = (roll, pitch)
        gyro = tuple(v + 0.005 * e for v, e in zip(gyro, z[27:30]))
        # gravity in the torso frame: R^T (0, 0, 9.81), R = RotY(pitch) RotX(roll)
        cr, sr_, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
        gvec = (-9.81 * sp, 9.81 * cp * sr_, 9.81 * cp * cr)
        acc = tuple(float(v + (0.05 + 0.3 * g) * e) for v, e in zip(gvec, z[30:33]))

        state = K.RobotState(utime=self.index * DT_US, seq=self.index, joints=q, torso_roll=roll_m,
                             torso_pitch=pitch_m, gyro=gyro, accelerometer=acc, support_foot=support,
                             odometry_x=self.odo[0], odometry_y=self.odo[1],
                             odometry_rotation=self.odo[2]).float32()
        self.last = Knot(self.index, state, self.pose, g > 0, g)
        return self.last


def body_to_state(body, utime: int = 0) -> K.RobotState:
    """A robot state for a sim.camera.BodyPose (the random scenes): head angles, IMU roll and
    pitch, knees bent to the torso height (the offsets and the rotation order of BodyPose are
    dropped, so the pose is close to, not the same as, the BodyPose's)."""
    q = np.zeros(K.NUM_JOINTS)
    q[K.HEAD_YAW], q[K.HEAD_PITCH] = body.head_yaw, body.head_pitch
    a = K.leg_for_height(body.torso_height - K.NAO_V6.hip_offset_z)
    for left in (True, False):
        hr, hp, kn, ap, ar = K.LEG[left]
        q[hp], q[kn], q[ap] = -a - body.torso_pitch, 2 * a, -a
        q[hr] = -body.torso_roll
    return K.RobotState(utime=utime, joints=q, torso_roll=body.torso_roll, torso_pitch=body.torso_pitch).float32()
