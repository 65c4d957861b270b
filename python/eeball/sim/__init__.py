"""Scene simulator for NAO V6 camera images with ground truth (see docs/simulator.md).

Python API (used by the dataset builder)::

    from eeball import sim
    rgb, fields, gt = sim.render_frame(seed, index, camera)   # camera 0 = top, 1 = bottom

``rgb`` is uint8 RGB (H, W, 3) after the YUYV round trip, ``fields`` the image_t fields
(width, height, fx, fy, cx, cy, rotation, translation, camera) and ``gt`` the ground
truth dict written to frames.jsonl.  Frame ``index`` of ``seed`` is the same whatever
else is rendered.
"""
from __future__ import annotations

import numpy as np

from .camera import CAMERA_BOTTOM, CAMERA_NAMES, CAMERA_TOP  # noqa: F401
from .render import Frame, Renderer  # noqa: F401
from .scene import Scene, sample_random_scene  # noqa: F401

FORMAT = "eeball-sim-v1"
UTIME_BASE = 1_767_225_600_000_000     # 2026-01-01T00:00:00Z, for files
FILE_RATE = 30.0

_renderer = Renderer()


def scene_rng(seed: int, index: int) -> np.random.Generator:
    return np.random.default_rng([int(seed), int(index), 0])


def camera_rng(seed: int, index: int, camera: int) -> np.random.Generator:
    return np.random.default_rng([int(seed), int(index), 1, int(camera)])


def random_scene(seed: int, index: int, hard_balls: float = 0.0) -> Scene:
    return sample_random_scene(scene_rng(seed, index), hard_balls)


def file_utime(index: int) -> int:
    return UTIME_BASE + int(round(index * 1e6 / FILE_RATE))


def render_frame_full(seed: int, index: int, camera: int, clean: bool = False,
                      renderer: Renderer | None = None, hard_balls: float = 0.0) -> Frame:
    scene = random_scene(seed, index, hard_balls)
    f = (renderer or _renderer).render(scene, camera, camera_rng(seed, index, camera), clean=clean)
    f.gt["scenario"] = "random"
    if scene.hard_ball is not None:
        f.gt["hard_ball"] = scene.hard_ball
    return f


def render_frame(seed: int, index: int, camera: int, clean: bool = False, hard_balls: float = 0.0):
    """-> (rgb uint8 (H, W, 3), image_t fields dict, ground-truth dict)."""
    f = render_frame_full(seed, index, camera, clean, hard_balls=hard_balls)
    return f.rgb, f.fields, f.gt
