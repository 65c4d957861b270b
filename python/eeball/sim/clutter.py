"""Things real halls have beside the field: black-and-white and dark objects on the carpet
outside the field lines (some close to the lines) and on the hall floor: sports bags, chairs
with black legs or wheels, pairs of shoes, boards with black-and-white logos, dark round
discs on the floor (bin lids, robot-charger pads) and bins. The hard negatives of the real
halls: dark round objects on the floor, black-and-white patterns near the field edge.

Everything is built from ``objects.Prim`` (boxes, cylinders, ellipsoids; a disc is a flat
ellipsoid) and drawn from the scene generator, so a seed gives the same objects.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import field as F
from .camera import rot_z
from .objects import Prim

CLUTTER_OBJ = 200                  # object ids 200.. (a ball behind one is concealed)
KINDS = ("bag", "chair", "shoes", "board", "disc", "bin")
KIND_P = (0.2, 0.14, 0.16, 0.14, 0.24, 0.12)
_RX = np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])    # local z -> field -y (a horizontal bar)


@dataclass
class Clutter:
    kind: str
    x: float
    y: float
    yaw: float
    radius: float                  # footprint radius (placement, shadow)
    prims: list = field(default_factory=list)


def _shade(rng, dark: bool) -> np.ndarray:
    if dark:
        v = rng.uniform(0.03, 0.16)
        return np.clip(v * np.array([1.0, rng.uniform(0.9, 1.1), rng.uniform(0.9, 1.25)]), 0, 1)
    v = rng.uniform(0.75, 0.95)
    return np.full(3, v)


def _build(kind: str, rng, obj: int) -> tuple[list, float]:
    """Primitives in the object's local frame (z up, origin on the floor) and its radius."""
    P = []
    I = np.eye(3)

    def box(c, s, col, mat="matte", R=I):
        P.append(Prim("box", np.array(c, float), R, np.array(s, float), col, obj, mat))

    def ell(c, s, col, mat="plastic", R=I):
        P.append(Prim("ellipsoid", np.array(c, float), R, np.array(s, float), col, obj, mat))

    def cyl(c, r, hl, col, R=I, mat="plastic"):
        P.append(Prim("cylinder", np.array(c, float), R, np.array([r, r, hl]), col, obj, mat))
    black = _shade(rng, True)
    white = _shade(rng, False)
    if kind == "bag":                 # sports bag: a dark box, white stripes / logo patch
        a, b, c = rng.uniform(0.18, 0.32), rng.uniform(0.1, 0.17), rng.uniform(0.08, 0.14)
        body = black if rng.random() < 0.75 else white
        other = white if body is black else black
        box((0, 0, c), (a, b, c), body)
        if rng.random() < 0.7:
            w = rng.uniform(0.015, 0.04)
            for xs in ((-0.45 * a, 0.45 * a) if rng.random() < 0.5 else (0.0,)):
                box((xs, 0, c), (w, b + 0.004, c + 0.004), other)
        if rng.random() < 0.5:        # round logo on the side
            r = rng.uniform(0.04, 0.07)
            ell((0.3 * a, b + 0.002, c), (r, 0.004, r), other)
        return P, max(a, b) * 1.1
    if kind == "chair":               # seat, backrest, black legs or an office chair's wheels
        seat = black if rng.random() < 0.6 else _shade(rng, False) * np.array([1, 0.95, 0.9])
        h = rng.uniform(0.42, 0.5)
        box((0, 0, h), (0.22, 0.22, 0.025), seat)
        box((-0.2, 0, h + 0.25), (0.02, 0.21, 0.2), seat)
        leg = _shade(rng, True)
        if rng.random() < 0.5:
            for sx in (-1, 1):
                for sy in (-1, 1):
                    cyl((sx * 0.19, sy * 0.19, h / 2), 0.012, h / 2, leg)
        else:
            cyl((0, 0, (h + 0.1) / 2), 0.025, (h - 0.1) / 2, leg)
            for k in range(5):
                a = 2 * math.pi * k / 5 + rng.uniform(0, 0.3)
                R = rot_z(a) @ np.array([[0, 0, 1.0], [0, 1.0, 0], [-1.0, 0, 0]])   # bar along x
                cyl((0.14 * math.cos(a), 0.14 * math.sin(a), 0.075), 0.015, 0.14, leg, R)
                ell((0.28 * math.cos(a), 0.28 * math.sin(a), 0.03), (0.03, 0.02, 0.03), leg)
        return P, 0.32
    if kind == "shoes":               # a pair (sometimes two pairs), white or black
        for k in range(1 if rng.random() < 0.7 else 2):
            col = white if rng.random() < 0.5 else black
            sole = black if col is white and rng.random() < 0.5 else white * 0.9
            off = np.array([0.0, 0.3 * k])
            for sy in (-1, 1):
                a = rng.uniform(-0.3, 0.3)
                R = rot_z(a)
                c = np.array([rng.uniform(-0.03, 0.03), sy * 0.065, 0.0]) + np.r_[off, 0]
                ell(c + [0, 0, 0.045], (0.13, 0.045, 0.045), col, R=R)
                ell(c + [0, 0, 0.012], (0.135, 0.048, 0.012), sole, "matte", R)
        return P, 0.22 if k == 0 else 0.4
    if kind == "board":               # an upright board with black-and-white logos
        L, H = rng.uniform(0.35, 1.0), rng.uniform(0.2, 0.45)
        base = white if rng.random() < 0.6 else black
        other = black if base is white else white
        box((0, 0, H), (0.02, L, H), base)
        for _ in range(int(rng.integers(1, 4))):
            r = rng.uniform(0.05, min(0.16, 0.8 * H))
            yc = rng.uniform(-L + r, L - r)
            zc = rng.uniform(H - 0.5 * H, H + 0.5 * H)
            ell((0.021, yc, zc), (0.003, r, r), other, "matte")
            if rng.random() < 0.5:    # a ring
                ell((0.024, yc, zc), (0.003, 0.6 * r, 0.6 * r), base, "matte")
        if rng.random() < 0.5:
            box((0.021, rng.uniform(-0.4 * L, 0.4 * L), 0.3 * H), (0.003, 0.4 * L, 0.03), other)
        return P, L
    if kind == "disc":                # dark round thing on the floor (bin lid, charger pad)
        r = rng.uniform(0.08, 0.22)
        t = rng.uniform(0.008, 0.03)
        col = black if rng.random() < 0.85 else _shade(rng, True) + 0.15
        ell((0, 0, 0), (r, r, t), col, "plastic" if rng.random() < 0.5 else "matte")
        if rng.random() < 0.35:       # a lighter ring / logo in the middle
            ell((0, 0, 0.0015), (0.45 * r, 0.45 * r, t), white * rng.uniform(0.5, 1.0), "matte")
        return P, r
    # bin: a dark cylinder with a lid
    r, h = rng.uniform(0.12, 0.2), rng.uniform(0.3, 0.55)
    cyl((0, 0, h / 2), r, h / 2, black)
    ell((0, 0, h), (r * 1.05, r * 1.05, 0.03), _shade(rng, True) if rng.random() < 0.7 else white)
    return P, r


def _place(kind, rng, radius, scene_walls):
    """A floor position outside the field lines, inside the walls, not in a goal."""
    wx, wy = scene_walls
    side = int(rng.integers(4))
    near = kind in ("disc", "shoes", "bag") and rng.random() < 0.4
    line = F.FIELD_LENGTH / 2 if side < 2 else F.FIELD_WIDTH / 2
    wall = (wx if side < 2 else wy) - 0.25 - radius
    lo = 0.07 + radius
    hi = max(lo + 0.01, wall - line)
    d = line + (rng.uniform(lo, min(lo + 0.3, hi)) if near else rng.uniform(lo, hi))
    along = (F.FIELD_WIDTH / 2 + 0.6) if side < 2 else (F.FIELD_LENGTH / 2 + 0.6)
    a = rng.uniform(-along, along)
    sgn = 1 if side % 2 == 0 else -1
    x, y = (sgn * d, a) if side < 2 else (a, sgn * d)
    if side < 2 and abs(y) < F.GOAL_WIDTH / 2 + 0.25 + radius and d < line + F.GOAL_DEPTH + 0.25 + radius:
        return None
    return x, y


def sample_clutter(rng, scene, n: int | None = None) -> list[Clutter]:
    """0-6 objects beside the field (deterministic in rng); keeps clear of our robot,
    the ball, the other robots and each other."""
    if n is None:
        n = int(rng.choice(7, p=[0.2, 0.16, 0.18, 0.16, 0.12, 0.1, 0.08]))
    taken = [(scene.robot_pose[0], scene.robot_pose[1], 0.25)]
    if scene.ball is not None:
        taken.append((scene.ball.x, scene.ball.y, scene.ball.radius + 0.05))
    taken += [(r.x, r.y, 0.4 if r.fallen else 0.2) for r in scene.robots]
    out = []
    for k in range(n):
        kind = KINDS[int(rng.choice(len(KINDS), p=KIND_P))]
        obj = CLUTTER_OBJ + k
        local, radius = _build(kind, rng, obj)
        yaw = rng.uniform(-math.pi, math.pi)
        for _try in range(6):
            p = _place(kind, rng, radius, (scene.wall_x, scene.wall_y))
            if p is None:
                continue
            if all(math.hypot(p[0] - tx, p[1] - ty) > radius + tr for tx, ty, tr in taken):
                break
        else:
            continue
        if kind == "board":          # boards face the field
            yaw = math.atan2(-p[1], -p[0]) if abs(p[0]) > F.FIELD_LENGTH / 2 else (
                -math.pi / 2 if p[1] > 0 else math.pi / 2)
            yaw += rng.uniform(-0.3, 0.3)
        taken.append((p[0], p[1], radius))
        out.append(_posed(kind, local, radius, p[0], p[1], yaw))
    return out


def _posed(kind, local, radius, x, y, yaw) -> Clutter:
    Rz = rot_z(yaw)
    base = np.array([x, y, 0.0])
    prims = [Prim(q.kind, base + Rz @ q.c, Rz @ q.R, q.size, q.colour, q.obj, q.material)
             for q in local]
    return Clutter(kind, float(x), float(y), float(yaw), float(radius), prims)


def make_clutter(kind: str, x: float, y: float, yaw: float, rng, obj: int = CLUTTER_OBJ) -> Clutter:
    """One object of ``kind`` at (x, y) (the mosaic's hand-made scenes, tests)."""
    local, radius = _build(kind, rng, obj)
    return _posed(kind, local, radius, x, y, yaw)
