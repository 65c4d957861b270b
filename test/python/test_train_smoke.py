"""Smoke run of the whole training pipeline (CI): a tiny simulated dataset through the C++
candidate generator, one CNN epoch, one exit epoch, threshold calibration, export to the engine
files, evaluation, and (eeball.native) C++-vs-Keras parity.
The full training is not run here (docs/training.md)."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from eeball import paths

ROOT = paths.root()
PY = sys.executable


def run(args, **kw):
    env = dict(os.environ, TF_CPP_MIN_LOG_LEVEL="3", CUDA_VISIBLE_DEVICES="", OMP_NUM_THREADS="1",
               TF_NUM_INTRAOP_THREADS="1", TF_NUM_INTEROP_THREADS="1")
    r = subprocess.run([PY, *args], cwd=ROOT, capture_output=True, text=True, env=env, **kw)
    assert r.returncode == 0, r.stderr[-3000:]
    return r.stdout


@pytest.fixture(scope="module")
def pipeline(tmp_path_factory):
    """dataset -> train (1 + 1 epochs) -> export; shared by the tests below."""
    tmp_path = tmp_path_factory.mktemp("smoke")
    ds, run_dir, models = tmp_path / "ds", tmp_path / "run", tmp_path / "models"
    out = json.loads(run(["-m", "eeball.training.build_dataset", "--frames", "40", "--seed", "901", "--out", str(ds),
                          "--json", "--quiet", "--workers", "1"]))
    for split in ("train", "calib", "val"):
        assert out["splits"][split]["total"] > 0
    assert 0.3 < out["training_frames"]["ball_share"] < 0.5
    man = json.loads((ds / "manifest.json").read_text())
    assert set(man["schema"]) >= {"patches", "label", "center", "bbox", "visibility", "concealed"}

    s = json.loads(run(["-m", "eeball.training.train", "--dataset", str(ds), "--out", str(run_dir), "--epochs", "1",
                        "--exit-epochs", "1", "--batch", "128", "--export", str(models), "--no-peers", "--quiet",
                        "--json"]))
    return dict(tmp=tmp_path, ds=ds, run=run_dir, models=models, build=out, train=s)


def test_pipeline_smoke(pipeline):
    tmp_path, ds, run_dir, models = pipeline["tmp"], pipeline["ds"], pipeline["run"], pipeline["models"]
    out, s = pipeline["build"], pipeline["train"]
    assert s["params"] == {"cnn": 6686, "exit": 513}
    assert (run_dir / "log.csv").read_text().count("\n") == 3     # header + one epoch per phase
    for f in ("ball_stage1.eenn", "ball_stage2.eenn", "test_vectors.bin", "ball_ee_cnn.keras", "thresholds.json"):
        assert (models / f).is_file(), f
    thr = s["thresholds"]
    assert 0 <= thr["exit_threshold"] <= 1 and 0 <= thr["accept_threshold"] <= 1
    assert thr["calibration"]["recall_cost_points"] <= 0.3 + 1e-9

    from eeball.nn import export as E
    assert E.read_eenn(models / "ball_stage1.eenn")[1]["exit_threshold"] == pytest.approx(thr["exit_threshold"])
    r = json.loads(run(["-m", "eeball.evaluation.evaluate", "--model", str(models), "--dataset", str(ds), "--backend", "keras",
                        "--json", "--plots", str(tmp_path / "plots")]))
    v = r["validation"]
    for k in ("tp", "fp", "tn", "fn", "precision", "recall", "recall_without_exit", "early_exit_rate",
              "center_error_px_mean"):
        assert k in v, k
    assert v["tp"] + v["fp"] + v["tn"] + v["fn"] == out["splits"]["val"]["total"]
    assert all(Path(p).is_file() for p in r["plots"])


def test_engine_parity_on_the_exported_model(pipeline):
    from eeball.evaluation import evaluate as EV
    from eeball.training import dataset as D
    models = pipeline["models"]
    x = D.load_split(pipeline["ds"], "val")["patches"]
    e_cpp, o_cpp, _ = EV.infer_engine(models, x)
    e_k, o_k = EV.infer_keras(models, x)
    assert np.abs(e_cpp - e_k).max() < 1e-4
    assert np.abs(o_cpp[:, 0] - o_k[:, 0]).max() < 1e-4
    assert np.abs(o_cpp[:, 1:] - o_k[:, 1:]).max() < 1e-3


def test_mining_then_fine_tuning(pipeline):
    """eeball-mine-patches on new frames scored by the exported model, then eeball-train --init on the grown set."""
    from eeball.evaluation import evaluate as EV
    from eeball.training.mine_patches import hardest
    from eeball.training import dataset as D
    assert list(hardest(np.array([0.1, 0.9, 0.5, 0.7]), 2)) == [1, 3]
    assert list(hardest(np.array([0.2, 0.1]), 5)) == [0, 1]
    tmp, ds, models = pipeline["tmp"], pipeline["ds"], pipeline["models"]
    mined = tmp / "ds_mined"
    used = subprocess.run([PY, "-m", "eeball.training.mine_patches", "--dataset", str(ds), "--model", str(models), "--frames", "4",
                           "--seed", "902", "--out", str(mined)], cwd=ROOT, capture_output=True, text=True)
    assert used.returncode != 0 and "already used" in used.stderr  # 902 = the smoke set's validation seed
    info = json.loads(run(["-m", "eeball.training.mine_patches", "--dataset", str(ds), "--model", str(models), "--frames", "16",
                           "--seed", "951", "--negatives", "40", "--out", str(mined), "--json", "--quiet",
                           "--workers", "1"]))
    assert info["negatives_kept"] == min(40, info["negatives_scored"]) > 0
    m = D.load_split(mined, "train-mined951")
    neg = m["label"] == 0
    assert int(neg.sum()) == info["negatives_kept"] and int((~neg).sum()) == info["positives_kept"]
    assert (m["seed"] == 951).all() and (m["source"] == D.SOURCE_CANDIDATE).all()
    _, out, _ = EV.infer_engine(models, m["patches"][neg])
    assert out[:, 0].min() >= info["kept_confidence_min"] - 1e-6  # the hardest ones were kept
    base_train, grown = D.load_split(ds, "train"), D.load_split(mined, "train")
    assert len(grown["label"]) == len(base_train["label"]) + len(m["label"])
    for split in ("calib", "val"):  # unchanged: thresholds and evaluation see the base set
        assert np.array_equal(D.load_split(mined, split)["patches"], D.load_split(ds, split)["patches"])

    s = json.loads(run(["-m", "eeball.training.train", "--dataset", str(mined), "--out", str(tmp / "run_ft"), "--epochs", "1",
                        "--exit-epochs", "1", "--batch", "128", "--init", str(pipeline["run"] / "cnn.keras"),
                        "--quiet", "--json"]))
    assert s["train"]["total"] == len(grown["label"]) and s["cnn"]["init"].endswith("cnn.keras")
    assert s["params"] == {"cnn": 6686, "exit": 513}
    # the paper's confusion-cell weights reach the CNN's loss and its record
    assert s["loss"]["cnn_cells"] == {"w_tp": 1.0, "w_fn": 1.0, "w_fp": 1000.0, "w_tn": 1.0}


def test_recalibration_on_a_stand_alone_split(pipeline):
    """eeball-build-dataset --only-val into a new folder, then eeball-calibrate: the thresholds by
    eeball-train's rules on that split, the same network in the copy, the model folder untouched."""
    from eeball.evaluation import evaluate as EV
    from eeball.nn import export as E
    from eeball.training import dataset as D
    tmp, models = pipeline["tmp"], pipeline["models"]
    cal, out = tmp / "cal", tmp / "recal"
    b = json.loads(run(["-m", "eeball.training.build_dataset", "--only-val", "--val-frames", "16", "--seed", "960",
                        "--out", str(cal), "--json", "--quiet", "--workers", "1"]))
    assert list(b["splits"]) == ["val"] and b["splits"]["val"]["seed"] == 961
    before = {f.name: f.read_bytes() for f in models.iterdir() if f.is_file()}
    refused = subprocess.run([PY, "-m", "eeball.training.recalibrate", "--model", str(models), "--dataset", str(cal),
                              "--out", str(models)], cwd=ROOT, capture_output=True, text=True)
    assert refused.returncode != 0 and "new folder" in refused.stderr
    r = json.loads(run(["-m", "eeball.training.recalibrate", "--model", str(models), "--dataset", str(cal),
                        "--out", str(out), "--json"]))
    assert {f.name: f.read_bytes() for f in models.iterdir() if f.is_file()} == before
    d = D.load_split(cal, "val")
    e, o, _ = EV.infer_engine(models, d["patches"])
    neg, pos = d["label"] == 0, d["label"] == 1
    from eeball.training import calibrate as C
    # eeball-train's rules on this split: just above the hardest negative; the largest exit within 0.3 points
    assert r["accept_threshold"] == C.acceptance_threshold(o[:, 0], d["label"].astype(int))
    assert r["accept_threshold"] > o[neg, 0].max() and r["accept_threshold"] <= 1.0
    assert r["exit_threshold"] == C.exit_threshold(e, o[:, 0], d["label"].astype(int), r["accept_threshold"], 0.003)[0]
    tp = pos & (o[:, 0] >= r["accept_threshold"])
    assert 100 * (tp & (e < r["exit_threshold"])).sum() / pos.sum() <= 0.3 + 1e-9  # the exit's recall cost
    assert r["calibration_split"]["seed"] == 961 and r["previous"]["accept_threshold"] == pytest.approx(
        pipeline["train"]["thresholds"]["accept_threshold"])
    assert E.read_eenn(out / "ball_stage2.eenn")[1]["accept_threshold"] == pytest.approx(r["accept_threshold"])
    assert E.read_eenn(out / "ball_stage1.eenn")[1]["exit_threshold"] == pytest.approx(r["exit_threshold"])
    assert EV.thresholds_of(out) == pytest.approx((r["exit_threshold"], r["accept_threshold"]))
    # --accept: the acceptance threshold kept as given, the exit chosen by the rule at it
    kept = 0.5 * (r["accept_threshold"] + float(o[:, 0].min()))
    k = json.loads(run(["-m", "eeball.training.recalibrate", "--model", str(models), "--dataset", str(cal),
                        "--out", str(tmp / "recal_kept"), "--accept", repr(kept), "--json"]))
    assert k["accept_threshold"] == pytest.approx(kept) and "kept" in k["rule"]["accept"]
    assert k["exit_threshold"] == C.exit_threshold(e, o[:, 0], d["label"].astype(int), k["accept_threshold"], 0.003)[0]
    assert EV.thresholds_of(tmp / "recal_kept") == pytest.approx((k["exit_threshold"], k["accept_threshold"]))
    bad = subprocess.run([PY, "-m", "eeball.training.recalibrate", "--model", str(models), "--dataset", str(cal),
                          "--out", str(tmp / "recal_bad"), "--accept", "1.5"], cwd=ROOT, capture_output=True, text=True)
    assert bad.returncode == 2 and "--accept" in bad.stderr
