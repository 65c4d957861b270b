"""What is beyond the field: a panorama of the hall walls (banners, logos, text,
tables, people), mapped onto a box around the carpet.

Panorama coordinates: s (metres along the walls, wraps every PANO_LENGTH) and
z (metres above the floor, row 0 = top = PANO_HEIGHT).
"""
from __future__ import annotations

import functools

import cv2
import numpy as np

PANO_LENGTH = 60.0
PANO_HEIGHT = 4.5
PANO_TEXEL = 0.015
N_HALL_VARIANTS = 8

WORDS = ["RoboCup", "SPL", "NAO", "ROBOCUP 2026", "Nao Devils", "B-Human", "HTWK", "rUNSWift",
         "Standard Platform League", "GO!", "Aldebaran", "SOCCER", "EINDHOVEN", "BORDEAUX",
         "Sponsor", "TU Dortmund", "AI", "FIELD A", "FIELD B", "Team", "www.robocup.org",
         "KICK OFF", "DEMO", "SCHEDULE", "Welcome", "Robots", "Hall 3", "EXIT"]
FONTS = [cv2.FONT_HERSHEY_SIMPLEX, cv2.FONT_HERSHEY_DUPLEX, cv2.FONT_HERSHEY_TRIPLEX,
         cv2.FONT_HERSHEY_COMPLEX, cv2.FONT_HERSHEY_PLAIN]

WALL_COLOURS = [(200, 200, 195), (225, 220, 205), (150, 150, 155), (40, 40, 50), (30, 45, 90),
                (160, 120, 85), (235, 235, 235), (95, 100, 110), (120, 30, 30)]
CLOTHES = [(20, 20, 25), (40, 50, 90), (30, 60, 140), (200, 200, 200), (240, 240, 240),
           (150, 20, 20), (230, 200, 40), (30, 110, 50), (90, 90, 90), (200, 90, 20),
           (70, 40, 100), (120, 90, 60), (250, 250, 250), (10, 10, 10)]
TROUSERS = [(30, 40, 70), (20, 20, 25), (60, 60, 65), (140, 120, 90), (45, 60, 110), (80, 80, 85)]
SHOES = [(245, 245, 245), (20, 20, 20), (235, 235, 230), (60, 60, 60), (200, 40, 40), (240, 240, 240)]
SKIN = [(235, 200, 170), (210, 165, 130), (160, 110, 80), (110, 75, 50), (245, 215, 190)]
HAIR = [(30, 20, 15), (70, 45, 25), (20, 20, 20), (160, 120, 60), (200, 190, 170), (110, 60, 30)]


def _px(s, z, h):
    return int(round(s / PANO_TEXEL)), int(round(h - z / PANO_TEXEL))


def _rect(img, s0, z0, s1, z1, col):
    h = img.shape[0]
    a, b = _px(s0, z1, h), _px(s1, z0, h)
    cv2.rectangle(img, a, b, col, -1, cv2.LINE_AA)


def _ellipse(img, s, z, rs, rz, col):
    h = img.shape[0]
    c = _px(s, z, h)
    cv2.ellipse(img, c, (max(1, int(rs / PANO_TEXEL)), max(1, int(rz / PANO_TEXEL))), 0, 0, 360,
                col, -1, cv2.LINE_AA)


def _pick(rng, seq):
    return seq[int(rng.integers(len(seq)))]


def _logo(img, rng, s, z, size, fg, bg):
    """A black-and-white logo: rings, a ball-like disc with blobs, a checker or a star."""
    h = img.shape[0]
    c = _px(s, z, h)
    r = max(2, int(size / 2 / PANO_TEXEL))
    kind = int(rng.integers(5))
    if kind == 0:      # rings
        for k in range(3, 0, -1):
            cv2.circle(img, c, int(r * k / 3), fg if k % 2 else bg, -1, cv2.LINE_AA)
    elif kind == 1:    # ball-like: white disc with dark blobs (a hard negative)
        cv2.circle(img, c, r, (240, 240, 240), -1, cv2.LINE_AA)
        cv2.circle(img, c, r, (20, 20, 20), max(1, r // 10), cv2.LINE_AA)
        for _ in range(int(rng.integers(3, 7))):
            a = rng.uniform(0, 2 * np.pi)
            d = rng.uniform(0, 0.6) * r
            cv2.circle(img, (int(c[0] + d * np.cos(a)), int(c[1] + d * np.sin(a))),
                       max(1, int(r * rng.uniform(0.15, 0.3))), (15, 15, 15), -1, cv2.LINE_AA)
    elif kind == 2:    # checker
        n = int(rng.integers(2, 5))
        q = max(1, 2 * r // n)
        for i in range(n):
            for j in range(n):
                col = fg if (i + j) % 2 else bg
                cv2.rectangle(img, (c[0] - r + i * q, c[1] - r + j * q),
                              (c[0] - r + (i + 1) * q, c[1] - r + (j + 1) * q), col, -1)
    elif kind == 3:    # star / polygon
        k = int(rng.integers(5, 9))
        ang = np.linspace(0, 2 * np.pi, 2 * k, endpoint=False) + rng.uniform(0, 1)
        rad = np.where(np.arange(2 * k) % 2 == 0, r, r * 0.45)
        pts = np.stack([c[0] + rad * np.cos(ang), c[1] + rad * np.sin(ang)], -1).astype(np.int32)
        cv2.fillPoly(img, [pts], fg, cv2.LINE_AA)
    else:              # disc with a letter
        cv2.circle(img, c, r, fg, -1, cv2.LINE_AA)
        cv2.putText(img, _pick(rng, "RSNBHX"), (c[0] - r // 2, c[1] + r // 2),
                    cv2.FONT_HERSHEY_DUPLEX, r / 16.0, bg, max(1, r // 8), cv2.LINE_AA)


def _text(img, rng, s0, z0, length, height, col):
    word = _pick(rng, WORDS)
    font = _pick(rng, FONTS)
    hpx = height / PANO_TEXEL
    thick = max(1, int(hpx / 10 * rng.uniform(0.7, 1.6)))
    (tw, th), _ = cv2.getTextSize(word, font, 1.0, thick)
    scale = min(hpx / max(th, 1), (length / PANO_TEXEL) / max(tw, 1))
    h = img.shape[0]
    org = _px(s0, z0, h)
    cv2.putText(img, word, org, font, scale, col, thick, cv2.LINE_AA)


def _person(img, rng, s, sitting=False):
    height = rng.uniform(1.55, 1.95)
    if sitting:
        height *= 0.72
    w = height * rng.uniform(0.22, 0.28)
    shirt, trousers = _pick(rng, CLOTHES), _pick(rng, TROUSERS)
    shoe, skin, hair = _pick(rng, SHOES), _pick(rng, SKIN), _pick(rng, HAIR)
    leg_top = height * 0.47
    gap = w * rng.uniform(0.05, 0.3)
    lw = (w - gap) / 2 * 0.8
    for side in (-1, 1):
        ls = s + side * (gap / 2 + lw / 2)
        _rect(img, ls - lw / 2, 0.06, ls + lw / 2, leg_top, trousers)
        _ellipse(img, ls + side * 0.03, 0.035, 0.13, 0.045, shoe)
    _rect(img, s - w / 2, leg_top - 0.05, s + w / 2, height * 0.82, shirt)
    for side in (-1, 1):
        a = rng.uniform(-0.1, 0.25)
        _rect(img, s + side * (w / 2) - (0.07 if side < 0 else 0) + side * a * 0.1, height * 0.45,
              s + side * (w / 2) + (0.07 if side > 0 else 0) + side * a * 0.1, height * 0.80, shirt)
        _ellipse(img, s + side * (w / 2 + 0.035), height * 0.44, 0.04, 0.05, skin)
    _ellipse(img, s, height * 0.9, 0.085, 0.11, skin)
    _ellipse(img, s, height * 0.95, 0.09, 0.07, hair)


@functools.lru_cache(maxsize=N_HALL_VARIANTS)
def hall_panorama(variant: int) -> np.ndarray:
    """HxWx3 uint8 RGB panorama of one hall variant; deterministic per variant."""
    rng = np.random.default_rng([4242, variant])
    w = int(round(PANO_LENGTH / PANO_TEXEL))
    h = int(round(PANO_HEIGHT / PANO_TEXEL))
    base = np.array(_pick(rng, WALL_COLOURS), np.float32)
    img = np.empty((h, w, 3), np.float32)
    img[:] = base
    # large-scale shading and vertical structure (pillars, curtains, doors, windows)
    shade = cv2.resize(rng.standard_normal((4, 60)).astype(np.float32), (w, h))
    img *= (1 + 0.08 * shade)[..., None]
    img = np.clip(img, 0, 255).astype(np.uint8)
    s = 0.0
    while s < PANO_LENGTH:
        kind = rng.random()
        seg = rng.uniform(1.0, 4.0)
        if kind < 0.15:
            _rect(img, s, 2.0, s + seg * 0.6, 3.5, (235, 240, 245))        # window / light panel
        elif kind < 0.3:
            _rect(img, s, 0.0, s + 1.0, 2.1, _pick(rng, WALL_COLOURS))     # door
        elif kind < 0.45:
            _rect(img, s, 0.0, s + 0.4, PANO_HEIGHT, _pick(rng, WALL_COLOURS))  # pillar
        elif kind < 0.6:                                                     # poster
            col = _pick(rng, CLOTHES)
            _rect(img, s, 1.5, s + 0.8, 2.6, col)
            _text(img, rng, s + 0.05, 2.2, 0.7, 0.15, (255 - col[0], 255 - col[1], 255 - col[2]))
        s += seg
    # advertising banners along the floor (black-and-white logos and text)
    s = 0.0
    bz = rng.uniform(0.6, 1.0)
    while s < PANO_LENGTH:
        length = rng.uniform(1.5, 4.0)
        if rng.random() < 0.8:
            scheme = rng.random()
            if scheme < 0.45:
                bg, fg = (240, 240, 240), (15, 15, 15)
            elif scheme < 0.7:
                bg, fg = (15, 15, 15), (240, 240, 240)
            else:
                bg = _pick(rng, CLOTHES)
                fg = (250, 250, 250) if sum(bg) < 380 else (10, 10, 10)
            _rect(img, s, 0.0, s + length, bz, bg)
            x = s + 0.1
            while x < s + length - 0.3:
                if rng.random() < 0.4:
                    size = rng.uniform(0.25, bz * 0.85)
                    _logo(img, rng, x + size / 2, bz / 2, size, fg, bg)
                    x += size + 0.1
                else:
                    tl = min(rng.uniform(0.8, 2.0), s + length - x - 0.1)
                    _text(img, rng, x, bz * rng.uniform(0.2, 0.35), tl, bz * rng.uniform(0.3, 0.6), fg)
                    x += tl + 0.1
        elif rng.random() < 0.7:                                           # a table with laptops
            _rect(img, s, 0.0, s + length, 0.74, (90, 90, 95))
            _rect(img, s, 0.72, s + length, 0.76, (200, 200, 200))
            for k in range(int(length / 0.6)):
                _rect(img, s + 0.1 + k * 0.6, 0.76, s + 0.45 + k * 0.6, 0.98, (30, 30, 35))
        s += length + rng.uniform(0.0, 0.6)
    # people in front of it all
    for _ in range(int(rng.integers(25, 70))):
        _person(img, rng, rng.uniform(0, PANO_LENGTH), sitting=bool(rng.random() < 0.25))
    img = cv2.GaussianBlur(img, (0, 0), 0.6)
    return img
