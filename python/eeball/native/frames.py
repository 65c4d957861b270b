"""The candidate stage over a folder of frames: a simulator folder (``frames.jsonl``) or a COCO
annotation file whose image entries carry the camera pose (docs/candidates.md). The records are
those extract_candidates writes to ``candidates.jsonl`` (its ``--out`` format), the patches one
uint8 array (N, 32, 32, 3) that each record's ``patch_offset`` / candidate ``patch`` index into.

    records, patches, summary = frames.candidates_of_folder(folder)
"""
from __future__ import annotations

import json
import statistics
import sys
from pathlib import Path

import numpy as np

from eeball import native
from eeball.evaluation.matching import percentile

# the fields of a frame record the candidate stage reads (its camera and pose)
CAMERA_FIELDS = ("frame_id", "utime", "camera", "fx", "fy", "cx", "cy", "rotation", "translation", "width", "height",
                 "pixel_format")


def read_sim_frames(folder: Path, limit: int | None = None) -> list[dict]:
    """DIR/frames.jsonl (blank lines skipped); "file" joined to DIR."""
    folder = Path(folder)
    out = []
    with open(folder / "frames.jsonl") as f:
        for n, line in enumerate(f, 1):
            if limit is not None and len(out) >= limit:
                break
            if not line.strip():
                continue
            rec = json.loads(line)
            if not isinstance(rec, dict) or not isinstance(rec.get("file"), str):
                raise ValueError(f"{folder / 'frames.jsonl'}:{n}: not a frame object")
            out.append({**rec, "file": str(folder / rec["file"])})
    return out


def read_coco(annotations: Path, images: Path | None = None) -> list[dict]:
    """The image entries of a COCO file with their ball annotations (category "ball" or
    "sports ball", every annotation where no such category is named) as ground truth; the pose in
    the entry or its "camera_pose"."""
    annotations = Path(annotations)
    images = Path(images) if images else annotations.parent
    j = json.loads(annotations.read_text())
    ball_ids = {c.get("id", -1) for c in j.get("categories", []) if c.get("name") in ("ball", "sports ball")}
    balls: dict = {}
    for a in j.get("annotations", []):
        if ball_ids and a.get("category_id", -1) not in ball_ids:
            continue
        balls.setdefault(a.get("image_id", -1), []).append(a)
    out = []
    for im in j.get("images", []):
        pose = im.get("camera_pose", im)
        out.append({**{k: pose.get(k) for k in CAMERA_FIELDS if k in pose},
                    "frame_id": im.get("id", -1), "utime": im.get("utime", 0),
                    "file": str(images / im.get("file_name", "")),
                    "ground_truth": {"annotations": balls.get(im.get("id", -1), [])}})
    return out


def run_candidates(frames: list[dict], config: str | Path | None = None, repeat: int = 1,
                   quiet: bool = True) -> tuple[list[dict], np.ndarray, dict]:
    """The candidate stage on each frame (its "file" loaded as the C++ tools load it: an image file,
    or a raw NV12 file; an unreadable one or one of odd width is skipped and counted).
    -> (records, patches, summary)."""
    stage = native.CandidateStage(str(config) if config else None)
    records, parts = [], []
    offset = 0
    skipped = 0
    for index, fr in enumerate(frames):
        try:
            img = native.Image.load(fr)
        except ValueError as e:
            print(f"candidates: skipping {fr['file']} ({e})", file=sys.stderr)
            skipped += 1
            continue
        r = stage.run(img, {k: fr[k] for k in CAMERA_FIELDS if k in fr}, repeat)
        n = len(r["candidates"])
        for i, c in enumerate(r["candidates"]):
            c["box"] = list(c["box"])
            c["patch"] = offset + i
        patches = r.pop("patches")
        records.append({"index": index, "file": fr["file"], **r, "patch_offset": offset,
                        "ground_truth": fr.get("ground_truth")})
        parts.append(patches)
        offset += n
    counts = [len(r["candidates"]) for r in records]
    by_cam = lambda cam, key: [r["timing_us"][key] / 1000.0 for r in records if (r["camera"] == 1) == (cam == 1)]
    summary = {"frames": len(records), "skipped": skipped, "candidates": sum(counts), "patches_written": offset,
               "candidates_per_frame_mean": statistics.fmean(counts) if counts else 0.0,
               "candidates_per_frame_std": statistics.pstdev(counts) if counts else 0.0,
               "candidates_per_frame_max": max(counts, default=0),
               "frame_ms_median_top": percentile(by_cam(0, "candidates"), 50, empty=0.0),
               "frame_ms_p99_top": percentile(by_cam(0, "candidates"), 99, empty=0.0),
               "frame_ms_median_bottom": percentile(by_cam(1, "candidates"), 50, empty=0.0),
               "frame_ms_p99_bottom": percentile(by_cam(1, "candidates"), 99, empty=0.0),
               "with_patches_ms_median_top": percentile(by_cam(0, "total"), 50, empty=0.0),
               "with_patches_ms_median_bottom": percentile(by_cam(1, "total"), 50, empty=0.0),
               "repeat": repeat}
    if not quiet:
        print(f"candidates: {len(records)} frames ({skipped} skipped), candidates per frame "
              f"{summary['candidates_per_frame_mean']:.2f} +- {summary['candidates_per_frame_std']:.2f}", file=sys.stderr)
    all_patches = np.concatenate(parts) if parts else np.zeros((0, 32, 32, 3), np.uint8)
    return records, all_patches, summary


def candidates_of_folder(folder: Path, limit: int | None = None, config=None, repeat: int = 1):
    """run_candidates on a simulator folder."""
    return run_candidates(read_sim_frames(folder, limit), config, repeat)


def candidates_of_coco(annotations: Path, images: Path | None = None, config=None, repeat: int = 1):
    """run_candidates on a COCO annotation file's images."""
    return run_candidates(read_coco(annotations, images), config, repeat)
