"""The simulator's NV12 4:2:0 output (eeball.sim.yuv, eeball-simulate --pixel-format nv12): the
layout of image_t's FORMAT_NV12, the same scenes as YUYV, files and LCM messages."""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

from eeball import paths, sim
from eeball.sim import yuv
from eeball.sim.camera import CAMERA_BOTTOM


def test_nv12_layout_from_yuv422():
    rng = np.random.default_rng(1)
    y = rng.integers(0, 256, (4, 6), dtype=np.uint8)
    u = rng.integers(0, 256, (4, 3), dtype=np.uint8)
    v = rng.integers(0, 256, (4, 3), dtype=np.uint8)
    nv12 = yuv.yuv422_to_nv12(y, u, v)
    assert nv12.shape == (6, 6) and nv12.dtype == np.uint8
    assert np.array_equal(nv12[:4], y)                       # the Y plane first, unchanged
    uv = nv12[4:].reshape(2, 3, 2)                            # then U V pairs at half width and height
    ui, vi = u.astype(int), v.astype(int)
    assert (uv[:, :, 0] == (ui[0::2] + ui[1::2] + 1) // 2).all()   # rounded-up mean of the two rows
    assert (uv[:, :, 1] == (vi[0::2] + vi[1::2] + 1) // 2).all()
    # the pixel (x, y) rule of image_t: U = data[stride * (h + y / 2) + (x / 2) * 2], V one byte on
    flat = nv12.reshape(-1)
    for x, yy in ((0, 0), (5, 3), (2, 1)):
        assert flat[6 * (4 + yy // 2) + (x // 2) * 2] == uv[yy // 2, x // 2, 0]
        assert flat[6 * (4 + yy // 2) + (x // 2) * 2 + 1] == uv[yy // 2, x // 2, 1]
    with pytest.raises(ValueError):
        yuv.yuv422_to_nv12(y[:3], u[:3], v[:3])


def test_nv12_round_trips():
    rng = np.random.default_rng(2)
    rgb = rng.integers(0, 256, (8, 10, 3), dtype=np.uint8)
    yuyv = yuv.rgb_to_yuyv(rgb)
    nv12 = yuv.rgb_to_nv12(rgb)
    assert np.array_equal(nv12, yuv.yuyv_to_nv12(yuyv))
    y, uv = yuv.nv12_planes(nv12)
    assert np.array_equal(y, yuv.unpack_yuyv(yuyv)[0])
    # back to YUYV: each block's chroma on both rows; NV12 of that is the same NV12
    back = yuv.nv12_to_yuyv(nv12)
    assert back.shape == yuyv.shape
    assert np.array_equal(back.reshape(8, 5, 4)[0::2, :, 1], back.reshape(8, 5, 4)[1::2, :, 1])
    assert np.array_equal(yuv.yuyv_to_nv12(back), nv12)
    assert np.array_equal(yuv.nv12_to_rgb(nv12.tobytes(), 10, 8), yuv.yuyv_to_rgb(back))
    # smooth colours survive 4:2:0 (the NAO's 4:2:2 bound of the YUYV tests)
    smooth = np.zeros((8, 10, 3), np.uint8)
    smooth[...] = (40, 160, 90)
    assert np.abs(yuv.nv12_to_rgb(yuv.rgb_to_nv12(smooth)).astype(int) - smooth).max() <= 2


def test_simulator_writes_nv12_files_of_the_same_scenes(tmp_path):
    from eeball.sim import simulate
    a, b = tmp_path / "yuyv", tmp_path / "nv12"
    common = ["--seed", "9", "--frames", "2", "--quiet", "--cameras", "bottom"]
    assert simulate.main(common + ["--out", str(a)]) == 0
    assert simulate.main(common + ["--out", str(b), "--pixel-format", "nv12"]) == 0
    meta = json.loads((b / "meta.json").read_text())
    assert meta["pixel_format"] == "nv12" and "png" not in meta
    ra = [json.loads(x) for x in (a / "frames.jsonl").read_text().splitlines()]
    rb = [json.loads(x) for x in (b / "frames.jsonl").read_text().splitlines()]
    assert len(ra) == len(rb) == 2
    for p, q in zip(ra, rb):
        assert q["file"].endswith(".nv12") and q["pixel_format"] == "nv12" and "pixel_format" not in p
        assert {k: v for k, v in p.items() if k != "file"} == {k: v for k, v in q.items()
                                                              if k not in ("file", "pixel_format")}
        raw = (b / q["file"]).read_bytes()
        w, h = q["width"], q["height"]
        assert (w, h) == (320, 240) and len(raw) == w * h * 3 // 2
        # the frame the YUYV run wrote a PNG of, as NV12: its Y plane and its 4:2:0 chroma
        f = sim.render_frame_full(9, q["frame_id"], CAMERA_BOTTOM)
        assert raw == yuv.yuyv_to_nv12(f.yuyv).tobytes()
        y, _ = yuv.nv12_planes(raw, w, h)
        assert np.array_equal(y, yuv.unpack_yuyv(f.yuyv)[0])


def test_nv12_lcm_message():
    lcm = pytest.importorskip("lcm")
    from eeball.bus import lcmtypes
    try:
        spl = lcmtypes.spl()
    except RuntimeError as e:
        pytest.skip(str(e))
    if not hasattr(spl.image_t, "FORMAT_NV12"):
        pytest.skip("the installed LCM types predate FORMAT_NV12: ./scripts/setup.sh reinstalls them")
    from eeball.sim import simulate
    f = sim.render_frame_full(5, 0, CAMERA_BOTTOM)
    img, _ = simulate.make_messages(spl, f, CAMERA_BOTTOM, 3, 1000, "random", pixel_format="nv12")
    lc = lcm.LCM("memq://")
    got = []
    lc.subscribe("CAMERA_BOTTOM", lambda ch, data: got.append(spl.image_t.decode(data)))
    lc.publish("CAMERA_BOTTOM", img.encode())
    lc.handle_timeout(100)
    im = got[0]
    assert im.pixel_format == spl.image_t.FORMAT_NV12 == 5
    assert (im.width, im.height, im.row_stride, im.size) == (320, 240, 320, 320 * 240 * 3 // 2)
    assert im.data == yuv.yuyv_to_nv12(f.yuyv).tobytes()


def test_run_perception_reads_nv12_frames(tmp_path):
    """run_perception on NV12 files: every frame read (as NV12: the C++ tests check that the graph
    gives on NV12 what it gives on the same pixels as YUYV), candidates found; a truncated file is
    reported as unreadable, not a crash."""
    binary = paths.bin_dir() / "run_perception"
    if not binary.exists():
        pytest.skip(f"{binary} not built")
    from eeball.sim import simulate
    nv12 = tmp_path / "nv12"
    assert simulate.main(["--seed", "21", "--frames", "3", "--quiet", "--out", str(nv12),
                          "--pixel-format", "nv12"]) == 0
    recs = [json.loads(x) for x in (nv12 / "frames.jsonl").read_text().splitlines()]
    broken = tmp_path / "broken"
    (broken / "images").mkdir(parents=True)
    (broken / "images" / "x.nv12").write_bytes(b"\x10" * 100)
    (broken / "frames.jsonl").write_text(json.dumps({**recs[0], "file": "images/x.nv12"}) + "\n")

    def percepts(folder: Path):
        r = subprocess.run([str(binary), "--sim", str(folder), "--quiet"], capture_output=True, text=True,
                           timeout=300)
        assert r.returncode == 0, r.stderr
        return [json.loads(x) for x in r.stdout.splitlines() if x.strip()]

    a = percepts(nv12)
    assert len(a) == 6 and all(p["status"] != "unreadable" for p in a)
    assert sum(p["candidates"] for p in a) > 0
    assert percepts(broken)[0]["status"] == "unreadable"
