"""A team's own labelled frames, end to end (docs/training.md, "Your own data"): the test writes a small COCO set
from simulator frames itself (ball boxes, the camera matrices in a sidecar file), then runs the whole path:
eeball-build-dataset --coco (all three splits) -> eeball-evaluate on its patches -> eeball-evaluate-frames --coco
(frame level) -> eeball-train from the shipped networks on the team's patches mixed with simulator patches (one
epoch per phase) -> eeball-calibrate on the team's calibration split -> the exported engine files, evaluated."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from eeball import paths

ROOT = paths.root()
PY = sys.executable


def run(args):
    env = dict(os.environ, TF_CPP_MIN_LOG_LEVEL="3", CUDA_VISIBLE_DEVICES="", OMP_NUM_THREADS="1",
               TF_NUM_INTRAOP_THREADS="1", TF_NUM_INTEROP_THREADS="1")
    r = subprocess.run([PY, *args], cwd=ROOT, capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr[-3000:]
    return r.stdout


def write_coco(sim_dir: Path, out: Path) -> tuple[Path, Path, int]:
    """COCO annotations (file names relative to the simulator's folder) and a sidecar with every image's camera
    matrix, from eeball-simulate's frames.jsonl; returns them and the number of ball boxes."""
    frames = [json.loads(line) for line in (sim_dir / "frames.jsonl").read_text().splitlines() if line.strip()]
    images, annotations, poses = [], [], {}
    for i, f in enumerate(frames):
        images.append({"id": 100 + i, "file_name": f["file"], "width": f["width"], "height": f["height"],
                       "camera": f["camera"]})
        poses[f["file"]] = {k: f[k] for k in ("fx", "fy", "cx", "cy", "rotation", "translation", "camera")}
        gt = f["ground_truth"]
        if gt["ball_visible"] and gt["visibility"] > 0:
            x0, y0, x1, y1 = gt["bbox"]
            annotations.append({"id": len(annotations) + 1, "image_id": 100 + i, "category_id": 7,
                                "bbox": [x0, y0, x1 - x0, y1 - y0], "visibility": gt.get("visible_fraction", 1.0),
                                "concealed": bool(gt.get("concealed", False))})
    coco = out / "annotations.json"
    coco.write_text(json.dumps({"images": images, "annotations": annotations,
                                "categories": [{"id": 7, "name": "ball"}, {"id": 8, "name": "robot"}]}))
    sidecar = out / "poses.json"
    sidecar.write_text(json.dumps({"images": poses}))
    return coco, sidecar, len(annotations)


def test_team_frames_end_to_end(tmp_path):
    paths.binary("run_perception")  # NotBuilt says how to build it
    sim_dir = tmp_path / "sim"
    run(["-m", "eeball.sim.simulate", "--seed", "9311", "--frames", "20", "--out", str(sim_dir), "--quiet"])
    coco, sidecar, boxes = write_coco(sim_dir, tmp_path)
    assert boxes >= 5

    # the team's patches, all three splits from the one labelled set
    team = tmp_path / "team"
    out = json.loads(run(["-m", "eeball.training.build_dataset", "--coco", str(coco), "--images", str(sim_dir),
                          "--poses", str(sidecar), "--split", "auto", "--out", str(team), "--json", "--quiet",
                          "--workers", "1"]))
    for split in ("train", "calib", "val"):
        assert out["splits"][split]["total"] > 0, split
        assert out["splits"][split]["images_without_pose"] == 0
    assert sum(out["splits"][s]["frames"] for s in ("train", "calib", "val")) == 40
    assert out["splits"]["train"]["ball"] > 0

    # patch level with the shipped networks
    r = json.loads(run(["-m", "eeball.evaluation.evaluate", "--model", str(paths.models_dir()), "--dataset", str(team),
                        "--json", "--repeat", "1"]))
    v = r["validation"]
    assert v["tp"] + v["fp"] + v["tn"] + v["fn"] == out["splits"]["val"]["total"]

    # frame level: the same images through the COCO path give the percepts the simulator's own records give
    f = json.loads(run(["-m", "eeball.evaluation.evaluate_frames", "--coco", str(coco), "--images", str(sim_dir),
                        "--poses", str(sidecar), "--json"]))
    assert f["frames"] == 40 and f["images_without_pose"] == 0
    assert f["positives"] > 0 and f["hits"] + f["misses"] == f["positives"]
    direct = tmp_path / "direct.jsonl"
    subprocess.run([str(paths.bin_dir() / "run_perception"), "--sim", str(sim_dir), "--out", str(direct), "--quiet"],
                   check=True)
    seen_direct = sum(json.loads(line)["seen"] for line in direct.read_text().splitlines() if line.strip())
    assert f["hits"] + f["fp_frames"] + f["uncounted_accepts"] == seen_direct
    # a ball on the ground has a distance: the box centre through the camera matrix
    assert sum(f["balls_by_distance_m"].values()) == f["positives"]

    # fine-tune from the shipped networks on the team's patches mixed with simulator patches
    sim_ds = tmp_path / "sim_ds"
    run(["-m", "eeball.training.build_dataset", "--frames", "40", "--seed", "9313", "--out", str(sim_ds), "--json",
         "--quiet", "--workers", "1"])
    models = tmp_path / "models"
    s = json.loads(run(["-m", "eeball.training.train", "--dataset", str(sim_ds), "--mix", str(team),
                        "--init", str(paths.models_dir() / "ball_ee_cnn.keras"), "--out", str(tmp_path / "run"),
                        "--epochs", "1", "--exit-epochs", "1", "--batch", "128", "--export", str(models), "--no-peers",
                        "--quiet", "--json"]))
    sim_train = json.loads((sim_ds / "manifest.json").read_text())["splits"]["train"]["total"]
    assert s["train"]["total"] == sim_train + out["splits"]["train"]["total"]
    assert s["cnn"]["init"].endswith("ball_ee_cnn.keras")

    # thresholds on the team's own calibration split, then the exported copy on the team's validation patches
    cal = tmp_path / "models_team"
    c = json.loads(run(["-m", "eeball.training.recalibrate", "--model", str(models), "--dataset", str(team),
                        "--split", "calib", "--out", str(cal), "--json"]))
    assert 0 <= c["accept_threshold"] <= 1 and 0 <= c["exit_threshold"] <= 1
    for name in ("ball_stage1.eenn", "ball_stage2.eenn", "ball_ee_cnn.keras", "thresholds.json"):
        assert (cal / name).is_file(), name
    e = json.loads(run(["-m", "eeball.evaluation.evaluate", "--model", str(cal), "--dataset", str(team),
                        "--splits", "validation", "--json", "--repeat", "1"]))
    assert e["validation"]["tp"] + e["validation"]["fn"] == out["splits"]["val"]["ball"]
