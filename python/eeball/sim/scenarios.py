"""Time-coherent scenarios for the live stream (and for file sequences).

A scenario is a deterministic function of (seed, tick): its world (ball rolling with
friction, bouncing off the carpet's edge; the robot's body from ``motion.BodyModel``: head
tracking, sweeping or holding still, the robot standing or walking) is stepped in motion
cycles of 10 ms (100 Hz, the rate of ROBOT_STATE), whatever the frame rate and the rendering
speed. Frame ``tick`` is captured at ``frame_utime(tick)`` = tick / rate; its body is the
robot state interpolated linearly between the two motion cycles around that time (exactly
what a receiver of ROBOT_STATE computes), and its camera poses are the NAO V6 kinematics of
that state (``kinematics.camera_to_ground``). ``random`` is the exception: every tick is an
independent random scene (``sim.random_scene(seed, tick)``); ``random_states=True`` gives
its frames a robot state too (``motion.body_to_state``), held over the tick.
"""
from __future__ import annotations

import copy
import math
from collections import deque

import numpy as np

from . import field as F
from . import kinematics as K
from .camera import TOP_CAMERA_TILT
from .motion import DT, DT_US, BodyModel, Knot, body_to_state
from .objects import BALL_RADIUS, axis_angle
from .scene import Ball, Scene, sample_ball_appearance, sample_environment, sample_robots

SCENARIOS = ("static", "rolling", "lost_and_found", "no_ball", "walk_rolling", "crossing", "far", "random")
FRICTION = 0.35          # m/s^2, rolling deceleration on carpet
CROSSING_PERIOD = 15.0   # s: a robot walks across in front of the ball and back (6.4 s each way, then waits)
CROSSING_X = 1.1         # m ahead of us, the ball lies 2.2 m ahead
CROSSING_SPEED = 0.5     # m/s
LOST_AND_FOUND_PERIOD = 20.0
HISTORY = 2000           # motion cycles kept (20 s); older ticks are recomputed from the start


def _to_field(pose, x, y):
    px, py, th = pose
    c, s = math.cos(th), math.sin(th)
    return px + c * x - s * y, py + s * x + c * y


def _to_robot(pose, x, y):
    px, py, th = pose
    c, s = math.cos(th), math.sin(th)
    dx, dy = x - px, y - py
    return c * dx + s * dy, -s * dx + c * dy


def look_at(torso_height: float, bx: float, by: float) -> tuple[float, float]:
    """Head yaw and pitch that put a robot-relative ground point at the top camera's centre."""
    yaw = math.atan2(by, bx)
    dist = math.hypot(bx, by)
    cam_h = torso_height + 0.19
    pitch = math.atan2(cam_h - BALL_RADIUS, max(dist - 0.05, 0.05)) - TOP_CAMERA_TILT
    return yaw, pitch


def _lerp_angle(a, b, w):
    return a + w * math.remainder(b - a, 2 * math.pi)


class Scenario:
    def __init__(self, name: str, seed: int, rate: float = 30.0):
        if name not in SCENARIOS:
            raise ValueError(f"unknown scenario {name!r}; choose from {', '.join(SCENARIOS)}")
        self.name, self.seed, self.rate = name, int(seed), float(rate)
        self.dt = 1.0 / rate
        self._base = None

    @property
    def kinematic(self) -> bool:
        return self.name != "random"

    def frame_utime(self, tick: int) -> int:
        """Capture time of frame `tick`, µs after the scenario's start."""
        return int(round(tick * 1e6 / self.rate))

    # --- public
    def scene_at(self, tick: int, random_states: bool = False) -> Scene:
        if self.name == "random":
            from . import random_scene
            s = random_scene(self.seed, tick)
            s.scenario = "random"
            s.time = tick * self.dt
            if random_states:
                s.body = body_to_state(s.body, self.frame_utime(tick))
            return s
        u = self.frame_utime(tick)
        n0 = u // DT_US
        k0, k1 = self.knot(n0), self.knot(n0 + 1)
        b0, b1 = self._balls[n0], self._balls[n0 + 1]
        w = (u - k0.state.utime) / DT_US
        s = copy.copy(self._base)
        s.body = K.interpolate(k0.state, k1.state, u)
        p0, p1 = k0.pose, k1.pose
        s.robot_pose = (p0[0] + w * (p1[0] - p0[0]), p0[1] + w * (p1[1] - p0[1]), _lerp_angle(p0[2], p1[2], w))
        if b0 is not None:
            s.ball = copy.copy(b0)
            s.ball.x, s.ball.y = b0.x + w * (b1.x - b0.x), b0.y + w * (b1.y - b0.y)
            s.ball.vx, s.ball.vy = b0.vx + w * (b1.vx - b0.vx), b0.vy + w * (b1.vy - b0.vy)
        s.time = u / 1e6
        if self._crosser is not None:
            s.robots = list(s.robots) + [self._crossing_robot(s.time)]
        return s

    def robot_states(self, tick: int, delay_us: int) -> list[K.RobotState]:
        """The robot states published with frame `tick`: those measured after the previous
        frame's publication and up to this frame's (capture + delay_us), utime relative to the
        scenario start (µs). Every frame's two states around its capture time are published
        before the frame when delay_us >= 10 ms."""
        lo = -10**12 if tick == 0 else self.frame_utime(tick - 1) + delay_us
        hi = self.frame_utime(tick) + delay_us
        n_lo, n_hi = lo // DT_US + 1, hi // DT_US          # knots with lo < n * DT_US <= hi
        n_lo = max(n_lo, 0)
        if self.name == "random":
            st = self.scene_at(tick, random_states=True).body
            return [K.RobotState(**{**st.__dict__, "utime": n * DT_US, "seq": n}) for n in range(n_lo, n_hi + 1)]
        return [self.knot(n).state for n in range(n_lo, n_hi + 1)]

    def knot(self, n: int) -> Knot:
        """Motion cycle n (time n * 10 ms)."""
        if self._base is None or n < self._n - len(self._knots) + 1:
            self._reset()
        while self._n < n:
            self._advance()
        return self._knots[n - self._n - 1]

    # --- model
    def _reset(self):
        rng = np.random.default_rng([self.seed, 77])
        self.rng = rng
        s = Scene(scenario=self.name)
        sample_environment(rng, s)
        s.robot_pose = (rng.uniform(-2.5, 0.5), rng.uniform(-1.0, 1.0), rng.uniform(-0.4, 0.4))
        ball = None
        if self.name != "no_ball":
            bx, by = {"walk_rolling": (1.6, 0.3), "crossing": (2.2, 0.1), "far": (4.5, 0.3)}.get(self.name, (1.3, 0.15))
            ball = Ball(*_to_field(s.robot_pose, bx, by))
            sample_ball_appearance(rng, ball)
        # other robots, kept away from the ball's paths in front of us
        teams = list(rng.choice(["blue", "red", "black", "yellow", "white", "green"], 2, replace=False))
        far = []
        for r in sample_robots(rng, 8, s.robot_pose, None, teams):
            rx, ry = _to_robot(s.robot_pose, r.x, r.y)
            if self.name == "walk_rolling":
                if math.hypot(rx, ry) > 3.5:
                    far.append(r)
            elif rx < 0.3 or rx > 2.8 or abs(ry) > 1.5 * max(rx, 0.1):
                far.append(r)
        s.robots = far[:5]
        self._crosser = None
        if self.name == "crossing":        # one robot of the other team walks across between us and the ball
            cr = sample_robots(rng, 1, s.robot_pose, None, [teams[1], teams[1]], start_obj=20)
            self._crosser = cr[0] if cr else None
        s.ball = None
        self._base = s
        self.body = BodyModel(np.random.default_rng([self.seed, 78]), s.robot_pose)
        self.ball = ball
        self._pose0 = s.robot_pose
        self._n = -1
        self._knots = deque(maxlen=HISTORY)
        self._balls = _Window(HISTORY)
        self._pause = 0.0
        self._mode, self._mode_t = "look", 0.0
        self._advance()

    def _advance(self):
        """One motion cycle: the ball, then the head target and the walk, then the body."""
        n = self._n + 1
        t = n * DT
        b = self.ball
        if n > 0 and b is not None:
            if self.name == "rolling":
                self._roll(b, DT)
                if math.hypot(b.vx, b.vy) < 1e-3:
                    self._pause += DT
                    if self._pause > 1.0:
                        self._kick(b, self.body.pose, (0.6, 3.0), (-1.5, 1.5))
                        self._pause = 0.0
            elif self.name == "far":          # kicked about 3.5-7 m ahead whenever it came to rest
                self._roll(b, DT)
                if math.hypot(b.vx, b.vy) < 1e-3:
                    self._pause += DT
                    if self._pause > 1.5:
                        self._kick(b, self._pose0, (3.5, 7.0), (-1.5, 1.5))
                        self._pause = 0.0
            elif self.name == "lost_and_found":
                self._lost_and_found(b, t)
            elif self.name == "walk_rolling":
                self._roll(b, DT)
        head, walk = self._control(t)
        knot = self.body.step(head, walk)
        self._knots.append(knot)
        self._balls[n] = copy.copy(b) if b is not None else None
        if b is not None:
            b.rotation = b.rotation.copy()
        self._n = n

    def _control(self, t: float):
        """Head target (yaw, pitch) and walk command of this cycle."""
        b, body = self.ball, self.body
        pose = body.pose
        h = body.torso_height()
        if self.name in ("static", "rolling", "crossing", "far") and b is not None:
            ty, tp = look_at(h, *_to_robot(pose, b.x, b.y))
            return (ty, min(tp, math.radians(29.0))), None
        if self.name == "lost_and_found":
            return look_at(h, 1.3, 0.15), None     # holds still where the ball was
        if self.name == "walk_rolling":
            return self._walk_rolling(t)
        # no ball: search sweep
        return (math.radians(50.0) * math.sin(2 * math.pi * t / 6.0), math.radians(12.0)), None

    def _walk_rolling(self, t: float):
        """Look at the ball (1.5 s), the ball is kicked away (to 1.0-2.2 m ahead, +-1 m to the
        side), the robot walks after it (from 0.6 s after the kick, turning towards it, up to
        0.2 m/s) while it rolls and stops, stops 0.5 m before it, sweeps its head +-45 deg
        while turning in place (0.35 rad/s left, then back; 3 s; the ball leaves the view),
        looks at the ball again, and so on."""
        b, body = self.ball, self.body
        bx, by = _to_robot(body.pose, b.x, b.y)
        dist, bearing = math.hypot(bx, by), math.atan2(by, bx)
        track = look_at(body.torso_height(), bx, by)
        track = (track[0], min(track[1], math.radians(29.0)))
        el = t - self._mode_t
        mode = self._mode
        if mode == "look" and el >= 1.5:
            self._kick(b, body.pose, (1.0, 2.2), (-1.0, 1.0))
            mode = "kicked"
        elif mode == "kicked" and el >= 0.6:
            mode = "walk"
        elif mode == "walk":
            rolling = math.hypot(b.vx, b.vy) > 0.05
            if (dist < 0.5 and not rolling) or el > 14.0:
                mode = "search"
        elif mode == "search" and el >= 3.0:
            mode = "look"
        if mode != self._mode:
            self._mode, self._mode_t, el = mode, t, 0.0
        if mode == "walk":
            vth = max(-0.6, min(0.6, 1.5 * bearing))
            vx = 0.2 * max(0.0, math.cos(bearing)) * max(0.0, min(1.0, (dist - 0.45) / 0.3))
            return track, (vx, 0.0, vth)
        if mode == "search":       # turning in place, left then back, while the head sweeps
            turn = 0.35 if el < 1.5 else -0.35
            return (math.radians(45.0) * math.sin(2 * math.pi * el / 3.0), math.radians(14.0)), (0.0, 0.0, turn)
        return track, None

    def _crossing_robot(self, t: float):
        """The crossing robot at time t: walks from 1.6 m left to 1.6 m right of the line to the ball
        (at CROSSING_X ahead, across it) and back, pausing at the ends."""
        r = copy.copy(self._crosser)
        r.fallen = 0
        span = 3.2
        walk = span / CROSSING_SPEED
        ph = t % CROSSING_PERIOD
        half = CROSSING_PERIOD / 2
        f = min((ph % half) / walk, 1.0) if walk > 0 else 1.0
        y = 1.6 - span * f if ph < half else -1.6 + span * f
        r.x, r.y = _to_field(self._pose0, CROSSING_X, 0.1 + y)
        r.theta = self._pose0[2] + (-math.pi / 2 if ph < half else math.pi / 2)
        return r

    def _roll(self, b: Ball, dt: float):
        sp = math.hypot(b.vx, b.vy)
        if sp > 0:
            ns = max(sp - FRICTION * dt, 0.0)
            b.vx, b.vy = b.vx * ns / sp, b.vy * ns / sp
            dx, dy = b.vx * dt, b.vy * dt
            # rolling without slipping: rotate about the horizontal axis perpendicular to v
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

    def _kick(self, b: Ball, pose, ahead, side):
        rng = self.rng
        tx, ty = _to_field(pose, rng.uniform(*ahead), rng.uniform(*side))
        if self.name == "walk_rolling":          # stays on the field, away from the goals
            tx, ty = float(np.clip(tx, -3.8, 3.8)), float(np.clip(ty, -2.5, 2.5))
        d = math.hypot(tx - b.x, ty - b.y)
        if d < 1e-6:
            return
        sp = math.sqrt(2 * FRICTION * d) * rng.uniform(0.9, 1.1)   # comes to rest near the target
        b.vx, b.vy = sp * (tx - b.x) / d, sp * (ty - b.y) / d

    def _lost_and_found(self, b: Ball, t: float):
        """Period 20 s: still in view (0-4 s), rolls out of view to the left (4-7 s), lies
        out of view (7-12 s), rolls back (12-15 s), still in view again (15-20 s)."""
        ph = t % LOST_AND_FOUND_PERIOD
        pose = self._pose0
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
            b.rotation = axis_angle(np.array([-dy, dx, 0.0]), dist / b.radius) @ b.rotation
        b.x, b.y = nx, ny
        c, s = math.cos(pose[2]), math.sin(pose[2])
        b.vx, b.vy = c * v[0] - s * v[1], s * v[0] + c * v[1]


class _Window(dict):
    """index -> value for the most recent `size` indices."""

    def __init__(self, size: int):
        super().__init__()
        self.size = size

    def __setitem__(self, k, v):
        super().__setitem__(k, v)
        old = k - self.size
        if old in self:
            del self[old]
