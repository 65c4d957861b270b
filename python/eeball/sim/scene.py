"""Scene description and random scene sampling (everything seeded)."""
from __future__ import annotations

import colorsys
import math
from dataclasses import dataclass, field

import numpy as np

from . import field as F
from . import hall as H
from .camera import CAMERA_BOTTOM, CAMERA_TOP, BodyPose, make_view, sample_body
from .objects import BALL_RADIUS, JERSEY_COLOURS, Robot, random_rotation
from .ownbody import OwnBody, sample_own
from .clutter import sample_clutter


@dataclass
class Ball:
    x: float
    y: float
    vx: float = 0.0
    vy: float = 0.0
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))   # ball -> field
    radius: float = BALL_RADIUS
    white: float = 0.93
    black: float = 0.06

    @property
    def centre(self) -> np.ndarray:
        return np.array([self.x, self.y, self.radius])


@dataclass
class Lighting:
    sun_dir: np.ndarray = field(default_factory=lambda: np.array([0.3, 0.2, 0.93]))  # towards the light
    ambient: float = 0.45
    diffuse: float = 0.6
    brightness: float = 1.0
    spots: list = field(default_factory=list)     # (x, y, sigma, gain) pools of light on the field
    shadow_strength: float = 0.5
    tint: tuple = (1.0, 1.0, 1.0)                 # colour of the hall light


@dataclass
class Scene:
    robot_pose: tuple = (0.0, 0.0, 0.0)
    body: BodyPose = field(default_factory=BodyPose)
    ball: Ball | None = None
    robots: list = field(default_factory=list)
    lighting: Lighting = field(default_factory=Lighting)
    field_variant: int = 0
    grass_rgb: tuple = (0.2, 0.5, 0.18)
    grass_hue_amp: float = 0.15
    line_rgb: tuple = (0.9, 0.9, 0.9)
    floor_rgb: tuple = (0.45, 0.45, 0.47)
    hall_variant: int = 0
    hall_offset: float = 0.0
    wall_x: float = 7.5
    wall_y: float = 6.0
    wall_height: float = 4.0
    hall_brightness: float = 0.8
    ceiling_rgb: tuple = (0.25, 0.25, 0.27)
    scenario: str = "random"
    time: float = 0.0          # seconds since the scenario started
    own: OwnBody | None = field(default_factory=OwnBody)   # our own body (None: not drawn)
    clutter: list = field(default_factory=list)            # clutter.Clutter beside the field
    hard_ball: str | None = None   # one of HARD_BALL_KINDS when sampled as a hard case

    # the ball relative to our robot
    def ball_robot(self) -> tuple[list, list]:
        if self.ball is None:
            return [0.0, 0.0], [0.0, 0.0]
        x, y, th = self.robot_pose
        c, s = math.cos(th), math.sin(th)
        dx, dy = self.ball.x - x, self.ball.y - y
        return ([c * dx + s * dy, -s * dx + c * dy],
                [c * self.ball.vx + s * self.ball.vy, -s * self.ball.vx + c * self.ball.vy])


TEAM_NAMES = list(JERSEY_COLOURS)


def _grass_colour(rng) -> tuple:
    h = rng.uniform(0.23, 0.40)            # yellow-green .. blue-green
    s = rng.uniform(0.45, 0.85)
    v = rng.uniform(0.35, 0.65)
    return colorsys.hsv_to_rgb(h, s, v)


def sample_lighting(rng) -> Lighting:
    az = rng.uniform(0, 2 * math.pi)
    el = math.radians(rng.uniform(35, 88))
    sun = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
    spots = []
    for _ in range(int(rng.integers(0, 6))):
        spots.append((rng.uniform(-5, 5), rng.uniform(-3.5, 3.5), rng.uniform(0.8, 3.0),
                      rng.uniform(-0.25, 0.35)))
    warm = rng.uniform(-0.08, 0.08)
    lig = Lighting(sun, rng.uniform(0.3, 0.6), rng.uniform(0.45, 0.8), rng.uniform(0.8, 1.2),
                   spots, rng.uniform(0.3, 0.7), (1 + warm, 1.0, 1 - warm))
    r = rng.random()
    if r < 0.12:          # a dark hall (real halls often are): 45-75 % of the light
        lig.brightness *= rng.uniform(0.45, 0.75)
    elif r < 0.17:        # a bright one
        lig.brightness *= rng.uniform(1.15, 1.35)
    if rng.random() < 0.08:   # strongly coloured hall light (sodium / LED casts)
        c = rng.uniform(-0.2, 0.2)
        lig.tint = (1 + c, 1.0 + rng.uniform(-0.05, 0.05), 1 - c)
    return lig


def ball_in_view_position(rng, body, robot_pose, camera, margin=0.15, border=None):
    """A ball position on the ground (field frame) whose centre projects into (or just
    outside) the image of ``camera``; None if the sampled ray misses the field. With
    ``border`` (a share of the image side) the centre lies within that distance of one of the
    four image edges, inside or outside (a ball the image border cuts)."""
    view = make_view(body, camera, robot_pose)
    w, h = view.intr.width, view.intr.height
    if border is None:
        u = rng.uniform(-margin * w, (1 + margin) * w)
        v = rng.uniform(-margin * h, (1 + margin) * h)
    else:
        edge, t, off = int(rng.integers(4)), rng.uniform(0, 1), rng.uniform(-border, border)
        u = (t if edge < 2 else (edge - 2) + off) * w
        v = (edge + off if edge < 2 else t) * h
    d = view.pixel_ray_cam(u, v) @ view.R_f.T
    oz = view.t_f[2] - BALL_RADIUS
    if d[2] >= -1e-6:
        return None
    s = -oz / d[2]
    p = view.t_f + s * d
    dist = math.hypot(p[0] - robot_pose[0], p[1] - robot_pose[1])
    if _in_own_feet(p, robot_pose):
        return None
    if dist < 0.12 or dist > 10.5 or abs(p[0]) > F.CARPET_X - 0.1 or abs(p[1]) > F.CARPET_Y - 0.1:
        return None
    return float(p[0]), float(p[1])


def _in_own_feet(p, robot_pose) -> bool:
    """A ball at field point p would overlap our own feet (they cover x -0.06..0.11 m,
    |y| < 0.1 m in the robot frame, plus a walking stagger)."""
    x, y, th = robot_pose
    c, s = math.cos(th), math.sin(th)
    dx, dy = p[0] - x, p[1] - y
    fx, fy = c * dx + s * dy, -s * dx + c * dy
    r = BALL_RADIUS + 0.005
    return -0.1 - r < fx < 0.14 + r and abs(fy) < 0.1 + r


def sample_robots(rng, n, robot_pose, ball, teams, start_obj=1, camera_hint=None, body=None):
    robots = []
    taken = [(robot_pose[0], robot_pose[1], 0.3)]
    if ball is not None:
        taken.append((ball.x, ball.y, 0.1))
    for k in range(n):
        for _try in range(20):
            mode = rng.random()
            if mode < 0.25 and ball is not None:
                # near the ball: in front of, behind or next to it (occlusions, feet beside balls)
                a = rng.uniform(0, 2 * math.pi)
                r = rng.uniform(0.12, 0.6)
                x, y = ball.x + r * math.cos(a), ball.y + r * math.sin(a)
            elif mode < 0.5 and camera_hint is not None and body is not None:
                p = ball_in_view_position(rng, body, robot_pose, camera_hint, margin=0.3)
                if p is None:
                    continue
                x, y = p
            else:
                x, y = rng.uniform(-F.CARPET_X + 0.3, F.CARPET_X - 0.3), rng.uniform(
                    -F.CARPET_Y + 0.3, F.CARPET_Y - 0.3)
            fallen = 0 if rng.random() > 0.06 else int(rng.choice([-1, 1]))
            rad = 0.35 if fallen else 0.14
            if all(math.hypot(x - tx, y - ty) > rad + tr for tx, ty, tr in taken):
                taken.append((x, y, rad))
                robots.append(_random_robot(rng, x, y, teams, start_obj + k, fallen))
                break
    return robots


def _random_robot(rng, x, y, teams, obj, fallen=0) -> Robot:
    team = teams[int(rng.random() < 0.5)]
    return Robot(x, y, rng.uniform(-math.pi, math.pi), team, obj,
                 crouch=rng.uniform(0.0, 0.045), fallen=fallen,
                 white=rng.uniform(0.78, 0.92), grey=rng.uniform(0.4, 0.6),
                 arm_out=rng.uniform(0.0, 0.03))


HARD_BALL_KINDS = ("border", "far", "behind_robot")


def _hard_ball_position(rng, body, robot_pose, kind):
    """A ball the detector finds hard: cut by the image border (either camera), far
    away in the top camera (3.5 m and more), or in view with a robot placed in front of it."""
    for _ in range(40):
        if kind == "border":
            cam = CAMERA_TOP if rng.random() < 0.5 else CAMERA_BOTTOM
            pos = ball_in_view_position(rng, body, robot_pose, cam, border=0.05)
        else:
            cam = CAMERA_TOP
            pos = ball_in_view_position(rng, body, robot_pose, cam, margin=0.0)
            if pos is not None and kind == "far" and \
                    math.hypot(pos[0] - robot_pose[0], pos[1] - robot_pose[1]) < 3.5:
                pos = None
        if pos is not None:
            return pos, cam
    return None, None


def _robot_in_front_of_ball(rng, scene: Scene, teams) -> None:
    """Put a robot on the line from our robot to the ball, 35-75 % of the way and 0-0.2 m to
    the side, so that it covers part of (or all of) the ball in the top camera."""
    x0, y0, _ = scene.robot_pose
    bx, by = scene.ball.x, scene.ball.y
    d = math.hypot(bx - x0, by - y0)
    if d < 0.7:
        return
    f, side = rng.uniform(0.35, 0.75), rng.uniform(-0.2, 0.2)
    ux, uy = (bx - x0) / d, (by - y0) / d
    x, y = x0 + f * (bx - x0) - side * uy, y0 + f * (by - y0) + side * ux
    scene.robots = [r for r in scene.robots if math.hypot(r.x - x, r.y - y) > 0.3]
    scene.robots.append(_random_robot(rng, x, y, teams, 1 + len(scene.robots)))


def sample_environment(rng, scene: Scene) -> None:
    """Field, hall and lighting appearance (shared by all scenarios)."""
    scene.field_variant = int(rng.integers(F.N_FIELD_VARIANTS))
    scene.grass_rgb = _grass_colour(rng)
    scene.grass_hue_amp = rng.uniform(0.05, 0.3)
    lw = rng.uniform(0.8, 0.97)
    scene.line_rgb = (lw, lw, lw * rng.uniform(0.97, 1.02))
    f = rng.uniform(0.2, 0.7)
    scene.floor_rgb = tuple(np.clip(f * np.array([1.0, rng.uniform(0.9, 1.05), rng.uniform(0.85, 1.15)]), 0, 1))
    scene.hall_variant = int(rng.integers(H.N_HALL_VARIANTS))
    scene.hall_offset = rng.uniform(0, H.PANO_LENGTH)
    scene.wall_x = F.CARPET_X + rng.uniform(0.4, 3.0)
    scene.wall_y = F.CARPET_Y + rng.uniform(0.4, 3.0)
    scene.wall_height = rng.uniform(2.8, H.PANO_HEIGHT)
    scene.hall_brightness = rng.uniform(0.55, 1.0)
    c = rng.uniform(0.1, 0.45)
    scene.ceiling_rgb = (c, c, c * 1.05)
    scene.lighting = sample_lighting(rng)


def sample_ball_appearance(rng, ball: Ball) -> None:
    ball.rotation = random_rotation(rng)
    ball.white = rng.uniform(0.85, 0.97)
    ball.black = rng.uniform(0.03, 0.12)


def sample_random_scene(rng: np.random.Generator, hard_balls: float = 0.0) -> Scene:
    """An independent random scene (the ``random`` scenario, the training-data default).

    ``hard_balls``: the share of scenes whose ball is one of HARD_BALL_KINDS (the hard-case data
    lever). At 0 no extra random numbers are drawn, so every seed's scenes stay as they were."""
    s = Scene()
    sample_environment(rng, s)
    s.robot_pose = (rng.uniform(-F.FIELD_LENGTH / 2, F.FIELD_LENGTH / 2),
                    rng.uniform(-F.FIELD_WIDTH / 2, F.FIELD_WIDTH / 2), rng.uniform(-math.pi, math.pi))
    s.body = sample_body(rng)
    target = CAMERA_TOP if rng.random() < 0.5 else CAMERA_BOTTOM
    s.ball = None
    hard = None
    if hard_balls > 0 and rng.random() < hard_balls:
        hard = HARD_BALL_KINDS[int(rng.integers(len(HARD_BALL_KINDS)))]
        pos, cam = _hard_ball_position(rng, s.body, s.robot_pose, hard)
        if pos is None:
            hard = None          # no such ball from this pose: the ordinary draw below
        else:
            target = cam
    r = 0.0 if hard else rng.random()
    if r < 0.9:
        if not hard:
            pos = None
            if r < 0.75:
                for _ in range(10):
                    pos = ball_in_view_position(rng, s.body, s.robot_pose, target)
                    if pos is not None:
                        break
            if pos is None:
                pos = (rng.uniform(-F.FIELD_LENGTH / 2, F.FIELD_LENGTH / 2),
                       rng.uniform(-F.FIELD_WIDTH / 2, F.FIELD_WIDTH / 2))
        s.ball = Ball(*pos)
        if rng.random() < 0.35:
            sp = rng.uniform(0.2, 3.0)
            a = rng.uniform(-math.pi, math.pi)
            s.ball.vx, s.ball.vy = sp * math.cos(a), sp * math.sin(a)
        sample_ball_appearance(rng, s.ball)
    n = int(rng.choice(10, p=[0.06, 0.1, 0.14, 0.14, 0.14, 0.12, 0.1, 0.08, 0.06, 0.06]))
    teams = list(rng.choice(TEAM_NAMES, 2, replace=False))
    s.robots = sample_robots(rng, n, s.robot_pose, s.ball, teams, camera_hint=target, body=s.body)
    if hard == "behind_robot":      # (a hard kind always has its ball)
        _robot_in_front_of_ball(rng, s, teams)
    s.hard_ball = hard
    # drawn last, so that everything above stays as it was for a seed
    s.own = sample_own(rng, s.body.walking)
    s.clutter = sample_clutter(rng, s)
    return s
