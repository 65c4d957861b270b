"""Time-coherent scenarios for the live stream (and for file sequences).

A scenario is a deterministic function of (seed, tick): ``Scenario.scene_at(tick)``
steps a small physics model (ball rolling with friction, bouncing off the carpet's
edge, a head that tracks, sweeps or holds still) at a fixed time step, so tick k is
the same whatever the rendering speed.  ``random`` is the exception: every tick is an
independent random scene (``sim.random_scene(seed, tick)``).
"""
from __future__ import annotations

import copy
import math

import numpy as np

from . import field as F
from .camera import TOP_CAMERA_TILT, BodyPose
from .objects import BALL_RADIUS
from .scene import Ball, Scene, sample_ball_appearance, sample_environment, sample_robots

SCENARIOS = ("static", "rolling", "lost_and_found", "no_ball", "random")
FRICTION = 0.35          # m/s^2, rolling deceleration on carpet
LOST_AND_FOUND_PERIOD = 20.0


def _to_field(pose, x, y):
    px, py, th = pose
    c, s = math.cos(th), math.sin(th)
    return px + c * x - s * y, py + s * x + c * y


def _to_robot(pose, x, y):
    px, py, th = pose
    c, s = math.cos(th), math.sin(th)
    dx, dy = x - px, y - py
    return c * dx + s * dy, -s * dx + c * dy


def look_at(body: BodyPose, bx: float, by: float) -> tuple[float, float]:
    """Head yaw and pitch that put a robot-relative ground point at the top camera's centre."""
    yaw = math.atan2(by, bx)
    dist = math.hypot(bx, by)
    cam_h = body.torso_height + 0.19
    pitch = math.atan2(cam_h - BALL_RADIUS, max(dist - 0.05, 0.05)) - TOP_CAMERA_TILT
    return yaw, pitch


class Scenario:
    def __init__(self, name: str, seed: int, rate: float = 30.0):
        if name not in SCENARIOS:
            raise ValueError(f"unknown scenario {name!r}; choose from {', '.join(SCENARIOS)}")
        self.name, self.seed, self.dt = name, int(seed), 1.0 / rate
        self._tick = -1
        self._state = None

    # --- public
    def scene_at(self, tick: int) -> Scene:
        if self.name == "random":
            from . import random_scene
            s = random_scene(self.seed, tick)
            s.scenario = "random"
            return s
        if self._state is None or tick < self._tick:
            self._reset()
        while self._tick < tick:
            self._step()
        s = copy.copy(self._state)
        s.body = copy.copy(self._state.body)
        if s.ball is not None:
            s.ball = copy.copy(self._state.ball)
        s.time = self._tick * self.dt
        return s

    # --- model
    def _reset(self):
        rng = np.random.default_rng([self.seed, 77])
        self.rng = rng
        s = Scene(scenario=self.name)
        sample_environment(rng, s)
        s.robot_pose = (rng.uniform(-2.5, 0.5), rng.uniform(-1.0, 1.0), rng.uniform(-0.4, 0.4))
        s.body = BodyPose(torso_height=0.315, torso_pitch=math.radians(1.0))
        if self.name != "no_ball":
            bx, by = 1.3, 0.15
            s.ball = Ball(*_to_field(s.robot_pose, bx, by))
            sample_ball_appearance(rng, s.ball)
        # other robots, kept away from the ball's paths in front of us
        teams = list(rng.choice(["blue", "red", "black", "yellow", "white", "green"], 2, replace=False))
        far = []
        for r in sample_robots(rng, 8, s.robot_pose, None, teams):
            rx, ry = _to_robot(s.robot_pose, r.x, r.y)
            if rx < 0.3 or rx > 2.8 or abs(ry) > 1.5 * max(rx, 0.1):
                far.append(r)
        s.robots = far[:5]
        self._state = s
        self._tick = 0
        self._head_target = (0.0, 0.0)
        self._pause = 0.0
        self._sway_phase = rng.uniform(0, 2 * math.pi)
        self._update_head(first=True)

    def _step(self):
        s, dt = self._state, self.dt
        t = (self._tick + 1) * dt
        b = s.ball
        if self.name == "rolling" and b is not None:
            self._roll(b, dt)
            if math.hypot(b.vx, b.vy) < 1e-3:
                self._pause += dt
                if self._pause > 1.0:
                    self._kick(b)
                    self._pause = 0.0
        elif self.name == "lost_and_found" and b is not None:
            self._lost_and_found(b, t)
        self._tick += 1
        self._update_head()

    def _roll(self, b: Ball, dt: float):
        sp = math.hypot(b.vx, b.vy)
        if sp > 0:
            ns = max(sp - FRICTION * dt, 0.0)
            b.vx, b.vy = b.vx * ns / sp, b.vy * ns / sp
            dx, dy = b.vx * dt, b.vy * dt
            # rolling without slipping: rotate about the horizontal axis perpendicular to v
            from .objects import axis_angle
            dist = math.hypot(dx, dy)
            if dist > 0:
                b.rotation = axis_angle(np.array([-dy, dx, 0.0]), dist / b.radius) @ b.rotation
            b.x += dx
            b.y += dy
            lx, ly = F.CARPET_X - 0.1, F.CARPET_Y - 0.1
            if abs(b.x) > lx:
                b.x = math.copysign(lx, b.x)
                b.vx = -0.5 * b.vx
            if abs(b.y) > ly:
                b.y = math.copysign(ly, b.y)
                b.vy = -0.5 * b.vy

    def _kick(self, b: Ball):
        rng = self.rng
        tx, ty = _to_field(self._state.robot_pose, rng.uniform(0.6, 3.0), rng.uniform(-1.5, 1.5))
        d = math.hypot(tx - b.x, ty - b.y)
        if d < 1e-6:
            return
        sp = math.sqrt(2 * FRICTION * d) * rng.uniform(0.9, 1.1)   # comes to rest near the target
        b.vx, b.vy = sp * (tx - b.x) / d, sp * (ty - b.y) / d

    def _lost_and_found(self, b: Ball, t: float):
        """Period 20 s: still in view (0-4 s), rolls out of view to the left (4-7 s), lies
        out of view (7-12 s), rolls back (12-15 s), still in view again (15-20 s)."""
        ph = t % LOST_AND_FOUND_PERIOD
        pose = self._state.robot_pose
        a = (1.3, 0.15)
        out = (1.3, 2.4)
        if ph < 4 or ph >= 15:
            rx, ry = a
            v = (0.0, 0.0)
        elif ph < 7:
            f = (ph - 4) / 3
            e = 1 - (1 - f) ** 2
            rx, ry = a[0] + (out[0] - a[0]) * e, a[1] + (out[1] - a[1]) * e
            v = (0.0, (out[1] - a[1]) * 2 * (1 - f) / 3)
        elif ph < 12:
            rx, ry = out
            v = (0.0, 0.0)
        else:
            f = (ph - 12) / 3
            e = 1 - (1 - f) ** 2
            rx, ry = out[0] + (a[0] - out[0]) * e, out[1] + (a[1] - out[1]) * e
            v = (0.0, (a[1] - out[1]) * 2 * (1 - f) / 3)
        nx, ny = _to_field(pose, rx, ry)
        dx, dy = nx - b.x, ny - b.y
        dist = math.hypot(dx, dy)
        if dist > 0:
            from .objects import axis_angle
            b.rotation = axis_angle(np.array([-dy, dx, 0.0]), dist / b.radius) @ b.rotation
        b.x, b.y = nx, ny
        c, s = math.cos(pose[2]), math.sin(pose[2])
        b.vx, b.vy = c * v[0] - s * v[1], s * v[0] + c * v[1]

    def _update_head(self, first=False):
        s = self._state
        t = self._tick * self.dt
        body = s.body
        if self.name in ("static", "rolling") and s.ball is not None:
            bx, by = _to_robot(s.robot_pose, s.ball.x, s.ball.y)
            ty, tp = look_at(body, bx, by)
            tp = min(tp, math.radians(29.0))
        elif self.name == "lost_and_found":
            ty, tp = look_at(body, 1.3, 0.15)      # holds still where the ball was
        else:                                    # no ball: search sweep
            ty, tp = math.radians(50.0) * math.sin(2 * math.pi * t / 6.0), math.radians(12.0)
        if first:
            body.head_yaw, body.head_pitch = ty, tp
        else:
            k = 1 - math.exp(-self.dt / 0.15)     # first-order lag, limited speed
            mv = math.radians(200.0) * self.dt
            body.head_yaw += float(np.clip(k * (ty - body.head_yaw), -mv, mv))
            body.head_pitch += float(np.clip(k * (tp - body.head_pitch), -mv, mv))
        # small body sway of a standing robot
        ph = self._sway_phase + 2 * math.pi * 0.4 * t
        body.torso_roll = math.radians(0.4) * math.sin(ph)
        body.torso_pitch = math.radians(1.0 + 0.3 * math.sin(1.3 * ph))
