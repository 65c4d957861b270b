"""Export of the EE-CNN to the C++ engine's model files (+ .tflite/.onnx peers, test vectors).

Engine file format: modules/cnn/MODEL_FORMAT.md. Summary (little-endian):
    "EENN" | u32 version=1 | u32 stage (1|2) | u32 n_meta | u32 n_tensors
    n_meta  x (u16 name_len, name, f32 value)
    n_tensors x (u16 name_len, name, u32 ndim, u32 dims[ndim], f32 data[prod(dims)])
    u32 CRC32 (zlib) of every byte before it
Weights are stored unfolded (Keras layout); BatchNorm is folded by the C++ loader.
"""
from __future__ import annotations

import os
import struct
import tempfile
import zlib
from pathlib import Path

import numpy as np

from . import model as M

EENN_MAGIC = b"EENN"
EENN_VERSION = 1
TV_MAGIC = b"EETV"
TV_VERSION = 1
STAGE1_FILE = "ball_stage1.eenn"
STAGE2_FILE = "ball_stage2.eenn"
TEST_VECTORS_FILE = "test_vectors.bin"


# --------------------------------------------------------------------------- engine files
def _layer_tensors(ee, name: str) -> list[tuple[str, np.ndarray]]:
    layer = ee.get_layer(name)
    w = [np.asarray(v, dtype=np.float32) for v in layer.get_weights()]
    cls = layer.__class__.__name__
    if cls == "SeparableConv2D":
        return [(f"{name}/depthwise", w[0]), (f"{name}/pointwise", w[1])]
    if cls == "Conv2D":
        return [(f"{name}/kernel", w[0])]
    if cls == "BatchNormalization":
        base = name[:-3]  # strip "_bn"
        return [(f"{base}/bn/gamma", w[0]), (f"{base}/bn/beta", w[1]),
                (f"{base}/bn/moving_mean", w[2]), (f"{base}/bn/moving_variance", w[3])]
    if cls == "Dense":
        return [(f"{name}/kernel", w[0]), (f"{name}/bias", w[1])]
    raise ValueError(f"unexpected layer {name} ({cls})")


def _bn_eps(ee, block: str) -> float:
    return float(ee.get_layer(block + "_bn").epsilon)


def _alpha(ee) -> float:
    a = float(ee.get_layer("sep1_act").negative_slope)
    for name, _, _, _ in M.BLOCKS:
        if abs(float(ee.get_layer(name + "_act").negative_slope) - a) > 0:
            raise ValueError("all LeakyReLU layers must share one alpha")
    return a


def write_eenn(path: Path, stage: int, meta: dict[str, float], tensors: list[tuple[str, np.ndarray]]) -> None:
    out = bytearray()
    out += EENN_MAGIC + struct.pack("<III", EENN_VERSION, stage, len(meta)) + struct.pack("<I", len(tensors))
    for k, v in meta.items():
        kb = k.encode()
        out += struct.pack("<H", len(kb)) + kb + struct.pack("<f", float(v))
    for k, a in tensors:
        kb = k.encode()
        a = np.ascontiguousarray(a, dtype="<f4")
        out += struct.pack("<H", len(kb)) + kb + struct.pack("<I", a.ndim) + struct.pack(f"<{a.ndim}I", *a.shape)
        out += a.tobytes()
    out += struct.pack("<I", zlib.crc32(bytes(out)) & 0xFFFFFFFF)
    Path(path).write_bytes(bytes(out))


def read_eenn(path: Path) -> tuple[int, dict[str, float], dict[str, np.ndarray]]:
    """Python reader (for tests/tools); the C++ loader is the reference."""
    data = Path(path).read_bytes()
    if zlib.crc32(data[:-4]) & 0xFFFFFFFF != struct.unpack("<I", data[-4:])[0]:
        raise ValueError(f"{path}: CRC mismatch")
    assert data[:4] == EENN_MAGIC
    ver, stage, nm, nt = struct.unpack_from("<IIII", data, 4)
    off = 20
    meta, tensors = {}, {}
    for _ in range(nm):
        (n,) = struct.unpack_from("<H", data, off); off += 2
        k = data[off:off + n].decode(); off += n
        (meta[k],) = struct.unpack_from("<f", data, off); off += 4
    for _ in range(nt):
        (n,) = struct.unpack_from("<H", data, off); off += 2
        k = data[off:off + n].decode(); off += n
        (nd,) = struct.unpack_from("<I", data, off); off += 4
        dims = struct.unpack_from(f"<{nd}I", data, off); off += 4 * nd
        cnt = int(np.prod(dims)) if nd else 1
        tensors[k] = np.frombuffer(data, "<f4", cnt, off).reshape(dims); off += 4 * cnt
    return stage, meta, tensors


def engine_tensors(ee) -> tuple[list, list, dict, dict]:
    """Tensors and metadata of both stage files from an EE-CNN Keras model."""
    t1 = _layer_tensors(ee, "sep1") + _layer_tensors(ee, "sep1_bn")
    t1 += [("exit/kernel", np.asarray(ee.get_layer("exit_dense").get_weights()[0], np.float32)),
           ("exit/bias", np.asarray(ee.get_layer("exit_dense").get_weights()[1], np.float32))]
    t2 = []
    for name, _, _, _ in M.BLOCKS[1:]:
        t2 += _layer_tensors(ee, name) + _layer_tensors(ee, name + "_bn")
    t2 += _layer_tensors(ee, "dense")
    alpha = _alpha(ee)
    scale = float(ee.get_layer("scale").scale)
    m1 = {"leaky_alpha": alpha, "input_scale": scale, "sep1/bn/epsilon": _bn_eps(ee, "sep1")}
    m2 = {"leaky_alpha": alpha}
    for name, _, _, _ in M.BLOCKS[1:]:
        m2[f"{name}/bn/epsilon"] = _bn_eps(ee, name)
    return t1, t2, m1, m2


# --------------------------------------------------------------------------- test patches
def synthetic_patches(n: int, seed: int = 1234) -> np.ndarray:
    """Deterministic, varied 32x32 RGB uint8 patches: noise, field-like, ball-like."""
    rng = np.random.default_rng(seed)
    yy, xx = np.mgrid[0:32, 0:32].astype(np.float32) + 0.5
    out = np.empty((n, 32, 32, 3), np.uint8)
    for i in range(n):
        kind = i % 4
        if kind == 0:
            img = rng.uniform(0, 255, (32, 32, 3))
        else:
            base = np.array([40, 120, 40]) * rng.uniform(0.5, 1.5) + rng.normal(0, 10, 3)
            img = np.broadcast_to(base, (32, 32, 3)).astype(np.float64) + rng.normal(0, 12, (32, 32, 3))
            if kind == 1 or rng.uniform() < 0.3:  # a white line
                a, c = rng.uniform(0, np.pi), rng.uniform(-16, 16)
                d = np.abs((xx - 16) * np.cos(a) + (yy - 16) * np.sin(a) - c)
                img[d < rng.uniform(1, 4)] = rng.uniform(180, 255)
            if kind >= 2:  # a ball: white disc with dark patches, possibly cut by the border
                cx, cy, r = rng.uniform(-2, 34), rng.uniform(-2, 34), rng.uniform(4, 16)
                inside = (xx - cx) ** 2 + (yy - cy) ** 2 < r * r
                img[inside] = rng.uniform(170, 250) + rng.normal(0, 8, (inside.sum(), 1))
                for _ in range(rng.integers(2, 6)):
                    px, py = cx + rng.uniform(-r, r), cy + rng.uniform(-r, r)
                    blob = inside & ((xx - px) ** 2 + (yy - py) ** 2 < (r * 0.3) ** 2)
                    img[blob] = rng.uniform(0, 60)
            img *= rng.uniform(0.6, 1.3)
        out[i] = np.clip(img, 0, 255).astype(np.uint8)
    return out


def _gap_threshold(values: np.ndarray, quantile: float, min_gap: float = 2e-3) -> float:
    """A threshold near `quantile` that no value lies within min_gap/2 of (stable decisions)."""
    v = np.sort(values.astype(np.float64))
    target = int(np.clip(quantile * len(v), 1, len(v) - 1))
    for d in range(len(v)):
        for k in (target + d, target - d):
            if 1 <= k < len(v) and v[k] - v[k - 1] >= min_gap:
                return float(0.5 * (v[k] + v[k - 1]))
    return float(0.5 * (v[target] + v[target - 1]))


def stable_thresholds(ee, patches: np.ndarray, exit_rate: float = 0.43, accept_rate: float = 0.9):
    """Thresholds for a model without a validation set (random weights): exit ~exit_rate of the
    patches; accept the top (1-accept_rate) of the rest; no patch within 1e-3 of a threshold."""
    exit_conf, out = ee.predict(patches.astype(np.float32), verbose=0, batch_size=256)
    et = _gap_threshold(exit_conf[:, 0], exit_rate)
    at = _gap_threshold(out[:, 0], accept_rate)
    return et, at


def write_test_vectors(path: Path, stage1, stage2, full, patches: np.ndarray, exit_threshold: float,
                       accept_threshold: float, n_full_features: int = 16, n_sampled: int = 64,
                       seed: int = 99) -> dict:
    x = patches.astype(np.float32)
    feat, exit_conf = stage1.predict(x, verbose=0, batch_size=256)
    s2 = stage2.predict(feat, verbose=0, batch_size=256)
    fo = full.predict(x, verbose=0, batch_size=256)
    n = len(patches)
    rng = np.random.default_rng(seed)
    idx = np.sort(rng.choice(16 * 16 * 8, n_sampled, replace=False)).astype("<u4")
    flat = feat.reshape(n, -1)
    out = bytearray()
    out += TV_MAGIC + struct.pack("<IIII", TV_VERSION, n, n_full_features, n_sampled)
    out += struct.pack("<ff", exit_threshold, accept_threshold)
    out += idx.tobytes()
    out += np.ascontiguousarray(patches, np.uint8).tobytes()
    out += np.ascontiguousarray(exit_conf[:, 0], "<f4").tobytes()
    out += np.ascontiguousarray(s2, "<f4").tobytes()
    out += np.ascontiguousarray(fo, "<f4").tobytes()
    out += np.ascontiguousarray(flat[:, idx], "<f4").tobytes()
    out += np.ascontiguousarray(flat[:n_full_features], "<f4").tobytes()
    out += struct.pack("<I", zlib.crc32(bytes(out)) & 0xFFFFFFFF)
    Path(path).write_bytes(bytes(out))
    exits = exit_conf[:, 0] < exit_threshold
    return {"patches": n, "exit_rate": float(exits.mean()),
            "accept_rate": float(((~exits) & (s2[:, 0] >= accept_threshold)).mean()),
            "max_abs_stage2_vs_full": float(np.abs(s2 - fo).max())}


# --------------------------------------------------------------------------- peers
def _concrete(model, shape):
    import tensorflow as tf

    @tf.function(input_signature=[tf.TensorSpec([1, *shape], tf.float32, name="input")])
    def fn(x):
        y = model(x, training=False)
        return {f"out{i}": t for i, t in enumerate(y)} if isinstance(y, (list, tuple)) else {"out0": y}
    return fn.get_concrete_function()


def write_tflite(model, shape, path: Path) -> None:
    """Float32 .tflite of the model with frozen weights (BN folded by the converter)."""
    import tensorflow as tf
    from tensorflow.python.framework.convert_to_constants import convert_variables_to_constants_v2
    frozen = convert_variables_to_constants_v2(_concrete(model, shape))
    conv = tf.lite.TFLiteConverter.from_concrete_functions([frozen])
    Path(path).write_bytes(conv.convert())


def write_onnx(model, shape, path: Path) -> str:
    """ONNX through tf2onnx from the model's concrete tf.function (opset 13).
    Returns the route taken ("tf2onnx.from_function" or "tf2onnx.from_tflite")."""
    import tensorflow as tf
    import tf2onnx
    spec = [tf.TensorSpec([1, *shape], tf.float32, name="input")]

    @tf.function(input_signature=spec)
    def fn(x):
        return model(x, training=False)
    try:
        tf2onnx.convert.from_function(fn, input_signature=spec, opset=13, output_path=str(path))
        return "tf2onnx.from_function"
    except Exception as e:  # noqa: BLE001 - fall back to the .tflite route and say so
        tfl = Path(str(path) + ".tmp.tflite")
        write_tflite(model, shape, tfl)
        tf2onnx.convert.from_tflite(str(tfl), opset=13, output_path=str(path))
        tfl.unlink()
        return f"tf2onnx.from_tflite (from_function failed: {type(e).__name__}: {e})"


# --------------------------------------------------------------------------- main entry
def export_engine_files(models, out_dir, exit_threshold: float | None = None,
                        accept_threshold: float | None = None, test_patches: np.ndarray | None = None,
                        n_test: int = 1024, peers: bool = True, log=print) -> dict:
    """Export the EE-CNN for the C++ engine and the speed peers.

    models: the EE-CNN Keras model (from nn.model.build_ee_cnn, possibly trained).
    exit_threshold: stage 1 rejects when exit confidence < exit_threshold.
    accept_threshold: stage 2 accepts a ball when confidence >= accept_threshold.
    If a threshold is None, one is chosen on the test patches (see stable_thresholds).
    test_patches: uint8 [N,32,32,3] (e.g. validation patches); default: synthetic_patches(n_test).
    Writes ball_stage1.eenn, ball_stage2.eenn, test_vectors.bin and (peers=True)
    ball_full/ball_stage1/ball_stage2 .tflite and .onnx. Returns a summary dict.
    """
    ee = models[0] if isinstance(models, (list, tuple)) else models
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    stage1, stage2 = M.split_stages(ee)
    full = ee.get_layer("head")  # noqa: F841 - ensures it is an EE-CNN
    import keras
    full = keras.Model(ee.input, ee.outputs[1], name="ball_full")
    if test_patches is None:
        test_patches = synthetic_patches(n_test)
    if exit_threshold is None or accept_threshold is None:
        et, at = stable_thresholds(ee, test_patches)
        exit_threshold = et if exit_threshold is None else exit_threshold
        accept_threshold = at if accept_threshold is None else accept_threshold
    t1, t2, m1, m2 = engine_tensors(ee)
    m1["exit_threshold"] = exit_threshold
    m2["accept_threshold"] = accept_threshold
    write_eenn(out_dir / STAGE1_FILE, 1, m1, t1)
    write_eenn(out_dir / STAGE2_FILE, 2, m2, t2)
    summary = {"exit_threshold": exit_threshold, "accept_threshold": accept_threshold,
               "files": [STAGE1_FILE, STAGE2_FILE, TEST_VECTORS_FILE]}
    summary["test_vectors"] = write_test_vectors(out_dir / TEST_VECTORS_FILE, stage1, stage2, full,
                                                 test_patches, exit_threshold, accept_threshold)
    if peers:
        for name, mdl, shape in (("ball_full", full, (32, 32, 3)), ("ball_stage1", stage1, (32, 32, 3)),
                                 ("ball_stage2", stage2, (16, 16, 8))):
            write_tflite(mdl, shape, out_dir / f"{name}.tflite")
            route = write_onnx(mdl, shape, out_dir / f"{name}.onnx")
            summary["files"] += [f"{name}.tflite", f"{name}.onnx"]
            summary.setdefault("onnx_route", {})[name] = route
    log(f"exported to {out_dir}: {summary}")
    return summary
