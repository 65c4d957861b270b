"""The Keras model is the paper's (parameter counts, layer sequence) and the export round-trips."""
import os
import sys

import numpy as np
import pytest

os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "3")

from eeball import paths

ROOT = paths.root()
keras = pytest.importorskip("keras")
from eeball.nn import export as E
from eeball.nn import model as M


@pytest.fixture(scope="module")
def models():
    base = M.build_cnn()
    n_base = base.count_params()
    ee = M.build_ee_cnn(base)
    s1, s2 = M.split_stages(ee)
    return base, n_base, ee, s1, s2


def test_parameter_counts(models):
    base, n_base, ee, _, _ = models
    assert n_base == M.CNN_PARAMS == 6686
    assert ee.count_params() - n_base == M.EXIT_PARAMS == 513
    assert ee.get_layer("exit_dense").count_params() == 513


def test_layer_sequence(models):
    base = models[0]
    seq = M.layer_sequence(base)
    kinds = [k for k, _ in seq]
    expected = ["Rescaling"]
    for _, kind, _, _ in M.BLOCKS:
        expected += ["SeparableConv2D" if kind == "sep" else "Conv2D", "BatchNormalization", "LeakyReLU"]
    expected += ["Flatten", "Dense", "BallHead"]
    assert kinds == expected
    shapes = {
        "sep1": (16, 16, 8), "conv1": (16, 16, 4), "sep2": (8, 8, 16), "conv2": (8, 8, 8),
        "sep3": (4, 4, 20), "conv3": (4, 4, 12), "sep4": (2, 2, 32), "conv4": (2, 2, 16),
    }
    for name, kind, filters, dm in M.BLOCKS:
        layer = base.get_layer(name)
        assert tuple(layer.output.shape[1:]) == shapes[name]
        assert layer.use_bias is False and layer.padding == "same"
        if kind == "sep":
            assert layer.strides == (2, 2) and layer.kernel_size == (3, 3) and layer.depth_multiplier == dm
        else:
            assert layer.kernel_size == (1, 1) and layer.strides == (1, 1)
    assert tuple(base.get_layer("flatten").output.shape[1:]) == (64,)
    assert base.get_layer("dense").units == 3 and base.get_layer("dense").use_bias
    assert tuple(base.output.shape[1:]) == (3,)


def test_exit_and_freeze(models):
    _, _, ee, s1, s2 = models
    assert tuple(ee.get_layer("exit_pool").output.shape[1:]) == (8, 8, 8)
    assert tuple(ee.get_layer("exit_flatten").output.shape[1:]) == (512,)
    trainable = [w.name for w in ee.trainable_weights]
    assert len(trainable) == 2  # only the exit Dense kernel and bias
    assert [tuple(o.shape[1:]) for o in s1.outputs] == [(16, 16, 8), (1,)]
    assert tuple(s2.input.shape[1:]) == (16, 16, 8) and tuple(s2.output.shape[1:]) == (3,)


def test_stages_compose_to_full(models):
    _, _, ee, s1, s2 = models
    x = E.synthetic_patches(8).astype(np.float32)
    feat, conf = s1.predict(x, verbose=0)
    exit_conf, full = ee.predict(x, verbose=0)
    np.testing.assert_allclose(conf, exit_conf, atol=1e-6)
    np.testing.assert_allclose(s2.predict(feat, verbose=0), full, atol=1e-5)
    assert np.all((full[:, 0] > 0) & (full[:, 0] < 1))


def test_engine_file_roundtrip(models, tmp_path):
    _, _, ee, _, _ = models
    t1, t2, m1, m2 = E.engine_tensors(ee)
    m1["exit_threshold"] = 0.3
    E.write_eenn(tmp_path / "s1.eenn", 1, m1, t1)
    stage, meta, tensors = E.read_eenn(tmp_path / "s1.eenn")
    assert stage == 1 and abs(meta["exit_threshold"] - 0.3) < 1e-7
    assert tensors["sep1/pointwise"].shape == (1, 1, 3, 8)
    assert tensors["sep1/depthwise"].shape == (3, 3, 3, 1)
    assert tensors["exit/kernel"].shape == (512, 1)
    E.write_eenn(tmp_path / "s2.eenn", 2, m2, t2)
    _, _, t = E.read_eenn(tmp_path / "s2.eenn")
    assert t["sep4/depthwise"].shape == (3, 3, 12, 8) and t["sep4/pointwise"].shape == (1, 1, 96, 32)
    assert t["dense/kernel"].shape == (64, 3)
    total = sum(v.size for v in t.values()) + sum(v.size for _, v in t1)
    assert total == M.CNN_PARAMS + M.EXIT_PARAMS
    data = bytearray((tmp_path / "s2.eenn").read_bytes())
    data[100] ^= 1
    (tmp_path / "bad.eenn").write_bytes(bytes(data))
    with pytest.raises(ValueError, match="CRC"):
        E.read_eenn(tmp_path / "bad.eenn")


def test_shipped_model_files_match_architecture():
    md = ROOT / "config" / "models"
    if not (md / "ball_stage1.eenn").exists():
        pytest.skip("no exported model")
    s1 = E.read_eenn(md / "ball_stage1.eenn")
    s2 = E.read_eenn(md / "ball_stage2.eenn")
    assert s1[0] == 1 and s2[0] == 2
    n = sum(v.size for v in s1[2].values()) + sum(v.size for v in s2[2].values())
    assert n == M.CNN_PARAMS + M.EXIT_PARAMS
    assert 0 < s1[1]["exit_threshold"] < 1 and 0 < s2[1]["accept_threshold"] < 1


def test_bench_script_smoke():
    """eeball-bench-cnn runs end to end (few measurements) and reports the required keys."""
    import json
    import subprocess
    exes = [paths.bin_dir() / "cnn_bench", ROOT / "build/bin/cnn_bench", *sorted(ROOT.glob("build*/bin/cnn_bench"))]
    exe = next((e for e in exes if e.exists()), None)
    if exe is None or not (ROOT / "config/models/test_vectors.bin").exists():
        pytest.skip("cnn_bench not built or no exported model")
    out = subprocess.run([sys.executable, "-m", "eeball.tools.bench_cnn", "--json", "--measurements", "200",
                          "--rounds", "2", "--cand-frames", "0", "--bench-exe", str(exe)], check=True, capture_output=True, text=True,
                         timeout=600).stdout
    d = json.loads(out)
    # every runtime is reported from its fastest of the interleaved rounds
    assert d["rounds"] == 2 and len(d["ours_full_us_median_per_round"]) == 2
    assert d["ours"][d["best_level"]]["full_us_median"] == min(d["ours_full_us_median_per_round"])
    assert d["litert"]["full_us_median"] == min(d["litert"]["full_us_median_per_round"])
    assert len(d["litert"]["full_us_median_per_round"]) == 2
    for level, v in d["ours"].items():
        assert level in ("scalar", "sse42", "avx2")
        for k in ("full_us_median", "stage1_us_median", "stage2_us_median", "ee_mean_us"):
            assert v[k] > 0
    for k in ("speedup_full_vs_litert",):
        assert d[k] > 0
    assert d["litert"]["full_us_median"] > 0 and d["litert"]["stage1_us_median"] > 0
    assert d["onnxruntime"]["full_us_median"] > 0 and d["opencv"]["full_us_median"] > 0
    for peer in ("litert", "onnxruntime", "opencv"):
        assert d[peer]["max_abs_diff_vs_keras"] < 1e-4


def test_bench_cnn_reports_every_runtime_from_its_median_round():
    from eeball.tools.bench_cnn import median_round
    rounds = [{"full": 3.0}, {"full": 1.0}, {"full": 2.0}, {"full": 9.0}]
    assert median_round(rounds, lambda r: r["full"])["full"] == 2.0   # lower middle of 1, 2, 3, 9
    assert median_round(rounds[:3], lambda r: r["full"])["full"] == 2.0
    assert median_round(rounds[1:2], lambda r: r["full"])["full"] == 1.0
