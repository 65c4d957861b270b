#!/usr/bin/env python3
"""Scene simulator: NAO camera images with ground truth, as files or as a live LCM stream.

  eeball-simulate --seed S --frames N --out DIR [--start K] [--cameras top,bottom] [--scenario NAME]
              [--pixel-format yuyv|nv12]
  eeball-simulate --publish [--rate 30] [--cameras top,bottom] [--scenario NAME] [--duration S]
              [--frames N] [--pool N] [--url URL] [--pose-in-image] [--pixel-format yuyv|nv12]

--pixel-format nv12: the camera delivers NV12 4:2:0 (the Booster K1's layout): files are raw NV12
images (images/*.nv12, height * 3/2 rows of width bytes) instead of PNGs, published images
FORMAT_NV12; the same scenes (the 4:2:0 chroma is the mean of the 4:2:2 chroma's row pairs).

--publish streams CAMERA_TOP/CAMERA_BOTTOM (image_t), SIM_GROUND_TRUTH and ROBOT_STATE
(robot_state_t, 100 Hz); by default the images carry no pose (zero rotation/translation):
the receiver computes it from ROBOT_STATE, as on a NAO.
  eeball-simulate --bench [--frames N] [--json]

See docs/simulator.md for the file format and the effects.
"""
from __future__ import annotations

import argparse
import json
import queue as queue_mod
import signal
import threading
import sys
import time
from pathlib import Path

import cv2

from eeball.bus import channels as CH
from eeball import sim
from eeball.sim import render as R
from eeball.sim import yuv
from eeball.sim.camera import CAMERA_NAMES
from eeball.sim.scenarios import SCENARIOS, Scenario

CAMERA_IDS = {"top": 0, "bottom": 1}


def parse_cameras(text: str) -> list[int]:
    cams = []
    for name in text.split(","):
        name = name.strip().lower()
        if name not in CAMERA_IDS:
            raise SystemExit(f"unknown camera {name!r} (use top, bottom)")
        cams.append(CAMERA_IDS[name])
    return cams


def progress(total, disable=False, desc=""):
    try:
        from tqdm import tqdm
        return tqdm(total=total, disable=disable or total < 20, desc=desc, unit="frame",
                    file=sys.stderr)
    except ImportError:                    # pragma: no cover
        class _Null:
            def update(self, n=1):
                pass

            def close(self):
                pass
        return _Null()


def render_tick(scenario: Scenario, renderer: R.Renderer, seed: int, tick: int, camera: int,
                kinematic: bool = False):
    """Frame `tick` of the scenario; kinematic: the random scenes too get a robot state
    (the live stream, where every frame's pose comes from ROBOT_STATE)."""
    scene = scenario.scene_at(tick, random_states=kinematic)
    frame = renderer.render(scene, camera, sim.camera_rng(seed, tick, camera))
    frame.gt["scenario"] = scenario.name
    return frame


# ----------------------------------------------------------------------------- workers

_WORKER = {}


def _worker_init(scenario: str, seed: int, rate: float, kinematic: bool = False):
    cv2.setNumThreads(1)
    R.warm_up()
    _WORKER["scenario"] = Scenario(scenario, seed, rate=rate)
    _WORKER["renderer"] = R.Renderer()
    _WORKER["seed"] = seed
    _WORKER["kinematic"] = kinematic


def _worker_tick(job):
    tick, cams = job
    out = []
    for c in cams:
        f = render_tick(_WORKER["scenario"], _WORKER["renderer"], _WORKER["seed"], tick, c, _WORKER["kinematic"])
        f.ball_alpha = None
        out.append((c, f))
    return out


def rendered_ticks(scenario: Scenario, seed: int, ticks, cams, workers: int, rate: float,
                   kinematic: bool = False):
    """Yield [(camera, Frame), ...] per tick, in order; with workers > 1 in parallel processes
    (each renders a contiguous chunk, so the scenario physics only steps forward)."""
    ticks = list(ticks)
    if workers <= 1:
        renderer = R.Renderer()
        for t in ticks:
            yield [(c, render_tick(scenario, renderer, seed, t, c, kinematic)) for c in cams]
        return
    import multiprocessing as mp
    # spawn, not fork: a forked child can deadlock in OpenCV's thread pool of the parent
    ctx = mp.get_context("spawn")
    chunk = max(1, min(32, len(ticks) // (4 * workers) or 1))
    with ctx.Pool(workers, _worker_init, (scenario.name, seed, rate, kinematic)) as pool:
        yield from pool.imap(_worker_tick, [(t, cams) for t in ticks], chunksize=chunk)


# ----------------------------------------------------------------------------- files

def write_files(args) -> int:
    out = Path(args.out)
    (out / "images").mkdir(parents=True, exist_ok=True)
    cams = parse_cameras(args.cameras)
    scenario = Scenario(args.scenario or "random", args.seed, rate=sim.FILE_RATE)
    meta = {"format": sim.FORMAT, "seed": args.seed, "frames": args.frames, "start": args.start,
            "cameras": [CAMERA_NAMES[c] for c in cams], "scenario": scenario.name,
            "rate": sim.FILE_RATE, "yuv": "BT.601 full range as OpenCV COLOR_RGB2YUV / COLOR_YUV2RGB (U = 128 + 0.492 (B - Y), "
            "V = 128 + 0.877 (R - Y)); 4:2:2 chroma = rounded mean of each horizontal pixel pair",
            "png": "8-bit RGB after the YUYV 4:2:2 round trip",
            "conventions": "messages/image_t.lcm; pixel (i, j) covers [i, i+1) x [j, j+1)"}
    nv12 = args.pixel_format == "nv12"
    if nv12:
        meta["pixel_format"] = "nv12"
        meta["nv12"] = ("raw NV12 4:2:0 (images/*.nv12): the Y plane (height rows of width bytes), then the U V plane "
                        "(height/2 rows of width/2 U V pairs); each 2x2 block's chroma the rounded-up mean of the "
                        "4:2:2 chroma of its two rows")
        del meta["png"]
    (out / "meta.json").write_text(json.dumps(meta, indent=2) + "\n")
    bar = progress(args.frames * len(cams), args.quiet, "render")
    t0 = time.perf_counter()
    with open(out / "frames.jsonl", "w") as fj:
        ticks = range(args.start, args.start + args.frames)
        for index, frames in zip(ticks, rendered_ticks(scenario, args.seed, ticks, cams, args.workers,
                                                        sim.FILE_RATE)):
            for cam, f in frames:
                if nv12:
                    name = f"images/{index:06d}_{CAMERA_NAMES[cam]}.nv12"
                    (out / name).write_bytes(yuv.yuyv_to_nv12(f.yuyv).tobytes())
                else:
                    name = f"images/{index:06d}_{CAMERA_NAMES[cam]}.png"
                    cv2.imwrite(str(out / name), cv2.cvtColor(f.rgb, cv2.COLOR_RGB2BGR),
                                [cv2.IMWRITE_PNG_COMPRESSION, 1])
                rec = {"file": name, "frame_id": index, "utime": sim.file_utime(index)}
                if nv12:
                    rec["pixel_format"] = "nv12"
                rec.update(f.fields)
                rec["ground_truth"] = f.gt
                if f.robot_state is not None:      # the scenarios: the robot state of the capture time
                    rs = f.robot_state.to_dict()
                    rs["utime"] = sim.UTIME_BASE + rs["utime"]
                    rec["robot_state"] = rs
                    st = f.robot_state      # its odometry (x m, y m, rotation rad): the ball model's input
                    rec["odometry"] = [float(st.odometry_x), float(st.odometry_y), float(st.odometry_rotation)]
                rec["effects"] = f.effects
                fj.write(json.dumps(rec) + "\n")
                bar.update(1)
    bar.close()
    dt = time.perf_counter() - t0
    summary = {"out": str(out), "frames": args.frames, "images": args.frames * len(cams),
               "seconds": round(dt, 3)}
    if args.json:
        print(json.dumps(summary))
    else:
        print(f"wrote {summary['images']} images to {out} in {dt:.1f} s")
    return 0


# ----------------------------------------------------------------------------- live

CAPTURE_TO_PUBLISH_US = 12_000   # an image is published 12 ms after its capture (utime), after
                                 # the robot state measured next (every 10 ms)


class Stop:
    def __init__(self):
        self.flag = False
        signal.signal(signal.SIGTERM, self._set)
        signal.signal(signal.SIGINT, self._set)

    def _set(self, *_):
        self.flag = True


def make_messages(spl, frame, camera: int, frame_id: int, utime: int, scenario: str,
                  pose_in_image: bool = True, pixel_format: str = "yuyv"):
    """image_t and sim_ground_truth_t of a rendered frame; without pose_in_image the image's
    rotation and translation are zero (the receiver computes the pose from ROBOT_STATE);
    pixel_format "nv12": FORMAT_NV12 (row_stride = width) instead of YUYV."""
    img = spl.image_t()
    img.utime = utime
    img.frame_id = frame_id
    img.camera = camera
    f = frame.fields
    img.width, img.height = f["width"], f["height"]
    if pixel_format == "nv12":
        img.row_stride = f["width"]
        img.pixel_format = spl.image_t.FORMAT_NV12
        img.data = yuv.yuyv_to_nv12(frame.yuyv).tobytes()
    else:
        img.row_stride = 2 * f["width"]
        img.pixel_format = spl.image_t.FORMAT_YUYV
        img.data = frame.yuyv.tobytes()
    img.fx, img.fy, img.cx, img.cy = f["fx"], f["fy"], f["cx"], f["cy"]
    img.rotation = list(f["rotation"]) if pose_in_image else [0.0] * 9
    img.translation = list(f["translation"]) if pose_in_image else [0.0] * 3
    img.size = len(img.data)
    g = frame.gt
    gt = spl.sim_ground_truth_t()
    gt.utime = utime
    gt.frame_id = frame_id
    gt.camera = camera
    gt.ball_in_scene = bool(g["ball_in_scene"])
    gt.ball_visible = bool(g["ball_visible"])
    gt.center_x, gt.center_y = float(g["center"][0]), float(g["center"][1])
    gt.radius_px = float(g["radius"])
    gt.bbox = [float(v) for v in g["bbox"]]
    gt.visibility = float(g["visibility"])
    gt.visible_fraction = float(g.get("visible_fraction", g["visibility"]))
    gt.concealed = bool(g["concealed"])
    gt.ball_robot = [float(v) for v in g["ball_robot"]]
    gt.ball_velocity = [float(v) for v in g["ball_velocity"]]
    gt.robot_pose = [float(v) for v in g["robot_pose"]]
    gt.scenario = scenario
    return img, gt


def state_message(spl, st, utime: int, seq: int):
    """robot_state_t of a kinematics.RobotState."""
    m = spl.robot_state_t()
    m.utime, m.seq = int(utime), int(seq)
    m.joints = [float(v) for v in st.joints]
    m.torso_roll, m.torso_pitch = float(st.torso_roll), float(st.torso_pitch)
    m.gyro = [float(v) for v in st.gyro]
    m.accelerometer = [float(v) for v in st.accelerometer]
    m.support_foot = int(st.support_foot)
    m.odometry_x, m.odometry_y, m.odometry_rotation = (float(st.odometry_x), float(st.odometry_y),
                                                       float(st.odometry_rotation))
    return m


class Packet:
    """What is published for one tick: the robot states up to the frame's publication (utimes
    relative to the frame's capture), then the images (captured at rel 0, published at +delay)."""

    def __init__(self, frames, states, capture_us: int):
        self.frames = frames                                    # [(camera, Frame)]
        self.states = [(st.utime - capture_us, st) for st in states]


class Publisher(threading.Thread):
    """Publishes queued packets at their times (wall clock = utime)."""

    def __init__(self, lc, spl, args, scenario_name: str, cams):
        super().__init__(daemon=True)
        self.lc, self.spl, self.args, self.name_ = lc, spl, args, scenario_name
        self.queue = queue_mod.Queue(maxsize=3)
        self.stop = threading.Event()
        self.frame_ids = {c: 0 for c in cams}
        self.sent = self.states = 0
        self.seq = 0
        self.last_state_utime = -1
        self.error = None

    def _wait(self, utime: int):
        while not self.stop.is_set():
            d = utime / 1e6 - time.time()
            if d <= 0:
                return
            time.sleep(min(d, 0.05))

    def run(self):
        channels = {0: CH.CAMERA_TOP, 1: CH.CAMERA_BOTTOM}
        try:
            while not self.stop.is_set():
                item = self.queue.get()
                if item is None:
                    return
                capture, packet = item
                for rel, st in packet.states:
                    u = capture + rel
                    if u <= self.last_state_utime:
                        continue
                    self._wait(u)
                    if self.stop.is_set():
                        return
                    self.lc.publish(CH.ROBOT_STATE, state_message(self.spl, st, u, self.seq).encode())
                    self.last_state_utime = u
                    self.seq += 1
                    self.states += 1
                self._wait(capture + CAPTURE_TO_PUBLISH_US)
                if self.stop.is_set():
                    return
                for c, fr in packet.frames:
                    img, gt = make_messages(self.spl, fr, c, self.frame_ids[c], capture, self.name_,
                                            self.args.pose_in_image, self.args.pixel_format)
                    self.lc.publish(channels[c], img.encode())
                    self.lc.publish(CH.SIM_GROUND_TRUTH, gt.encode())
                    self.frame_ids[c] += 1
                    self.sent += 1
        except Exception as e:                 # pragma: no cover - reported by publish()
            self.error = e


def publish(args) -> int:
    import lcm
    from eeball.bus.lcmtypes import spl as load_spl
    spl = load_spl()
    url = args.url or CH.URL
    if url.startswith("udpm://") and "ttl=0" not in url:
        raise SystemExit("refusing to publish over udpm without ttl=0")
    if not hasattr(spl, "robot_state_t"):
        raise SystemExit("the installed LCM types have no robot_state_t: rebuild and reinstall them "
                         "(./scripts/setup.sh)")
    lc = lcm.LCM(url)
    cams = parse_cameras(args.cameras)
    scenario = Scenario(args.scenario or "lost_and_found", args.seed, rate=args.rate)
    renderer = R.Renderer()
    R.warm_up()
    stop = Stop()

    def packet(tick, frames):
        return Packet(frames, scenario.robot_states(tick, CAPTURE_TO_PUBLISH_US), scenario.frame_utime(tick))

    pool = []
    if args.pool:
        bar = progress(args.pool, args.quiet, "pre-render")
        for tick, frames in enumerate(rendered_ticks(scenario, args.seed, range(args.pool), cams, args.workers,
                                                     args.rate, kinematic=True)):
            for _, f in frames:          # keep only what is published (~0.77 MB per tick)
                f.rgb = None
                f.ball_alpha = None
            pool.append(packet(tick, frames))
            bar.update(1)
            if stop.flag:
                return 0
        bar.close()
    pub = Publisher(lc, spl, args, scenario.name, cams)
    pub.start()
    t_start = time.perf_counter()
    base = int(time.time() * 1e6) + 20_000          # utime of the scenario's start
    deadline = t_start + args.duration if args.duration else None
    tick = late = 0
    slip = 0
    try:
        while not stop.flag and pub.is_alive():
            if args.frames and tick >= args.frames:
                break
            if deadline and time.perf_counter() >= deadline:
                break
            pk = pool[tick % len(pool)] if pool else packet(
                tick, [(c, render_tick(scenario, renderer, args.seed, tick, c, kinematic=True)) for c in cams])
            capture = base + slip + scenario.frame_utime(tick)
            first = capture + (pk.states[0][0] if pk.states else 0)
            now = int(time.time() * 1e6)
            if first < now:          # rendering fell behind: the timeline moves on (between two
                late += 1            # packets, so no frame's states are torn apart)
                slip += now - first
                capture += now - first
            while not stop.flag and pub.is_alive():
                try:
                    pub.queue.put((capture, pk), timeout=0.1)
                    break
                except queue_mod.Full:
                    pass
            tick += 1
            if not args.quiet and tick % int(max(args.rate * 5, 1)) == 0:
                el = time.perf_counter() - t_start
                print(f"[simulate] {tick} ticks, {tick / el:.1f} Hz, scenario {scenario.name}",
                      file=sys.stderr, flush=True)
    except KeyboardInterrupt:
        pass
    if stop.flag:
        pub.stop.set()
    while pub.is_alive():
        try:
            pub.queue.put(None, timeout=0.1)
            break
        except queue_mod.Full:
            if stop.flag:
                pub.stop.set()
    pub.join()
    if pub.error is not None:
        raise pub.error
    el = time.perf_counter() - t_start
    summary = {"ticks": tick, "messages": pub.sent, "robot_states": pub.states, "seconds": round(el, 3),
               "rate_hz": round(tick / el, 2) if el > 0 else 0.0, "late_ticks": late,
               "scenario": scenario.name, "cameras": [CAMERA_NAMES[c] for c in cams], "url": url,
               "pool": args.pool, "pose_in_image": bool(args.pose_in_image)}
    if args.json:
        print(json.dumps(summary))
    else:
        print(f"published {tick} ticks ({pub.sent} images, {pub.states} robot states) in {el:.1f} s = "
              f"{summary['rate_hz']} Hz")
    return 0


# ----------------------------------------------------------------------------- bench

def bench(args) -> int:
    cv2.setNumThreads(1)
    R.warm_up()
    n = args.frames or 60
    renderer = R.Renderer()
    res = {"frames": n, "threads": 1, "seed": args.seed}
    for cam in (0, 1):
        for i in range(3):
            sim.render_frame_full(args.seed, 10_000 + i, cam, renderer=renderer)
        t0, c0 = time.perf_counter(), time.process_time()
        for i in range(n):
            sim.render_frame_full(args.seed, i, cam, renderer=renderer)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        name = CAMERA_NAMES[cam]
        w, h = R.default_intrinsics(cam).width, R.default_intrinsics(cam).height
        res[name] = {"width": w, "height": h, "fps_wall": round(n / wall, 2),
                     "fps_cpu": round(n / cpu, 2), "ms_per_frame_cpu": round(1000 * cpu / n, 2)}
    if args.json:
        print(json.dumps(res))
    else:
        for name in ("top", "bottom"):
            r = res[name]
            print(f"{name:6s} {r['width']}x{r['height']}: {r['fps_cpu']:.1f} frames/s per core "
                  f"(CPU time, {r['ms_per_frame_cpu']:.1f} ms/frame), {r['fps_wall']:.1f} frames/s wall")
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--publish", action="store_true", help="publish a live LCM stream")
    mode.add_argument("--bench", action="store_true", help="measure rendering frames/s (one core)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--frames", type=int, default=None, help="frames to write / publish / benchmark")
    ap.add_argument("--start", "--offset", dest="start", type=int, default=0,
                    help="index of the first frame written (for parallel dataset building)")
    ap.add_argument("--out", help="output folder for files")
    ap.add_argument("--cameras", default="top,bottom", help="comma list of top, bottom")
    ap.add_argument("--scenario", choices=SCENARIOS, default=None,
                    help="files: random (default); publish: lost_and_found (default)")
    ap.add_argument("--rate", type=float, default=30.0, help="publish rate (Hz)")
    ap.add_argument("--duration", type=float, default=None, help="stop publishing after SECONDS")
    ap.add_argument("--pool", type=int, default=0,
                    help="pre-render N ticks and replay them with fresh frame ids/utimes")
    ap.add_argument("--url", default=None, help=f"LCM URL (default {CH.URL})")
    ap.add_argument("--workers", type=int, default=1,
                    help="render files / the --pool in N processes (same output as 1)")
    ap.add_argument("--pose-in-image", action=argparse.BooleanOptionalAction, default=False,
                    help="publish: each image_t carries its camera pose (the old path, for logs and tests); "
                         "default: rotation and translation zero, the receiver computes the pose from ROBOT_STATE")
    ap.add_argument("--pixel-format", choices=("yuyv", "nv12"), default="yuyv",
                    help="the camera's layout: yuyv (NAO; files are PNGs) or nv12 (Booster K1; files are raw "
                         "NV12, published images FORMAT_NV12)")
    ap.add_argument("--json", action="store_true", help="print one JSON summary on stdout")
    ap.add_argument("--quiet", action="store_true", help="no progress output")
    args = ap.parse_args(argv)
    if args.bench:
        return bench(args)
    if args.publish:
        return publish(args)
    if not args.out or args.frames is None:
        ap.error("file mode needs --out DIR and --frames N (or use --publish / --bench)")
    return write_files(args)


if __name__ == "__main__":
    sys.exit(main())
