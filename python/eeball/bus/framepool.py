"""A pool of pre-rendered camera frames, replayed with fresh frame ids and
timestamps: the simulator renders slower than 60 Hz, the benchmarks need more.

Each pooled frame is encoded once; a replay only patches utime and frame_id,
which sit at fixed offsets right after the fingerprint of an encoded image_t.
"""
from __future__ import annotations

import struct
import sys
from dataclasses import dataclass

import numpy as np

from eeball.imaging import image_msg, rgb_to_yuyv

_UTIME_OFFSET, _FRAME_ID_OFFSET = 8, 16


@dataclass
class PooledFrame:
    camera: int
    encoded: bytearray           # image_t, YUYV
    ground_truth: dict | None    # the simulator's ground truth (None for synthetic frames)

    def message(self, frame_id: int, utime: int) -> bytes:
        struct.pack_into(">qq", self.encoded, _UTIME_OFFSET, utime, frame_id)
        return bytes(self.encoded)


def _simulator():
    from eeball import sim  # noqa: PLC0415  (the simulator is only loaded when wanted)
    return sim


def simulated_pool(size: int, seed: int, cameras=(0, 1), progress: bool = False) -> list[PooledFrame]:
    """size frames per camera from the scene simulator (random scenes)."""
    sim = _simulator()
    frames = []
    indices = range(size)
    if progress:
        from tqdm import tqdm
        indices = tqdm(indices, desc="rendering pool", unit="scene", file=sys.stderr)
    for i in indices:
        for cam in cameras:
            rgb, fields, gt = sim.render_frame(seed, i, cam)
            m = image_msg(rgb_to_yuyv(rgb), frame_id=0, camera=cam,
                          pose=(fields["rotation"], fields["translation"]),
                          fx=fields["fx"], fy=fields["fy"], cx=fields["cx"], cy=fields["cy"])
            frames.append(PooledFrame(cam, bytearray(m.encode()), gt))
    return frames


def scenario_pool(name: str, ticks: int, seed: int, cameras=(0, 1), rate: float = 30.0,
                  progress: bool = False) -> list[PooledFrame]:
    """ticks consecutive ticks of a simulator scenario (e.g. 'rolling'), both cameras per tick, in order."""
    sim = _simulator()
    from eeball.sim.render import Renderer  # noqa: PLC0415
    from eeball.sim.scenarios import Scenario  # noqa: PLC0415
    scenario, renderer = Scenario(name, seed, rate=rate), Renderer()
    frames = []
    ticks_iter = range(ticks)
    if progress:
        from tqdm import tqdm
        ticks_iter = tqdm(ticks_iter, desc=f"rendering {name}", unit="tick", file=sys.stderr)
    for tick in ticks_iter:
        scene = scenario.scene_at(tick)
        for cam in cameras:
            f = renderer.render(scene, cam, sim.camera_rng(seed, tick, cam))
            fields = f.fields
            m = image_msg(rgb_to_yuyv(f.rgb), frame_id=0, camera=cam, pose=(fields["rotation"], fields["translation"]),
                          fx=fields["fx"], fy=fields["fy"], cx=fields["cx"], cy=fields["cy"])
            frames.append(PooledFrame(cam, bytearray(m.encode()), f.gt))
    return frames


def synthetic_pool(size: int, cameras=(0, 1)) -> list[PooledFrame]:
    """Plain field frames without a ball (when the simulator is not wanted)."""
    from eeball.imaging import field_frame, pitched_pose
    frames = []
    for i in range(size):
        for cam in cameras:
            w, h = (640, 480) if cam == 0 else (320, 240)
            pose = pitched_pose(20, 0.5) if cam == 0 else pitched_pose(45, 0.45)
            m = image_msg(field_frame(w, h, seed=i), frame_id=0, camera=cam, pose=pose)
            frames.append(PooledFrame(cam, bytearray(m.encode()), None))
    return frames


def corrupt(encoded: bytes, rng: np.random.Generator) -> bytes:
    """A malformed variant of an encoded image_t, cycling through the kinds of damage."""
    kind = int(rng.integers(0, 5))
    b = bytearray(encoded)
    if kind == 0:
        return bytes(b[: int(rng.integers(1, len(b)))])            # truncated
    if kind == 1:
        b[0] ^= 0xFF                                                # wrong fingerprint
        return bytes(b)
    if kind == 2:
        struct.pack_into(">i", b, 25, -int(rng.integers(1, 1 << 20)))  # negative width
        return bytes(b)
    if kind == 3:
        return bytes(rng.integers(0, 256, int(rng.integers(1, 4096)), dtype=np.uint8))  # noise
    struct.pack_into(">d", b, 38, float("nan"))                     # NaN fx (offset 38)
    return bytes(b)
