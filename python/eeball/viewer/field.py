"""The SPL field (9 m x 6 m between the line centres) as polylines for a top-down plot, and
robot-relative -> field coordinates.

Field frame: origin at the centre spot, x towards the opponent goal, y left (the simulator's,
eeball.sim.field). The plot is a rerun 2D view, whose y axis points down; everything is logged
with y negated so that the field appears as seen from above with +y up (``plot``)."""
from __future__ import annotations

import math

import numpy as np

FIELD_LENGTH, FIELD_WIDTH = 9.0, 6.0
BORDER = 0.7
PENALTY_AREA = (1.65, 4.0)   # depth, width
GOAL_AREA = (0.6, 2.2)
PENALTY_MARK_DIST = 1.3      # from the goal line
CENTER_CIRCLE_D = 1.5
GOAL_WIDTH, GOAL_DEPTH = 1.5, 0.5


def plot(xy) -> np.ndarray:
    """Field (x, y) points (..., 2) -> plot coordinates (x, -y)."""
    a = np.array(xy, dtype=np.float64)
    a[..., 1] *= -1.0
    return a


def lines() -> list[np.ndarray]:
    """The field lines, goals and the carpet edge as polylines in field coordinates."""
    L, W = FIELD_LENGTH / 2, FIELD_WIDTH / 2
    strips = [np.array([(-L, -W), (L, -W), (L, W), (-L, W), (-L, -W)]),   # outer lines
              np.array([(0, -W), (0, W)])]                                 # halfway line
    t = np.linspace(0, 2 * math.pi, 65)
    r = CENTER_CIRCLE_D / 2
    strips.append(np.stack([r * np.cos(t), r * np.sin(t)], axis=1))
    strips.append(np.array([(-0.05, 0), (0.05, 0)]))                     # centre mark
    for s in (-1, 1):
        for depth, width in (PENALTY_AREA, GOAL_AREA):
            x0, x1 = s * L, s * (L - depth)
            strips.append(np.array([(x0, -width / 2), (x1, -width / 2), (x1, width / 2), (x0, width / 2)]))
        px = s * (L - PENALTY_MARK_DIST)
        strips += [np.array([(px - 0.05, 0), (px + 0.05, 0)]), np.array([(px, -0.05), (px, 0.05)])]
    return strips


def goals() -> list[np.ndarray]:
    L, g = FIELD_LENGTH / 2, GOAL_WIDTH / 2
    return [np.array([(s * L, -g), (s * (L + GOAL_DEPTH), -g), (s * (L + GOAL_DEPTH), g), (s * L, g)])
            for s in (-1, 1)]


def carpet() -> np.ndarray:
    X, Y = FIELD_LENGTH / 2 + BORDER, FIELD_WIDTH / 2 + BORDER
    return np.array([(-X, -Y), (X, -Y), (X, Y), (-X, Y), (-X, -Y)])


def to_field(pose, xy) -> np.ndarray:
    """Robot-relative (x, y) -> field coordinates for a robot at pose (x, y, theta)."""
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    p = np.asarray(xy, dtype=np.float64)
    return np.array([x + c * p[0] - s * p[1], y + s * p[0] + c * p[1]])


def rotate(pose, v) -> np.ndarray:
    """A robot-relative vector (velocity) in field axes."""
    th = pose[2]
    c, s = math.cos(th), math.sin(th)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def covariance_ellipse(pose, center_field, cov_robot_2x2, sigmas: float = 2.0, n: int = 33) -> np.ndarray | None:
    """The sigmas-sigma ellipse of a robot-relative 2x2 position covariance, as a closed
    polyline in field coordinates (None when the covariance is not positive semi-definite)."""
    c = np.asarray(cov_robot_2x2, dtype=np.float64).reshape(2, 2)
    if not np.all(np.isfinite(c)):
        return None
    c = 0.5 * (c + c.T)
    w, v = np.linalg.eigh(c)
    if w[0] < -1e-12:
        return None
    t = np.linspace(0, 2 * math.pi, n)
    circle = np.stack([np.cos(t), np.sin(t)])                  # 2 x n
    pts = (v @ (sigmas * np.sqrt(np.maximum(w, 0.0))[:, None] * circle)).T
    th = pose[2]
    R = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
    return np.asarray(center_field) + pts @ R.T
