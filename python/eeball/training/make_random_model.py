#!/usr/bin/env python3
"""Create the paper-architecture EE-CNN with random weights and random, non-trivial
BatchNorm statistics (calibrated so activations stay O(1)), save it and export it.

    eeball-make-random-model --out DIR [--seed 7] [--force]

A network with random weights exercises BN folding, every kernel and both exit/accept decisions in
the C++ parity tests. The default --out is config/models, which holds the shipped networks: they are
replaced only with --force.
"""
import argparse
import os
import sys
from pathlib import Path

os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")

import numpy as np


def randomize(ee, patches, seed):
    import keras
    from eeball.nn import model as M
    rng = np.random.default_rng(seed)
    for layer in ee.layers:
        w = layer.get_weights()
        if not w or isinstance(layer, keras.layers.BatchNormalization):
            continue
        layer.set_weights([rng.normal(0, 1.0 / np.sqrt(max(1, np.prod(v.shape[:-1]))), v.shape).astype(np.float32)
                           if v.ndim > 1 else rng.normal(0, 0.2, v.shape).astype(np.float32) for v in w])
    x = patches.astype(np.float32)
    for name, _, _, _ in M.BLOCKS:  # calibrate BN in network order
        bn = ee.get_layer(name + "_bn")
        pre = keras.Model(ee.input, ee.get_layer(name).output)(x[:256], training=False).numpy()
        mean = pre.reshape(-1, pre.shape[-1]).mean(0)
        var = pre.reshape(-1, pre.shape[-1]).var(0)
        c = len(mean)
        bn.set_weights([rng.uniform(0.5, 1.5, c).astype(np.float32),       # gamma
                        rng.normal(0.0, 0.3, c).astype(np.float32),        # beta
                        (mean + rng.normal(0, 0.2, c) * np.sqrt(var)).astype(np.float32),
                        (var * rng.uniform(0.5, 2.0, c) + 1e-4).astype(np.float32)])
    # exit head: give it a spread of confidences
    feat = keras.Model(ee.input, ee.get_layer(M.FEATURE_LAYER).output)(x[:256]).numpy()
    pooled = feat.reshape(-1, 8, 2, 8, 2, 8).max(axis=(2, 4)).reshape(len(feat), -1)
    k = rng.normal(0, 1, (512, 1)).astype(np.float32)
    z = pooled @ k
    k /= z.std() + 1e-6
    b = -(z / (z.std() + 1e-6)).mean()
    ee.get_layer("exit_dense").set_weights([k, np.array([b], np.float32)])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="config/models")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--no-peers", action="store_true", help="skip .tflite/.onnx")
    ap.add_argument("--force", action="store_true", help="overwrite the shipped networks when --out holds them")
    args = ap.parse_args(argv)
    from eeball.training.shipped import refuse_unless_forced
    refuse_unless_forced(Path(args.out), args.force, "eeball-make-random-model")
    import keras
    from eeball.nn import export, model as M
    keras.utils.set_random_seed(args.seed)
    base = M.build_cnn()
    ee = M.build_ee_cnn(base)
    patches = export.synthetic_patches(1024)
    randomize(ee, patches, args.seed)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    ee.save(out / "ball_ee_cnn.keras")
    export.export_engine_files(ee, out, test_patches=patches, peers=not args.no_peers)


if __name__ == "__main__":
    main()
