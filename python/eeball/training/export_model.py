#!/usr/bin/env python3
"""Export a (trained) EE-CNN Keras model to the C++ engine's files, .tflite/.onnx peers and
C++ parity test vectors.

    eeball-export --keras config/models/ball_ee_cnn.keras --out config/models \
        [--exit-threshold T] [--accept-threshold T] [--patches val_patches.npy] [--no-peers]

--keras: a model from eeball.nn.model.build_ee_cnn (outputs [exit_conf, cnn_out]). A plain CNN
(build_cnn) is refused: train and attach the exit first.
--patches: uint8 [N,32,32,3] .npy (e.g. validation patches) for the test vectors
(default: 1,024 deterministic synthetic patches).
"""
import argparse
import json
import os
import sys
from pathlib import Path

os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--keras", required=True)
    ap.add_argument("--out", default="config/models")
    ap.add_argument("--force", action="store_true", help="overwrite the shipped networks when --out holds them")
    ap.add_argument("--exit-threshold", type=float)
    ap.add_argument("--accept-threshold", type=float)
    ap.add_argument("--patches")
    ap.add_argument("--no-peers", action="store_true")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    from eeball.training.shipped import refuse_unless_forced
    refuse_unless_forced(Path(args.out), args.force, "eeball-export")
    import keras
    import numpy as np
    from eeball.nn import export, model as M  # noqa: F401 - registers BallHead
    ee = keras.models.load_model(args.keras, compile=False)
    try:
        ee.get_layer("exit_dense")
    except ValueError:
        sys.exit(f"{args.keras}: no 'exit_dense' layer - not an EE-CNN (use eeball.nn.model.build_ee_cnn)")
    patches = np.load(args.patches) if args.patches else None
    s = export.export_engine_files(ee, args.out, args.exit_threshold, args.accept_threshold,
                                   test_patches=patches, peers=not args.no_peers,
                                   log=(lambda *_: None) if args.json else print)
    if args.json:
        print(json.dumps(s))


if __name__ == "__main__":
    main()
