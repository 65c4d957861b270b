"""The project's C++ code for Python (docs/python.md): the CNN engine, the patch extractor, the
candidate stage and the NAO V6 kinematics, built from the same CMake build as the programs.

    from eeball import native
    net = native.network("config/models")                   # BallNetwork, thresholds from the .eenn files
    exit_conf, conf, centre = net.infer(patches)            # uint8 (N, 32, 32, 3) RGB
    img = native.Image.read("frame.png")                    # YUYV, as the robot holds it
    patches = native.PatchExtractor().cut(img, [[x0, y0, side], ...])
    result = native.CandidateStage().run(img, frame)        # frame: fx, fy, cx, cy, rotation, translation, camera
    rotation, translation = native.camera_to_ground(native.RobotState(joints), "top")

The extension (``_native``) is found next to this file (``cmake --install``) or in the build folder
(``paths.build_dir()/python/eeball/native``: a checkout after ``./scripts/setup.sh``).
"""
from __future__ import annotations

from pathlib import Path

from eeball import paths


def extension_folder() -> Path:
    """Where a checkout's build puts the extension."""
    return paths.build_dir() / "python" / "eeball" / "native"


__path__.append(str(extension_folder()))  # after this file's own folder (an installed extension)

try:
    from eeball.native._native import (  # noqa: E402
        JOINT_NAMES, BallNetwork, CameraCalibration, CandidateStage, Image, ModelError, PatchExtractor, RobotState,
        best_cnn_level, camera_to_ground, cnn_levels, torso_to_ground)
except ImportError as e:  # pragma: no cover - depends on the build
    raise ImportError(f"eeball.native: the C++ extension is not built or does not load ({e}); build it with "
                      f"./scripts/setup.sh (or: ninja -C {paths.build_dir()} eeball_native)") from e

from eeball.native._native import __file__ as extension_file  # noqa: E402


def network(model_dir: str | Path, level: str | None = None) -> BallNetwork:
    """The two stage files of a model folder (``ball_stage1.eenn``, ``ball_stage2.eenn``)."""
    d = Path(model_dir)
    return BallNetwork(str(d / "ball_stage1.eenn"), str(d / "ball_stage2.eenn"), level)


__all__ = ["JOINT_NAMES", "BallNetwork", "CameraCalibration", "CandidateStage", "Image", "ModelError",
           "PatchExtractor", "RobotState", "best_cnn_level", "camera_to_ground", "cnn_levels", "extension_file",
           "extension_folder", "network", "torso_to_ground"]
