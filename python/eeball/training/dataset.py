"""Patch dataset: schema, shard IO and labelling (the patches themselves are cut by the C++ patch
extractor through eeball.native). docs/training.md.

A dataset folder holds manifest.json and shards <split>-NNN.npz (np.savez_compressed), split in
{train, calib, val}; every shard has the arrays of SCHEMA, one row per patch.
"""
from __future__ import annotations

import json
from pathlib import Path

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
