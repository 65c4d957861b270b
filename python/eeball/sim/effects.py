"""Imaging effects: lens blur, head-motion blur, vignetting/gradients, exposure and white
balance, sensor noise, JPEG-like artefacts, YUYV 4:2:2 chroma subsampling.

Every parameter is drawn per frame from the generator passed in; ``EffectParams.clean()``
turns everything off (geometry tests)."""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import cv2
import numpy as np

from . import yuv


@dataclass
class EffectParams:
    lens_sigma: float = 0.6          # Gaussian lens blur (px)
    motion_len: float = 0.0          # head-motion blur length (px); 0 = none
    motion_angle: float = 0.0        # radians
    vignette: float = 0.2            # relative darkening at the corners
    gradient: float = 0.0            # linear brightness ramp across the image
    gradient_angle: float = 0.0
    exposure: float = 1.0            # global gain
    wb: tuple = (1.0, 1.0, 1.0)      # per-channel gains (R, G, B)
    saturation: float = 1.0
    gamma: float = 1.0
    noise_y: float = 2.0             # std of the luminance noise (0..255)
    noise_shot: float = 0.0          # extra luminance-dependent std at full white
    noise_c: float = 1.5             # std of the chroma noise (on 4:2:2 chroma)
    jpeg_quality: int = 0            # 0 = off
    yuyv: bool = True

    @staticmethod
    def clean() -> "EffectParams":
        return EffectParams(lens_sigma=0.0, vignette=0.0, noise_y=0.0, noise_c=0.0)

    @staticmethod
    def sample(rng: np.random.Generator) -> "EffectParams":
        p = EffectParams()
        p.lens_sigma = rng.uniform(0.25, 1.1)
        if rng.random() < 0.3:
            p.motion_len = rng.uniform(1.0, 9.0)
            p.motion_angle = rng.uniform(0, math.pi)
        p.vignette = rng.uniform(0.0, 0.4)
        p.gradient = rng.uniform(0.0, 0.2)
        p.gradient_angle = rng.uniform(0, 2 * math.pi)
        p.exposure = float(np.exp(rng.normal(0.05, 0.22)))
        p.wb = (rng.uniform(0.85, 1.15), 1.0, rng.uniform(0.85, 1.18))
        p.saturation = rng.uniform(0.65, 1.2)
        p.gamma = rng.uniform(0.85, 1.2)
        p.noise_y = rng.uniform(0.5, 4.5)
        p.noise_shot = rng.uniform(0.0, 3.0)
        p.noise_c = rng.uniform(0.3, 3.0)
        p.jpeg_quality = int(rng.integers(35, 93)) if rng.random() < 0.3 else 0
        # the hard minority, as real NAO cameras deliver it (drawn last: the draws above
        # stay as they were): strong under/over-exposure, colour casts, long head-motion
        # blur, strong sensor noise
        r = rng.random()
        if r < 0.07:
            p.exposure *= float(np.exp(rng.uniform(-1.0, -0.45)))     # x0.37-0.64
        elif r < 0.12:
            p.exposure *= float(np.exp(rng.uniform(0.3, 0.6)))        # x1.35-1.8
        if rng.random() < 0.1:
            p.wb = (rng.uniform(0.7, 1.35), rng.uniform(0.92, 1.08), rng.uniform(0.7, 1.4))
        if rng.random() < 0.06:
            p.motion_len = rng.uniform(9.0, 16.0)
            p.motion_angle = rng.uniform(0, math.pi)
        if rng.random() < 0.1:
            p.noise_y = rng.uniform(4.5, 9.0)
            p.noise_shot = rng.uniform(2.0, 6.0)
            p.noise_c = rng.uniform(3.0, 6.0)
        return p

    def to_dict(self) -> dict:
        d = asdict(self)
        d["wb"] = list(self.wb)
        return {k: (float(v) if isinstance(v, (float, np.floating)) else v) for k, v in d.items()}


def motion_kernel(length: float, angle: float) -> np.ndarray:
    """Normalised anti-aliased line kernel of the given length (px) and direction."""
    k = int(math.ceil(length)) | 1
    k += 2
    ss = 8
    canvas = np.zeros((k * ss, k * ss), np.float32)
    c = k * ss / 2
    dx, dy = 0.5 * length * ss * math.cos(angle), 0.5 * length * ss * math.sin(angle)
    sh = 16
    p0 = (int(round((c - dx) * sh)), int(round((c - dy) * sh)))
    p1 = (int(round((c + dx) * sh)), int(round((c + dy) * sh)))
    cv2.line(canvas, p0, p1, 1.0, ss, cv2.LINE_AA, 4)
    ker = cv2.resize(canvas, (k, k), interpolation=cv2.INTER_AREA)
    return ker / ker.sum()


def motion_blur(img: np.ndarray, length: float, angle: float) -> np.ndarray:
    """Linear motion blur (head motion) along a direction."""
    return cv2.filter2D(img, -1, motion_kernel(length, angle), borderType=cv2.BORDER_REPLICATE)


def shading_field(p: EffectParams, w: int, h: int) -> np.ndarray:
    """Vignetting and a linear gradient, (h, w) float32 multiplier."""
    gw, gh = 40, 30
    x = (np.arange(gw, dtype=np.float32) + 0.5) / gw * 2 - 1
    y = (np.arange(gh, dtype=np.float32) + 0.5) / gh * 2 - 1
    r2 = (x[None, :] ** 2 + (y[:, None] * h / w) ** 2) / (1 + (h / w) ** 2)
    f = 1 - p.vignette * r2 ** 1.5
    f *= 1 + p.gradient * (math.cos(p.gradient_angle) * x[None, :] + math.sin(p.gradient_angle) * y[:, None])
    return cv2.resize(f.astype(np.float32), (w, h), interpolation=cv2.INTER_LINEAR)


_NOISE_BANK = None


def noise_bank() -> np.ndarray:
    """A fixed bank of unit Gaussian noise; frames take random windows of it (cheap)."""
    global _NOISE_BANK
    if _NOISE_BANK is None:
        _NOISE_BANK = np.random.default_rng(99).standard_normal((1536, 1536), dtype=np.float32)
    return _NOISE_BANK


def _noise_window(rng, h, w):
    bank = noise_bank()
    y0 = int(rng.integers(0, bank.shape[0] - h))
    x0 = int(rng.integers(0, bank.shape[1] - w))
    return bank[y0:y0 + h, x0:x0 + w]


_DITHER_BANK = None


def dither_window(rng, h, w):
    """Random dither in [0, 1) (0.5 + clipped Gaussian, sd 0.35) from a fixed bank."""
    global _DITHER_BANK
    if _DITHER_BANK is None:
        _DITHER_BANK = np.clip(np.random.default_rng(98).standard_normal((1536, 1536), dtype=np.float32)
                               * np.float32(0.35), -0.5, 0.4999) + np.float32(0.5)
    y0 = int(rng.integers(0, _DITHER_BANK.shape[0] - h))
    x0 = int(rng.integers(0, _DITHER_BANK.shape[1] - w))
    return _DITHER_BANK[y0:y0 + h, x0:x0 + w]


def colour_matrix(p: EffectParams) -> np.ndarray:
    """Exposure, white balance and saturation as one 3x3 matrix (output scaled to 0..255)."""
    lum = np.array([0.299, 0.587, 0.114])
    sat = p.saturation * np.eye(3) + (1 - p.saturation) * np.outer(np.ones(3), lum)
    return (255.0 * p.exposure * np.diag(p.wb) @ sat).astype(np.float32)


def apply(img: np.ndarray, p: EffectParams, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Float RGB (0..1, modified in place) -> (uint8 RGB after the YUYV round trip, YUYV (H, 2W)).

    Order: exposure + white balance + saturation, lens blur, head-motion blur, gamma,
    JPEG-like compression, RGB -> YUV 4:2:2, vignetting/gradient (on Y), sensor noise on
    Y and on the subsampled chroma, YUYV packing; the RGB returned is the YUYV decoded."""
    h, w = img.shape[:2]
    # (convertScaleAbs saturates to 0..255; the rare slightly negative values of an
    # over-saturated dark colour come out as their small absolute value)
    rgb = cv2.convertScaleAbs(cv2.transform(img, colour_matrix(p)))
    # optics (on the linear 8-bit signal, before the gamma curve): lens and motion blur
    if p.lens_sigma > 0.05:
        rgb = cv2.GaussianBlur(rgb, (0, 0), p.lens_sigma)
    if p.motion_len > 0.5:
        rgb = motion_blur(rgb, p.motion_len, p.motion_angle)
    if p.gamma != 1.0:
        lut = np.clip(255.0 * (np.arange(256) / 255.0) ** (1.0 / p.gamma) + 0.5, 0, 255).astype(np.uint8)
        rgb = cv2.LUT(rgb, lut)
    if p.jpeg_quality > 0:
        _, buf = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR),
                               [cv2.IMWRITE_JPEG_QUALITY, int(p.jpeg_quality)])
        rgb = cv2.cvtColor(cv2.imdecode(buf, cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)
    y, u, v = yuv.rgb_to_yuv422(rgb)
    shading = p.vignette > 0 or p.gradient > 0
    if p.noise_y > 0 or p.noise_shot > 0 or shading:
        # vignetting and gradients fall off in luminance (on Y, cheaper than on RGB)
        yf = y.astype(np.float32)
        if shading:
            sh = shading_field(p, w, h)
            yf *= sh
        if p.noise_y > 0 or p.noise_shot > 0:
            n = _noise_window(rng, h, w)
            yf += n * (p.noise_y + (p.noise_shot / 255.0) * yf)
        yf += 0.5
        np.clip(yf, 0, 255, out=yf)
        y = yf.astype(np.uint8)
    if p.noise_c > 0 or shading:
        cf = np.stack([u, v], -1).astype(np.float32)       # (h, w/2, 2): U, V of each pair
        if shading:            # the chroma scales with the signal, too (stays in gamut)
            cf -= 128
            cf *= sh[:, 0::2, None]
            cf += 128
        if p.noise_c > 0:
            cf += _noise_window(rng, h, w).reshape(h, w // 2, 2) * np.float32(p.noise_c)
        cf += 0.5
        np.clip(cf, 0, 255, out=cf)
        uv = cf.astype(np.uint8)
        u, v = uv[:, :, 0], uv[:, :, 1]
    packed = yuv.pack_yuyv(y, u, v)
    return yuv.planes_to_rgb(y, u, v), packed
