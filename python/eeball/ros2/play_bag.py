"""Plays a ROS 2 bag (MCAP) into the stack, as ``ros2 bag play`` does: the image, camera-info and
tf topics are republished over DDS (the Fast DDS peer ros2_cdr_pipe), with the bytes as recorded,
so that the bridge (ros2_bridge) stays the one place that decodes them.

    eeball-play-bag BAG [--topics /a,/b] [--rate 1.0 | --as-fast-as-possible] [--url LCM_URL]

--as-fast-as-possible sends the next image once perception has taken the previous one (its
PERCEPTION_TIMING record on --url), or after --ack-timeout-ms. Without --topics every channel of
type sensor_msgs/msg/Image, sensor_msgs/msg/CameraInfo or tf2_msgs/msg/TFMessage is played.
Run it where the bridge runs (DDS on loopback: ./scripts/demo.sh's network namespace, or
test/integration/in_netns.sh).
"""
from __future__ import annotations

import argparse
import json
import sys
import threading
import time
from pathlib import Path

from eeball.bus import channels as CH
from eeball.ros2 import schemas
from eeball.ros2.pipe import CdrPipe, Topic

PLAYED_TYPES = (schemas.IMAGE, schemas.CAMERA_INFO, schemas.TF_MESSAGE)


def qos_of(topic: str, metadata: dict) -> str:
    if metadata.get("eeball_qos") in ("sensor", "reliable", "latched"):
        return metadata["eeball_qos"]
    if topic == "/tf_static":
        return "latched"                 # as tf2's static broadcaster
    if topic == "/tf":
        return "reliable"
    return "sensor"


class AckWaiter:
    """Counts PERCEPTION_TIMING records on an LCM URL (perception took a frame)."""

    def __init__(self, url: str, channel: str):
        import lcm
        self.lc = lcm.LCM(url)
        self.count = 0
        self.cond = threading.Condition()
        self.lc.subscribe(channel, self._on)
        self.stop = False
        self.thread = threading.Thread(target=self._pump, daemon=True)
        self.thread.start()

    def _on(self, channel, data):
        with self.cond:
            self.count += 1
            self.cond.notify_all()

    def _pump(self):
        while not self.stop:
            self.lc.handle_timeout(50)

    def wait_beyond(self, n: int, timeout: float) -> bool:
        with self.cond:
            return self.cond.wait_for(lambda: self.count > n, timeout)


def play(bag: Path, topics: list[str] | None = None, rate: float = 1.0, fast: bool = False,
         url: str = CH.IMAGE_URL, ack_channel: str = CH.PERCEPTION_TIMING,
         ack_timeout_ms: int = 1000, log_path: Path | None = None, wait_match_ms: int = 5000) -> dict:
    from mcap.reader import make_reader

    with open(bag, "rb") as fh:
        summary = make_reader(fh).get_summary()
    if summary is None:
        raise SystemExit(f"eeball-play-bag: {bag} has no summary section (not a finished MCAP file)")
    chosen, index_of = [], {}
    for ch in summary.channels.values():
        schema = summary.schemas.get(ch.schema_id)
        type_name = schema.name if schema else ""
        if (topics and ch.topic in topics) or (not topics and type_name in PLAYED_TYPES):
            if ch.message_encoding != "cdr":
                raise SystemExit(f"eeball-play-bag: {ch.topic} is {ch.message_encoding}, not cdr")
            index_of[ch.id] = len(chosen)
            chosen.append(Topic(ch.topic, type_name, qos_of(ch.topic, dict(ch.metadata))))
    if not chosen:
        raise SystemExit(f"eeball-play-bag: no image, camera info or tf topic in {bag}")
    acks = AckWaiter(url, ack_channel) if fast else None
    pipe = CdrPipe(publish=chosen, wait_match_ms=wait_match_ms, log_path=log_path)
    sent = {t.ros_name: 0 for t in chosen}
    unacked = 0
    t_wall0 = t_log0 = None
    with open(bag, "rb") as fh:
        for _, channel, message in make_reader(fh).iter_messages(log_time_order=True):
            i = index_of.get(channel.id)
            if i is None:
                continue
            topic = chosen[i]
            if not fast:
                if t_wall0 is None:
                    t_wall0, t_log0 = time.monotonic(), message.log_time
                delay = (message.log_time - t_log0) / 1e9 / rate - (time.monotonic() - t_wall0)
                if delay > 0:
                    time.sleep(delay)
            if fast and topic.type_name == schemas.IMAGE:
                seen = acks.count
                pipe.publish(i, message.data)
                if not acks.wait_beyond(seen, ack_timeout_ms / 1000):
                    unacked += 1
            else:
                pipe.publish(i, message.data)
            sent[topic.ros_name] += 1
    rc = pipe.close()
    if acks:
        acks.stop = True
    return {"bag": str(bag), "sent": sent, "unacknowledged_images": unacked, "peer_exit": rc}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bag", type=Path)
    ap.add_argument("--topics", help="comma list of topics to play (default: images, camera infos, tf)")
    speed = ap.add_mutually_exclusive_group()
    speed.add_argument("--rate", type=float, default=1.0, help="times the recorded rate (default 1)")
    speed.add_argument("--as-fast-as-possible", action="store_true")
    ap.add_argument("--url", default=CH.IMAGE_URL)
    ap.add_argument("--ack-channel", default=CH.PERCEPTION_TIMING)
    ap.add_argument("--ack-timeout-ms", type=int, default=1000)
    ap.add_argument("--log", type=Path, help="the Fast DDS peer's log")
    args = ap.parse_args(argv)
    if args.rate <= 0:
        ap.error("--rate must be > 0")
    res = play(args.bag, args.topics.split(",") if args.topics else None, args.rate, args.as_fast_as_possible,
               args.url, args.ack_channel, args.ack_timeout_ms, args.log)
    print(json.dumps(res))
    return 0 if res["peer_exit"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
