"""CDR bytes of the ROS 2 messages a robot sends the bridge (little-endian XCDR1, as ROS 2
Humble writes them), and a decoder for any of the schemas (mcap_ros2's, an implementation
independent of the bridge's C++ reader)."""
from __future__ import annotations

import struct
from functools import lru_cache

from eeball.ros2 import schemas

HEADER = b"\x00\x01\x00\x00"   # CDR_LE, no options


class Writer:
    """Appends CDR fields; alignment is counted from the byte after the encapsulation header."""

    def __init__(self):
        self.parts = [HEADER]
        self.pos = 0

    def _align(self, n: int):
        pad = (-self.pos) % n
        if pad:
            self.parts.append(b"\x00" * pad)
            self.pos += pad

    def prim(self, fmt: str, *values):
        size = struct.calcsize("<" + fmt[0])
        self._align(size)
        b = struct.pack("<" + fmt, *values)
        self.parts.append(b)
        self.pos += len(b)

    def string(self, s: str):
        b = s.encode() + b"\x00"
        self.prim("I", len(b))
        self.parts.append(b)
        self.pos += len(b)

    def octets(self, data):
        n = len(data)
        self.prim("I", n)
        self.parts.append(data)
        self.pos += n

    def header(self, stamp_ns: int, frame_id: str):
        self.prim("iI", *split_stamp(stamp_ns))
        self.string(frame_id)

    def bytes(self) -> bytes:
        return b"".join(self.parts)


def split_stamp(stamp_ns: int) -> tuple[int, int]:
    return stamp_ns // 1_000_000_000, stamp_ns % 1_000_000_000


def image(stamp_ns: int, frame_id: str, width: int, height: int, encoding: str, step: int, data) -> bytes:
    """sensor_msgs/msg/Image (data: bytes or a contiguous buffer, not copied until joined)"""
    w = Writer()
    w.header(stamp_ns, frame_id)
    w.prim("II", height, width)
    w.string(encoding)
    w.prim("B", 0)
    w.prim("I", step)
    w.octets(memoryview(data).cast("B"))
    return w.bytes()


def camera_info(stamp_ns: int, frame_id: str, width: int, height: int, fx: float, fy: float, cx: float, cy: float,
                distortion_model: str = "plumb_bob", d=(0.0, 0.0, 0.0, 0.0, 0.0)) -> bytes:
    """sensor_msgs/msg/CameraInfo of a pinhole camera"""
    w = Writer()
    w.header(stamp_ns, frame_id)
    w.prim("II", height, width)
    w.string(distortion_model)
    w.prim("I", len(d))
    for v in d:
        w.prim("d", v)
    for v in (fx, 0, cx, 0, fy, cy, 0, 0, 1):                     # k
        w.prim("d", v)
    for v in (1, 0, 0, 0, 1, 0, 0, 0, 1):                         # r
        w.prim("d", v)
    for v in (fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0):            # p
        w.prim("d", v)
    w.prim("II", 0, 0)                                            # binning
    w.prim("IIII", 0, 0, 0, 0)                                    # roi
    w.prim("B", 0)
    return w.bytes()


def tf_message(transforms) -> bytes:
    """tf2_msgs/msg/TFMessage; transforms: (stamp_ns, parent, child, (tx, ty, tz), (qx, qy, qz, qw))"""
    w = Writer()
    w.prim("I", len(transforms))
    for stamp_ns, parent, child, t, q in transforms:
        w.header(stamp_ns, parent)
        w.string(child)
        for v in (*t, *q):
            w.prim("d", float(v))
    return w.bytes()


@lru_cache(maxsize=None)
def decoder(type_name: str):
    """A function bytes -> message object (attributes as the .msg names them) for a type such as
    eeball_msgs/msg/BallPercept, from its schema text (mcap_ros2's CDR reader)."""
    from mcap.records import Schema
    from mcap_ros2.decoder import DecoderFactory

    schema = Schema(id=1, name=type_name, encoding="ros2msg", data=schemas.schema_text(type_name).encode())
    return DecoderFactory().decoder_for("cdr", schema)
