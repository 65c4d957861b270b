"""Patch dataset: schema, shard IO, labelling and a bit-exact Python replica of the C++ patch
extractor (modules/perception/PatchExtractor.cpp) for jittered positives. docs/training.md.

A dataset folder holds manifest.json and shards <split>-NNN.npz (np.savez_compressed), split in
{train, calib, val}; every shard has the arrays of SCHEMA, one row per patch.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import cv2
import numpy as np

PATCH = 32
FORMAT = "eeball-patches-v1"
SOURCE_CANDIDATE, SOURCE_JITTER = 0, 1

# name: (dtype, per-row shape, meaning)
SCHEMA = {
    "patches": (np.uint8, (PATCH, PATCH, 3), "RGB patch, as the robot's BallPatchProvider cuts it"),
    "label": (np.uint8, (), "1 = ball (the ball's centre lies inside the patch, ball visible), 0 = no ball"),
    "center": (np.float32, (2,), "ball centre (x, y) in patch px (0..32, top-left pixel centre 0.5); "
                                 "the nearest ball's centre (may lie outside) or NaN if no ball in image"),
    "bbox": (np.float32, (4,), "ball bounding box x0, y0, x1, y1 in patch px (may extend past the patch)"),
    "visibility": (np.float32, (), "ball visibility in 25 % steps: 0 (none/not visible), .25, .5, .75, 1"),
    "concealed": (np.uint8, (), "1 if another object conceals part of the ball"),
    "box": (np.float32, (3,), "patch box in the image: origin x, origin y, side (px); "
                              "image = origin + patch * side / 32"),
    "source": (np.uint8, (), "0 = candidate of the C++ generator, 1 = jittered ball-centred candidate"),
    "frame": (np.int32, (), "frame index within its seed"),
    "seed": (np.int32, (), "simulator seed (or -1 for real data)"),
    "camera": (np.uint8, (), "0 top, 1 bottom"),
    "cand_index": (np.int16, (), "index of the candidate in its frame (-1 for jittered)"),
}


def empty(n: int = 0) -> dict:
    return {k: np.zeros((n, *shape), dtype) for k, (dtype, shape, _) in SCHEMA.items()}


def concat(parts: list[dict]) -> dict:
    if not parts:
        return empty(0)
    return {k: np.concatenate([p[k] for p in parts]) for k in SCHEMA}


def take(d: dict, idx) -> dict:
    return {k: v[idx] for k, v in d.items()}


def save_split(out: Path, split: str, d: dict, shard_size: int = 25000) -> list[str]:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    n = len(d["label"])
    names = []
    for i, s in enumerate(range(0, max(n, 1), shard_size)):
        name = f"{split}-{i:03d}.npz"
        np.savez_compressed(out / name, **{k: v[s:s + shard_size] for k, v in d.items()})
        names.append(name)
    return names


def load_split(folder: Path, split: str) -> dict:
    files = sorted(Path(folder).glob(f"{split}-*.npz"))
    if not files:
        raise FileNotFoundError(f"{folder}: no {split}-*.npz shards")
    parts = []
    for f in files:
        with np.load(f) as z:
            parts.append({k: z[k] for k in SCHEMA})
    return concat(parts)


def load_manifest(folder: Path) -> dict:
    return json.loads((Path(folder) / "manifest.json").read_text())


def class_table(d: dict) -> dict:
    n = int(len(d["label"]))
    pos = int(d["label"].sum())
    return {"ball": pos, "no_ball": n - pos, "total": n,
            "ball_share": pos / n if n else 0.0, "no_ball_share": (n - pos) / n if n else 0.0,
            "jittered": int((d["source"] == SOURCE_JITTER).sum())}


def model_targets(d: dict) -> np.ndarray:
    """[N, 5] float32 targets of eeball.training.loss: label, cx, cy, visibility, concealed."""
    c = np.nan_to_num(d["center"], nan=16.0)
    return np.stack([d["label"].astype(np.float32), c[:, 0], c[:, 1], d["visibility"],
                     d["concealed"].astype(np.float32)], 1).astype(np.float32)


# ----------------------------------------------------------------------------- C++ replica
def lround(x: float) -> int:
    """std::lround: halves away from zero."""
    return int(math.copysign(math.floor(abs(x) + 0.5), x))


def robot_ycrcb(bgr: np.ndarray) -> np.ndarray:
    """What the C++ pipeline holds for an image file read as BGR: bgrToYuyv (full-range BT.601
    YCbCr as in JPEG, the chroma of each pixel pair averaged, (a + b + 1) >> 1), as a
    per-pixel image in OpenCV's Y, Cr, Cb order (modules/image/YuyvConversion)."""
    ycc = cv2.cvtColor(bgr, cv2.COLOR_BGR2YCrCb).astype(np.uint16)
    c = (ycc[:, 0::2, 1:] + ycc[:, 1::2, 1:] + 1) >> 1
    ycc[:, 0::2, 1:] = c
    ycc[:, 1::2, 1:] = c
    return ycc.astype(np.uint8)


def robot_rgb(bgr: np.ndarray) -> np.ndarray:
    """The RGB the C++ pipeline sees for an image file read as BGR (bgrToYuyv then yuyvToRgb)."""
    return cv2.cvtColor(robot_ycrcb(bgr), cv2.COLOR_YCrCb2RGB)


def box_for(cx: float, cy: float, radius: float, patch_scale: float = 1.5, min_box: int = 6):
    """PatchExtractor::extract: the integer box (x0, y0, side) of a candidate (centre, radius)."""
    r = float(np.float32(radius)) if math.isfinite(radius) else 0.0
    side = np.float32(2.0) * np.float32(patch_scale) * np.float32(r)
    s = int(np.clip(lround(float(side)), max(2, min_box), 4096))
    half = np.float32(0.5) * np.float32(s)
    x0 = lround(float(np.float32(cx) - half))
    y0 = lround(float(np.float32(cy) - half))
    return x0, y0, s


def extract_box(ycrcb: np.ndarray, x0: int, y0: int, s: int, fill: int = 128) -> np.ndarray:
    """PatchExtractor::extractBox on an image from robot_ycrcb, step for step: the box is
    sampled at n x n points (the pixel nearest each cell centre; n = s below 32 px, else
    32 * min(4, s // 32)), resampled to 32 x 32 in YCbCr (bilinear up, area down), then
    converted to RGB. Outside the image: (fill, 128, 128)."""
    h, w = ycrcb.shape[:2]
    m = int(np.clip(s // PATCH, 1, 4))
    n = s if s < PATCH else PATCH * m
    cell = s / n
    idx = np.floor((np.arange(n) + 0.5) * cell).astype(np.int64)
    xs, ys = x0 + idx, y0 + idx
    box = np.empty((n, n, 3), np.uint8)
    box[:] = (fill, 128, 128)
    vx, vy = (xs >= 0) & (xs < w), (ys >= 0) & (ys < h)
    box[np.ix_(vy, vx)] = ycrcb[np.ix_(ys[vy], xs[vx])]
    if n != PATCH:
        box = cv2.resize(box, (PATCH, PATCH), interpolation=cv2.INTER_AREA if n > PATCH else cv2.INTER_LINEAR)
    return cv2.cvtColor(box, cv2.COLOR_YCrCb2RGB)


# ----------------------------------------------------------------------------- labelling
def label_patch(ball: dict | None, x0: float, y0: float, s: float) -> dict:
    """Labels of one patch box from a ball's ground truth (image px: center, bbox, visibility,
    concealed, visible). ball None: no ball in the image."""
    k = PATCH / s
    if ball is None:
        return {"label": 0, "center": (np.nan, np.nan), "bbox": (np.nan,) * 4, "visibility": 0.0,
                "concealed": 0}
    cx, cy = (ball["center"][0] - x0) * k, (ball["center"][1] - y0) * k
    bb = ball["bbox"]
    bbox = ((bb[0] - x0) * k, (bb[1] - y0) * k, (bb[2] - x0) * k, (bb[3] - y0) * k)
    inside = 0.0 <= cx < PATCH and 0.0 <= cy < PATCH
    vis = float(ball.get("visibility", 1.0)) if ball.get("visible", True) else 0.0
    pos = inside and vis > 0
    return {"label": int(pos), "center": (cx, cy), "bbox": bbox, "visibility": vis if pos else 0.0,
            "concealed": int(bool(ball.get("concealed", False))) if pos else 0}


def ball_from_sim_gt(gt: dict) -> dict | None:
    if not gt or not gt.get("ball_in_scene", False) or gt.get("radius", 0) <= 0:
        return None
    return {"center": gt["center"], "bbox": gt["bbox"], "radius": gt["radius"],
            "visibility": gt.get("visibility", 0.0), "concealed": gt.get("concealed", False),
            "visible": bool(gt.get("ball_visible", False))}


def ball_from_coco(anns: list) -> dict | None:
    """The first ball annotation of an image (COCO bbox [x, y, w, h]); optional fields
    visibility (0..1), concealed/occluded (bool)."""
    if not anns:
        return None
    a = anns[0]
    x, y, w, h = a["bbox"]
    vis = a.get("visibility", 1.0)
    vis = round(float(vis) * 4) / 4 if vis else 0.0
    return {"center": (x + w / 2, y + h / 2), "bbox": (x, y, x + w, y + h), "radius": (w + h) / 4,
            "visibility": max(vis, 0.25) if vis else 0.0,
            "concealed": bool(a.get("concealed", a.get("occluded", False))), "visible": vis > 0}


def row(patch, lab, box, source, frame, seed, camera, cand_index) -> dict:
    return {"patches": patch, "label": lab["label"], "center": lab["center"], "bbox": lab["bbox"],
            "visibility": lab["visibility"], "concealed": lab["concealed"], "box": box, "source": source,
            "frame": frame, "seed": seed, "camera": camera, "cand_index": cand_index}


def rows_to_arrays(rows: list[dict]) -> dict:
    d = empty(len(rows))
    for i, r in enumerate(rows):
        for k in SCHEMA:
            d[k][i] = r[k]
    return d
