"""Scene objects as ray-castable primitives: the ball pattern, NAO robots, goals.

Every primitive is defined in a local frame (rotation ``R`` local -> field,
centre ``c`` in the field frame) so that rays can be intersected analytically.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import field as F
from .camera import rot_y, rot_z


def _ball_radius() -> float:
    """The ball's radius from config/ball.toml, its one home (the C++ modules' ballRadius default
    is generated from the same file)."""
    import tomllib

    from eeball import paths
    with open(paths.config_dir() / "ball.toml", "rb") as f:
        return float(tomllib.load(f)["radius"])


BALL_RADIUS = _ball_radius()  # m

# --------------------------------------------------------------------------- ball pattern


def _icosahedron() -> np.ndarray:
    p = (1 + 5 ** 0.5) / 2
    v = []
    for a in (-1, 1):
        for b in (-p, p):
            v += [(0, a, b), (a, b, 0), (b, 0, a)]
    v = np.array(v, float)
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def _pentagon_planes():
    """Truncated icosahedron: the 12 black pentagons sit on the icosahedron's vertices,
    their corners one third along each edge. Returns the centres (12, 3) and the inward
    edge-plane normals (12, 5, 3): a direction p is in pentagon k iff all p . n >= 0."""
    v = _icosahedron()
    d = v @ v.T
    edge = np.sort(d, axis=1)[:, -2].max()
    normals = np.zeros((12, 5, 3))
    for k in range(12):
        nb = np.where(np.abs(d[k] - edge) < 1e-6)[0]
        assert len(nb) == 5
        corners = v[k] + (v[nb] - v[k]) / 3.0
        # order the corners around the centre
        e1 = corners[0] - v[k] * (corners[0] @ v[k])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(v[k], e1)
        ang = np.arctan2((corners - v[k]) @ e2, (corners - v[k]) @ e1)
        corners = corners[np.argsort(ang)]
        for j in range(5):
            n = np.cross(corners[j], corners[(j + 1) % 5])
            if n @ v[k] < 0:
                n = -n
            normals[k, j] = n / np.linalg.norm(n)
    return v, normals


PENTAGON_CENTRES, PENTAGON_NORMALS = _pentagon_planes()


def ball_pattern(p: np.ndarray) -> np.ndarray:
    """Directions (N, 3) in the ball frame -> True where the surface is black."""
    k = np.argmax(p @ PENTAGON_CENTRES.T, axis=1)
    n = PENTAGON_NORMALS[k]                                   # (N, 5, 3)
    return np.all(np.einsum("nkj,nj->nk", n, p) >= 0, axis=1)


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    q = rng.standard_normal(4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    n = np.linalg.norm(axis)
    if n < 1e-12 or abs(angle) < 1e-12:
        return np.eye(3)
    k = np.asarray(axis, float) / n
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


# --------------------------------------------------------------------------- primitives

@dataclass
class Prim:
    kind: str                 # "ellipsoid", "cylinder" (local z axis, no caps) or "box"
    c: np.ndarray             # centre, field frame
    R: np.ndarray             # local -> field rotation
    size: np.ndarray          # ellipsoid, box: semi-axes; cylinder: (radius, radius, half length)
    colour: np.ndarray        # albedo RGB 0..1
    obj: int                  # object id (robots 1.., goals 100..)
    material: str = "plastic"  # "plastic", "matte", "head"
    extent: float = field(init=False)

    def __post_init__(self):
        self.extent = float(np.max(self.size)) * (1.0 if self.kind == "ellipsoid" else 1.5 if self.kind == "cylinder" else 1.75)

    def corners(self) -> np.ndarray:
        s = self.size
        sx, sy, sz = (s[0], s[0], s[2]) if self.kind == "cylinder" else (s[0], s[1], s[2])
        c = np.array([[a, b, d] for a in (-sx, sx) for b in (-sy, sy) for d in (-sz, sz)])
        return self.c + c @ self.R.T

    def intersect(self, o, dx, dy, dz):
        """Rays o + t d (d given as three float32 (N,) arrays) -> (t (N,), local hit point
        as three arrays); t = inf on a miss."""
        R = self.R
        ol = [float(v) for v in (np.asarray(o, float) - self.c) @ R]
        lx = dx * np.float32(R[0, 0]) + dy * np.float32(R[1, 0]) + dz * np.float32(R[2, 0])
        ly = dx * np.float32(R[0, 1]) + dy * np.float32(R[1, 1]) + dz * np.float32(R[2, 1])
        lz = dx * np.float32(R[0, 2]) + dy * np.float32(R[1, 2]) + dz * np.float32(R[2, 2])
        if self.kind == "box":
            return self._intersect_box(ol, lx, ly, lz)
        if self.kind == "ellipsoid":
            sx, sy, sz = (float(v) for v in self.size)
            ox, oy, oz = ol[0] / sx, ol[1] / sy, ol[2] / sz
            ex, ey, ez = lx * (1 / sx), ly * (1 / sy), lz * (1 / sz)
            a = ex * ex + ey * ey + ez * ez
            b = 2 * (ex * ox + ey * oy + ez * oz)
            cc = ox * ox + oy * oy + oz * oz - 1
        else:
            r = float(self.size[0])
            a = lx * lx + ly * ly
            b = 2 * (lx * ol[0] + ly * ol[1])
            cc = ol[0] ** 2 + ol[1] ** 2 - r * r
        disc = b * b - (4 * cc) * a
        hit = disc >= 0
        with np.errstate(invalid="ignore", divide="ignore"):
            t = (-b - np.sqrt(np.maximum(disc, 0))) / (2 * a)
        px, py, pz = ol[0] + t * lx, ol[1] + t * ly, ol[2] + t * lz
        if self.kind == "cylinder":
            hit &= np.abs(pz) <= float(self.size[2])
        hit &= t > 0
        return np.where(hit, t, np.float32(np.inf)), (px, py, pz)

    def _intersect_box(self, ol, lx, ly, lz):
        """Slab test against the box [-size, size] (local frame)."""
        tn = tf = None
        with np.errstate(invalid="ignore", divide="ignore"):
            for o, l, sz in zip(ol, (lx, ly, lz), (float(v) for v in self.size)):
                inv = np.float32(1.0) / l
                t1 = (-sz - o) * inv
                t2 = (sz - o) * inv
                lo, hi = np.minimum(t1, t2), np.maximum(t1, t2)
                tn = lo if tn is None else np.maximum(tn, lo)
                tf = hi if tf is None else np.minimum(tf, hi)
        hit = (tn <= tf) & (tn > 0)
        t = np.where(hit, tn, np.float32(np.inf))
        tt = np.where(hit, tn, np.float32(0))
        return t, (ol[0] + tt * lx, ol[1] + tt * ly, ol[2] + tt * lz)

    def normal(self, p: np.ndarray) -> np.ndarray:
        """Local hit points (N, 3) -> unit normals in the field frame (N, 3)."""
        if self.kind == "box":
            q = p / self.size.astype(np.float32)
            k = np.argmax(np.abs(q), axis=1)
            n = np.zeros_like(p)
            n[np.arange(len(p)), k] = np.sign(q[np.arange(len(p)), k])
        elif self.kind == "ellipsoid":
            n = p / (self.size ** 2).astype(np.float32)
        else:
            n = p.copy()
            n[:, 2] = 0
        n = n @ self.R.T.astype(np.float32)
        return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-9)


# --------------------------------------------------------------------------- NAO robot

JERSEY_COLOURS = {
    "blue": (0.08, 0.2, 0.75), "red": (0.8, 0.08, 0.08), "yellow": (0.95, 0.8, 0.05),
    "black": (0.06, 0.06, 0.07), "white": (0.92, 0.92, 0.92), "green": (0.1, 0.55, 0.15),
    "orange": (0.95, 0.45, 0.05), "purple": (0.45, 0.12, 0.6), "brown": (0.4, 0.25, 0.1),
    "gray": (0.45, 0.45, 0.47),
}

# (name, centre xyz, semi-axes xyz, colour key, material) for a standing NAO, local frame
_NAO_PARTS = [   # proportions of a standing NAO V6 (574 mm; ankle 45 mm, knee 148 mm, hip 250 mm)
    ("foot_l", (0.025, 0.05, 0.024), (0.085, 0.046, 0.022), "white", "plastic"),
    ("foot_r", (0.025, -0.05, 0.024), (0.085, 0.046, 0.022), "white", "plastic"),
    ("sole_l", (0.025, 0.05, 0.007), (0.082, 0.044, 0.007), "dark", "matte"),
    ("sole_r", (0.025, -0.05, 0.007), (0.082, 0.044, 0.007), "dark", "matte"),
    ("ankle_l", (0.0, 0.05, 0.05), (0.035, 0.034, 0.025), "grey", "plastic"),
    ("ankle_r", (0.0, -0.05, 0.05), (0.035, 0.034, 0.025), "grey", "plastic"),
    ("shin_l", (0.008, 0.05, 0.1), (0.048, 0.043, 0.062), "white", "plastic"),
    ("shin_r", (0.008, -0.05, 0.1), (0.048, 0.043, 0.062), "white", "plastic"),
    ("knee_l", (0.025, 0.05, 0.15), (0.035, 0.04, 0.03), "grey", "plastic"),
    ("knee_r", (0.025, -0.05, 0.15), (0.035, 0.04, 0.03), "grey", "plastic"),
    ("thigh_l", (0.005, 0.05, 0.205), (0.05, 0.046, 0.065), "white", "plastic"),
    ("thigh_r", (0.005, -0.05, 0.205), (0.05, 0.046, 0.065), "white", "plastic"),
    ("hip", (0.0, 0.0, 0.275), (0.055, 0.095, 0.04), "grey", "plastic"),
    ("torso", (0.0, 0.0, 0.37), (0.07, 0.09, 0.09), "jersey", "matte"),
    ("chest", (0.038, 0.0, 0.395), (0.042, 0.072, 0.06), "white", "plastic"),
    ("shoulder_l", (0.0, 0.1, 0.43), (0.042, 0.042, 0.036), "white", "plastic"),
    ("shoulder_r", (0.0, -0.1, 0.43), (0.042, 0.042, 0.036), "white", "plastic"),
    ("uarm_l", (0.01, 0.112, 0.37), (0.036, 0.033, 0.06), "white", "plastic"),
    ("uarm_r", (0.01, -0.112, 0.37), (0.036, 0.033, 0.06), "white", "plastic"),
    ("farm_l", (0.035, 0.115, 0.28), (0.04, 0.03, 0.06), "grey", "plastic"),
    ("farm_r", (0.035, -0.115, 0.28), (0.04, 0.03, 0.06), "grey", "plastic"),
    ("neck", (0.0, 0.0, 0.46), (0.028, 0.028, 0.025), "dark", "matte"),
    ("head", (0.005, 0.0, 0.515), (0.068, 0.066, 0.06), "white", "head"),
    ("ear_l", (0.0, 0.066, 0.515), (0.03, 0.012, 0.03), "grey", "plastic"),
    ("ear_r", (0.0, -0.066, 0.515), (0.03, 0.012, 0.03), "grey", "plastic"),
]


_P_NAMES = [p[0] for p in _NAO_PARTS]
_P_C = np.array([p[1] for p in _NAO_PARTS], float)
_P_S = np.array([p[2] for p in _NAO_PARTS], float)
_P_KEY = [p[3] for p in _NAO_PARTS]
_P_KS = np.array([0.06 if p[4] == "matte" else 0.35 for p in _NAO_PARTS], np.float32)
_P_HEAD = np.array([p[4] == "head" for p in _NAO_PARTS])
_P_LOWER = np.array([n.startswith(("foot", "sole", "ankle", "shin", "knee")) for n in _P_NAMES])
_P_KNEE = np.array([n.startswith(("knee", "thigh")) for n in _P_NAMES])
_P_ARM = np.array([n.startswith(("uarm", "farm")) for n in _P_NAMES])


@dataclass
class Robot:
    x: float
    y: float
    theta: float
    jersey: str
    obj: int
    crouch: float = 0.0        # knee bend: lowers everything above the knees (m)
    fallen: int = 0            # 0 upright, +1 lying on its back, -1 on its front
    white: float = 0.86        # shade of the white parts
    grey: float = 0.5
    arm_out: float = 0.0

    def prims(self) -> list[Prim]:
        rb = rot_z(self.theta)
        base = np.array([self.x, self.y, 0.0])
        if self.fallen:
            rb = rb @ rot_y(-self.fallen * math.pi / 2)
            base = base + np.array([0, 0, 0.075])
        cols = {"white": np.full(3, self.white), "grey": np.full(3, self.grey),
                "dark": np.full(3, 0.13), "jersey": np.asarray(JERSEY_COLOURS[self.jersey])}
        out = []
        for name, c, s, ck, mat in _NAO_PARTS:
            c = np.array(c, float)
            if not name.startswith(("foot", "sole", "ankle", "shin", "knee")):
                c[2] -= self.crouch
            if name.startswith(("knee", "thigh")):
                c[0] += self.crouch * 0.6
            if name.startswith(("uarm", "farm")):
                c[1] += np.sign(c[1]) * self.arm_out
            out.append(Prim("ellipsoid", base + rb @ c, rb, np.array(s, float), cols[ck],
                            self.obj, mat))
        return out

    def part_arrays(self):
        """Vectorised parts: (R local->field, centres (K, 3) field, semi-axes (K, 3),
        albedo (K, 3), specular (K,), head mask (K,))."""
        rb = rot_z(self.theta)
        base = np.array([self.x, self.y, 0.0])
        if self.fallen:
            rb = rb @ rot_y(-self.fallen * math.pi / 2)
            base = base + np.array([0, 0, 0.075])
        c = _P_C.copy()
        c[~_P_LOWER, 2] -= self.crouch
        c[_P_KNEE, 0] += self.crouch * 0.6
        c[_P_ARM, 1] += np.sign(c[_P_ARM, 1]) * self.arm_out
        cols = {"white": (self.white,) * 3, "grey": (self.grey,) * 3, "dark": (0.13,) * 3,
                "jersey": JERSEY_COLOURS[self.jersey]}
        alb = np.array([cols[k] for k in _P_KEY], np.float32)
        return rb, base + c @ rb.T, _P_S, alb, _P_KS, _P_HEAD

    def bounds(self) -> np.ndarray:
        """Corners of a box (field frame) that contains the whole robot."""
        r = 0.4 if self.fallen else 0.16
        top = 0.2 if self.fallen else 0.6
        return np.array([[self.x + sx * r, self.y + sy * r, z] for sx in (-1, 1) for sy in (-1, 1)
                         for z in (0.0, top)])

    def footprint(self) -> tuple[np.ndarray, float, float]:
        """Shadow ellipse on the ground: centre (field), semi-axes along the robot x, y."""
        if self.fallen:
            return np.array([self.x, self.y]) - 0.25 * self.fallen * np.array(
                [math.cos(self.theta), math.sin(self.theta)]), 0.32, 0.16
        return np.array([self.x + 0.02 * math.cos(self.theta),
                         self.y + 0.02 * math.sin(self.theta)]), 0.14, 0.14


def goal_prims(obj_base: int = 100) -> list[Prim]:
    out = []
    r = F.GOAL_POST_D / 2
    white = np.full(3, 0.93)
    for k, s in enumerate((-1, 1)):
        x = s * (F.FIELD_LENGTH / 2 + r)
        for y in (-F.GOAL_WIDTH / 2, F.GOAL_WIDTH / 2):
            out.append(Prim("cylinder", np.array([x, y, (F.GOAL_HEIGHT + r) / 2]), np.eye(3),
                            np.array([r, r, (F.GOAL_HEIGHT + r) / 2]), white, obj_base + k))
        out.append(Prim("cylinder", np.array([x, 0.0, F.GOAL_HEIGHT]),
                        np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]], float),
                        np.array([r, r, F.GOAL_WIDTH / 2 + r]), white, obj_base + k))
        # ground frame of the net: two side bars and a back bar
        xb = s * (F.FIELD_LENGTH / 2 + F.GOAL_DEPTH)
        for y in (-F.GOAL_WIDTH / 2, F.GOAL_WIDTH / 2):
            out.append(Prim("cylinder", np.array([(x + xb) / 2, y, 0.015]),
                            np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], float),
                            np.array([0.015, 0.015, abs(xb - x) / 2]), np.full(3, 0.8), obj_base + k))
        out.append(Prim("cylinder", np.array([xb, 0.0, 0.015]),
                        np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]], float),
                        np.array([0.015, 0.015, F.GOAL_WIDTH / 2]), np.full(3, 0.8), obj_base + k))
    return out


def net_planes() -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Net rectangles (origin, edge a, edge b) in the field frame."""
    out = []
    for s in (-1, 1):
        x0 = s * (F.FIELD_LENGTH / 2 + F.GOAL_POST_D / 2)
        xb = s * (F.FIELD_LENGTH / 2 + F.GOAL_DEPTH)
        w, h = F.GOAL_WIDTH / 2, F.GOAL_HEIGHT
        out.append((np.array([xb, -w, 0.0]), np.array([0, 2 * w, 0.0]), np.array([0, 0, h])))
        for y in (-w, w):
            out.append((np.array([x0, y, 0.0]), np.array([xb - x0, 0, 0.0]), np.array([0, 0, h])))
        out.append((np.array([x0, -w, h]), np.array([xb - x0, 0, 0.0]), np.array([0, 2 * w, 0.0])))
    return out
