"""The SPL field as a pre-rendered top-down texture (with a mip pyramid).

Field frame: origin at the centre spot, x towards the opponent goal, y left, z up.
Texture channels (uint8), chosen so that the colour is a linear function of them
(one cv2.transform per frame): 0 grass brightness (128 = nominal) times (1 - line),
1 line coverage (255 = white line), 2 carpet coverage (255 on the carpet, 0 on the
hall floor).  The grass hue varies slowly; it lives in a small separate map
(``hue_map``) that is sampled on the renderer's coarse grid.
"""
from __future__ import annotations

import functools
import math

import cv2
import numpy as np

# SPL field (metres); line centres are placed on these coordinates
FIELD_LENGTH = 9.0
FIELD_WIDTH = 6.0
LINE_WIDTH = 0.05
BORDER = 0.7
PENALTY_AREA = (1.65, 4.0)     # depth, width
GOAL_AREA = (0.6, 2.2)
PENALTY_MARK_DIST = 1.3        # from the goal line
PENALTY_MARK_SIZE = 0.1
CENTER_CIRCLE_D = 1.5
GOAL_WIDTH = 1.5               # between the post centres
GOAL_POST_D = 0.1
GOAL_HEIGHT = 0.8
GOAL_DEPTH = 0.5

CARPET_X = FIELD_LENGTH / 2 + BORDER   # half extents of the carpet
CARPET_Y = FIELD_WIDTH / 2 + BORDER
TEXEL = 0.005                           # metres per texel at mip level 0
MIP_LEVELS = 6
N_FIELD_VARIANTS = 6


def field_to_texel(x, y):
    """Field coordinates (m) -> texel coordinates (col, row) at level 0, cv2.remap convention."""
    return (np.asarray(x) + CARPET_X) / TEXEL - 0.5, (CARPET_Y - np.asarray(y)) / TEXEL - 0.5


def line_segments() -> list[tuple[tuple[float, float], tuple[float, float]]]:
    L, W = FIELD_LENGTH / 2, FIELD_WIDTH / 2
    segs = [((-L, -W), (L, -W)), ((-L, W), (L, W)), ((-L, -W), (-L, W)), ((L, -W), (L, W)),
            ((0, -W), (0, W)), ((-0.05, 0), (0.05, 0))]
    for s in (-1, 1):
        for depth, width in (PENALTY_AREA, GOAL_AREA):
            x0, x1 = s * L, s * (L - depth)
            segs += [((x1, -width / 2), (x1, width / 2)), ((x0, -width / 2), (x1, -width / 2)),
                     ((x0, width / 2), (x1, width / 2))]
        px = s * (L - PENALTY_MARK_DIST)
        h = PENALTY_MARK_SIZE / 2
        segs += [((px - h, 0), (px + h, 0)), ((px, -h), (px, h))]
    return segs


HUE_TEXEL = 0.05


@functools.lru_cache(maxsize=N_FIELD_VARIANTS)
def hue_map(variant: int) -> np.ndarray:
    """Slow grass hue variation (float32, std ~0.17) at HUE_TEXEL metres per texel."""
    rng = np.random.default_rng([7332, variant])
    w = int(round(2 * CARPET_X / HUE_TEXEL))
    h = int(round(2 * CARPET_Y / HUE_TEXEL))
    return np.clip(0.16 * _noise(rng, (h, w), 6.0) + 0.06 * _noise(rng, (h, w), 1.5), -0.5, 0.5)


def _noise(rng, shape, sigma):
    n = rng.standard_normal(shape, dtype=np.float32)
    if sigma > 0:
        n = cv2.GaussianBlur(n, (0, 0), sigma)
        n /= max(float(n.std()), 1e-6)
    return n


def field_texture(variant: int) -> tuple[np.ndarray, ...]:
    """Mip pyramid (tuple of HxWx3 uint8) of one field variant; deterministic per variant
    (not cached: the renderer keeps only the atlas built from it)."""
    rng = np.random.default_rng([7331, variant])
    w = int(round(2 * CARPET_X / TEXEL))
    h = int(round(2 * CARPET_Y / TEXEL))
    # grass brightness: fine fibres, tufts, patches, carpet-roll stripes
    small = (h // 4, w // 4)
    g = 0.55 * _noise(rng, (h, w), 0.6) + 0.35 * _noise(rng, (h, w), 2.0)
    g += cv2.resize(0.4 * _noise(rng, small, 6.0) + rng.uniform(0.15, 0.45) * _noise(rng, small, 40.0), (w, h))
    xs = (np.arange(w) + 0.5) * TEXEL - CARPET_X
    ys = CARPET_Y - (np.arange(h) + 0.5) * TEXEL
    stripe_w = rng.uniform(0.6, 2.0)
    amp = rng.uniform(0.0, 0.8)
    if rng.random() < 0.5:
        stripes = np.sign(np.sin(np.pi * xs / stripe_w))[None, :] * np.ones((h, 1), np.float32)
    else:
        stripes = np.sign(np.sin(np.pi * ys / stripe_w))[:, None] * np.ones((1, w), np.float32)
    g += amp * cv2.GaussianBlur(stripes.astype(np.float32), (0, 0), 3.0)
    grass = np.clip(128 + 13.0 * g, 0, 255).astype(np.uint8)
    # lines, anti-aliased, sub-texel precise (shift = 4 bits)
    lines = np.zeros((h, w), np.uint8)
    sh = 16
    thick = int(round(LINE_WIDTH / TEXEL))

    def pt(x, y):
        c, r = field_to_texel(x, y)
        return int(round((c + 0.5) * sh)), int(round((r + 0.5) * sh))

    for a, b in line_segments():
        cv2.line(lines, pt(*a), pt(*b), 255, thick, cv2.LINE_AA, 4)
    cc = pt(0, 0)
    cv2.circle(lines, cc, int(round(CENTER_CIRCLE_D / 2 / TEXEL * sh)), 255, thick, cv2.LINE_AA, 4)
    # worn / uneven paint: the grass shows through a little
    wear = np.clip(0.9 + 0.08 * _noise(rng, (h, w), 1.5), 0.6, 1.0)
    lines = (lines * wear).astype(np.uint8)
    carpet = np.full((h, w), 255, np.uint8)
    keep = 1.0 - lines.astype(np.float32) / 255.0
    grass = (grass * keep + 0.5).astype(np.uint8)
    tex = np.dstack([grass, lines, carpet])
    pyr = [tex]
    for _ in range(1, MIP_LEVELS):
        pyr.append(cv2.pyrDown(pyr[-1]))
    return tuple(pyr)


CLAMP = 0.6   # ground coordinates beyond the carpet are clamped this far out (all floor)


@functools.lru_cache(maxsize=N_FIELD_VARIANTS)
def field_atlas(variant: int) -> tuple[np.ndarray, np.ndarray]:
    """All mip levels of a variant in one texture, each surrounded by a zero margin wide
    enough for coordinates clamped to CLAMP metres outside the carpet, so that one
    cv2.remap samples every pixel at its own level. Returns (atlas, offsets) with
    offsets[k] = (x, y) of level k's first texel in the atlas."""
    pyr = field_texture(variant)
    margins = [int(math.ceil(CLAMP / (TEXEL * (1 << k)))) + 3 for k in range(len(pyr))]
    h0, w0 = pyr[0].shape[:2]
    m0 = margins[0]
    offsets = np.zeros((len(pyr), 2), np.float32)
    offsets[0] = (m0, m0)
    x = 0
    y = h0 + 2 * m0
    row_h = 0
    for k in range(1, len(pyr)):
        m = margins[k]
        offsets[k] = (x + m, y + m)
        x += pyr[k].shape[1] + 2 * m
        row_h = max(row_h, pyr[k].shape[0] + 2 * m)
    W = max(w0 + 2 * m0, x)
    atlas = np.zeros((y + row_h, W, 3), np.uint8)
    for k, p in enumerate(pyr):
        ox, oy = int(offsets[k, 0]), int(offsets[k, 1])
        atlas[oy:oy + p.shape[0], ox:ox + p.shape[1]] = p
    return atlas, offsets
