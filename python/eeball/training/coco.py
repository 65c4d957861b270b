"""A team's own labelled frames: COCO-style annotations with each image's camera matrix (docs/training.md,
"Your own data").

* Annotations: a COCO file (``images``, ``annotations``, ``categories``); the ball is the category named
  ``ball`` (or ``sports ball``; any annotation when there is no such category), one box per image
  (``bbox`` = [x, y, w, h] px; optional ``visibility`` 0..1 and ``concealed``/``occluded``). An image without a
  ball annotation is a frame without a ball.
* Camera matrix per image, whichever comes first: the image entry itself (``fx, fy, cx, cy``, ``rotation`` (9,
  row-major camera to robot ground frame), ``translation`` (3, m), optionally ``camera`` 0 top / 1 bottom), its
  ``camera_pose`` object, the sidecar file's ``images[file_name]``, or the sidecar's ``per_camera["0"|"1"]``
  (one fixed pose per camera: cheap to write, but wrong by as much as the head moved; docs/training.md states
  what it costs).

``with_poses`` writes the COCO file extract_candidates reads (every image entry with its ``camera_pose``);
``frame_records`` gives the images as the simulator's frames.jsonl records (run_perception's input), with a
ground truth shaped like the simulator's, so that eeball-evaluate-frames counts them by the same rule.
"""
from __future__ import annotations

import json
from pathlib import Path

POSE_KEYS = ("fx", "fy", "cx", "cy", "rotation", "translation")
BALL_RADIUS = 0.05


def load(path: Path) -> dict:
    coco = json.loads(Path(path).read_text())
    if not isinstance(coco, dict) or not isinstance(coco.get("images"), list):
        raise SystemExit(f"{path}: not a COCO annotation file (no 'images' list)")
    return coco


def ball_category_ids(coco: dict) -> set | None:
    """The ball's category ids; None: no ball category, every annotation is one."""
    ids = {c["id"] for c in coco.get("categories", []) if str(c.get("name", "")).lower() in ("ball", "sports ball")}
    return ids or None


def _has_pose(d) -> bool:
    return isinstance(d, dict) and all(k in d for k in POSE_KEYS)


def pose_of(image: dict, sidecar: dict | None) -> dict | None:
    """The camera pose of an image entry (see the module docstring for the order)."""
    if _has_pose(image):
        return {k: image[k] for k in (*POSE_KEYS, "camera") if k in image}
    if _has_pose(image.get("camera_pose")):
        return dict(image["camera_pose"])
    if sidecar:
        per_image = (sidecar.get("images") or {}).get(image.get("file_name"))
        if _has_pose(per_image):
            return dict(per_image)
        cam = str(int(image.get("camera", 0)))
        fixed = (sidecar.get("per_camera") or {}).get(cam)
        if _has_pose(fixed):
            return {**fixed, "camera": int(cam)}
    return None


def with_poses(coco_path: Path, sidecar_path: Path | None, out: Path) -> tuple[Path, int]:
    """The COCO file with every image's camera_pose filled in from the sidecar (for extract_candidates);
    returns it and the number of images that still have no pose (they get no candidates)."""
    coco = load(coco_path)
    sidecar = json.loads(Path(sidecar_path).read_text()) if sidecar_path else None
    missing = 0
    for im in coco["images"]:
        p = pose_of(im, sidecar)
        if p is None:
            missing += 1
        else:
            im["camera_pose"] = p
    out.write_text(json.dumps(coco))
    return out, missing


def ground_point(pose: dict, u: float, v: float, height: float = BALL_RADIUS):
    """Where the ray through image point (u, v) meets the plane z = height (robot frame, m); None above the
    horizon. The conventions of messages/image_t.lcm: camera x along the optical axis, y left, z up."""
    r = pose["rotation"]
    t = pose["translation"]
    d_cam = (1.0, (pose["cx"] - u) / pose["fx"], (pose["cy"] - v) / pose["fy"])
    d = [sum(r[3 * i + j] * d_cam[j] for j in range(3)) for i in range(3)]
    if d[2] >= 0:
        return None
    s = (height - t[2]) / d[2]
    return (t[0] + s * d[0], t[1] + s * d[1])


def frame_records(coco_path: Path, images_dir: Path | None, sidecar_path: Path | None) -> list[dict]:
    """The images as frames.jsonl records (file absolute, camera, intrinsics, pose, ground_truth)."""
    coco = load(coco_path)
    sidecar = json.loads(Path(sidecar_path).read_text()) if sidecar_path else None
    root = Path(images_dir) if images_dir else Path(coco_path).parent
    balls = ball_category_ids(coco)
    anns: dict = {}
    for a in coco.get("annotations", []):
        if balls is None or a.get("category_id") in balls:
            anns.setdefault(a.get("image_id"), []).append(a)
    out = []
    for index, im in enumerate(coco["images"]):
        pose = pose_of(im, sidecar)
        rec = {"file": str((root / im["file_name"]).resolve()), "frame_id": int(im.get("id", index)),
               "utime": int(im.get("utime", 0)), "camera": int((pose or im).get("camera", im.get("camera", 0)))}
        if pose:
            rec.update({k: pose[k] for k in POSE_KEYS})
        a = (anns.get(im.get("id")) or [None])[0]
        # None where there is no value: the records are JSON for run_perception (no NaN there)
        gt = {"ball_in_scene": a is not None, "ball_visible": False, "center": None, "radius": 0.0,
              "visibility": 0.0, "visible_fraction": 0.0, "ball_robot": None}
        if a is not None:
            x, y, w, h = (float(v) for v in a["bbox"])
            vis = float(a.get("visibility", 1.0))
            gt.update({"ball_visible": vis > 0, "center": [x + w / 2, y + h / 2], "radius": (w + h) / 4,
                       "bbox": [x, y, x + w, y + h], "visibility": vis, "visible_fraction": vis,
                       "concealed": bool(a.get("concealed", a.get("occluded", False)))})
            g = ground_point(pose, x + w / 2, y + h / 2) if pose else None
            if g is not None:
                gt["ball_robot"] = list(g)
        rec["ground_truth"] = gt
        out.append(rec)
    return out
