"""The simulator's renderer (docs/simulator.md): Renderer.render(scene, camera, rng) -> Frame."""
from __future__ import annotations

import numpy as np

from .. import effects as E
from .. import field as F
from .. import hall as H
from .rays import LOW, ray_plane_t
from .renderer import Frame, Renderer

_ray_plane_t = ray_plane_t   # the name the parallel-ray regression test imports

__all__ = ["Frame", "LOW", "Renderer", "warm_up"]


def warm_up() -> None:
    """Build every cached texture (field variants, hall panoramas, noise bank) now."""
    for v in range(F.N_FIELD_VARIANTS):
        F.field_atlas(v)
        F.hue_map(v)
    for v in range(H.N_HALL_VARIANTS):
        H.hall_panorama(v)
    E.noise_bank()
    E.dither_window(np.random.default_rng(0), 1, 1)
