"""The simulator as a ROS 2 robot: its frames as sensor_msgs/Image + CameraInfo, the camera poses
as /tf (base_footprint -> <camera>_camera, REP 103 body axes) and /tf_static (<camera>_camera ->
<camera>_camera_optical_frame, the optical axes), the topics of config/ros2/generic.toml.

    eeball-ros2-sim-robot --sim-url URL [--url URL] [--encoding yuv422_yuy2]

takes a live simulator stream (eeball-simulate --publish --pose-in-image on its own LCM URL),
publishes the images, camera infos and transforms over DDS through the Fast DDS peer
(ros2_cdr_pipe), and forwards the simulator's SIM_GROUND_TRUTH and ROBOT_STATE to the stack's
LCM URL (the ground truth for the demo's counts, the robot state for localization's odometry).
"""
from __future__ import annotations

import argparse
import math
import signal
import sys
import threading
import time

import numpy as np

from eeball.bus import channels as CH
from eeball.ros2 import cdr, schemas
from eeball.ros2.pipe import CdrPipe, Topic

CAMERA_NAMES = {0: "top", 1: "bottom"}
GROUND_FRAME = "base_footprint"
ENCODINGS = ("yuv422_yuy2", "yuyv", "nv12", "rgb8", "bgr8", "mono8")
# columns: the optical frame's axes (x right, y down, z forward) in the camera's body frame
# (x forward, y left, z up), REP 103
OPTICAL_AXES = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


def topics(cameras=(0, 1)) -> list[Topic]:
    """Per camera its image and camera info topic, then /tf and /tf_static (config/ros2/generic.toml)."""
    out = []
    for c in cameras:
        name = CAMERA_NAMES[c]
        out += [Topic(f"/camera/{name}/image_raw", schemas.IMAGE, "sensor"),
                Topic(f"/camera/{name}/camera_info", schemas.CAMERA_INFO, "sensor")]
    return out + [Topic("/tf", schemas.TF_MESSAGE, "reliable"), Topic("/tf_static", schemas.TF_MESSAGE, "latched")]


def camera_frame(camera: int) -> str:
    return f"{CAMERA_NAMES[camera]}_camera"


def optical_frame(camera: int) -> str:
    return f"{CAMERA_NAMES[camera]}_camera_optical_frame"


def quaternion(r: np.ndarray) -> tuple[float, float, float, float]:
    """x, y, z, w of a rotation matrix (the largest of the four computed from the diagonal)."""
    r = np.asarray(r, dtype=float).reshape(3, 3)
    t = np.trace(r)
    if t > 0:
        s = 2.0 * math.sqrt(1.0 + t)
        w, x, y, z = 0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        w, x, y, z = (r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s
    elif r[1, 1] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        w, x, y, z = (r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s
    else:
        s = 2.0 * math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        w, x, y, z = (r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s
    n = math.sqrt(w * w + x * x + y * y + z * z)
    return x / n, y / n, z / n, w / n


def static_transforms(cameras=(0, 1)) -> bytes:
    """/tf_static: each camera's optical frame below its body frame"""
    q = quaternion(OPTICAL_AXES)
    return cdr.tf_message([(0, camera_frame(c), optical_frame(c), (0.0, 0.0, 0.0), q) for c in cameras])


def camera_transform(camera: int, stamp_ns: int, rotation, translation) -> bytes:
    """/tf: the camera's body frame in the ground frame (image_t's pose: camera to robot)"""
    return cdr.tf_message([(stamp_ns, GROUND_FRAME, camera_frame(camera), tuple(translation),
                            quaternion(np.asarray(rotation).reshape(3, 3)))])


def pixels(yuyv: np.ndarray | None, bgr: np.ndarray | None, encoding: str) -> tuple[np.ndarray, int]:
    """The image in a ROS encoding from packed YUYV (h x 2w) or BGR, and its step."""
    import cv2
    if encoding in ("yuv422_yuy2", "yuyv"):
        if yuyv is None:
            from eeball.sim.yuv import rgb_to_yuyv
            yuyv = rgb_to_yuyv(cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB))
        yuyv = np.ascontiguousarray(yuyv).reshape(yuyv.shape[0], -1)
        return yuyv, yuyv.shape[1]
    if bgr is None:
        h, w2 = yuyv.shape[0], yuyv.reshape(yuyv.shape[0], -1).shape[1]
        bgr = cv2.cvtColor(yuyv.reshape(h, w2 // 2, 2), cv2.COLOR_YUV2BGR_YUYV)
    h, w = bgr.shape[:2]
    if encoding == "bgr8":
        return np.ascontiguousarray(bgr), 3 * w
    if encoding == "rgb8":
        return np.ascontiguousarray(bgr[:, :, ::-1]), 3 * w
    if encoding == "mono8":
        return cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY), w
    if encoding == "nv12":
        i420 = cv2.cvtColor(bgr, cv2.COLOR_BGR2YUV_I420)          # Y plane, U plane, V plane
        y = i420[:h]
        u = i420[h:h + h // 4].reshape(h // 2, w // 2)
        v = i420[h + h // 4:].reshape(h // 2, w // 2)
        uv = np.empty((h // 2, w), np.uint8)
        uv[:, 0::2], uv[:, 1::2] = u, v
        return np.concatenate([y, uv]), w
    raise ValueError(f"unknown encoding {encoding}")


def frame_messages(camera: int, stamp_ns: int, width: int, height: int, intrinsics, rotation, translation,
                   encoding: str, yuyv=None, bgr=None) -> tuple[bytes, bytes, bytes]:
    """The /tf, camera info and image samples of one frame, in the order a robot sends them."""
    data, step = pixels(yuyv, bgr, encoding)
    fx, fy, cx, cy = intrinsics
    frame = optical_frame(camera)
    return (camera_transform(camera, stamp_ns, rotation, translation),
            cdr.camera_info(stamp_ns, frame, width, height, fx, fy, cx, cy),
            cdr.image(stamp_ns, frame, width, height, encoding, step, data))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim-url", required=True, help="the simulator's LCM URL (images with their pose)")
    ap.add_argument("--url", default=CH.IMAGE_URL,
                    help="the stack's LCM URL (ground truth and robot state are forwarded there)")
    ap.add_argument("--encoding", default="yuv422_yuy2", choices=ENCODINGS)
    ap.add_argument("--log", help="the Fast DDS peer's log file")
    args = ap.parse_args(argv)
    import lcm
    from eeball.bus.lcmtypes import spl

    if "ttl=0" not in args.sim_url or "ttl=0" not in args.url:
        raise SystemExit("eeball-ros2-sim-robot: both LCM URLs need ttl=0")
    sim, out = lcm.LCM(args.sim_url), lcm.LCM(args.url)
    ts = topics()
    pipe = CdrPipe(publish=ts, wait_match_ms=3000, log_path=args.log)
    pipe.publish(len(ts) - 1, static_transforms())
    image_t = spl().image_t
    stats = {"images": 0, "forwarded": 0}

    def on_image(channel, data):
        m = image_t.decode(data)
        yuyv = np.frombuffer(m.data, np.uint8).reshape(m.height, m.row_stride)[:, :2 * m.width]
        tf, info, img = frame_messages(m.camera, m.utime * 1000, m.width, m.height, (m.fx, m.fy, m.cx, m.cy),
                                       m.rotation, m.translation, args.encoding, yuyv=yuyv)
        base = 2 * m.camera
        pipe.publish(len(ts) - 2, tf)
        pipe.publish(base + 1, info)
        pipe.publish(base, img)
        stats["images"] += 1

    def forward(channel, data):
        out.publish(channel, data)
        stats["forwarded"] += 1

    sim.subscribe(CH.CAMERA_TOP, on_image)
    sim.subscribe(CH.CAMERA_BOTTOM, on_image)
    sim.subscribe(CH.SIM_GROUND_TRUTH, forward)
    sim.subscribe(CH.ROBOT_STATE, forward)
    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    try:
        while not stop.is_set():
            sim.handle_timeout(100)
    except KeyboardInterrupt:
        pass
    finally:
        rc = pipe.close()
    print(f"eeball-ros2-sim-robot: {stats['images']} images published over DDS, "
          f"{stats['forwarded']} LCM messages forwarded", file=sys.stderr)
    return 0 if rc == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
