"""ROS 2 bags (MCAP, as rosbag2 writes them: a channel per topic, CDR messages, ros2msg schemas)
of simulator frames, with the balls as COCO-style labels by image stamp beside them.

    eeball-write-bag --frames DIR --out BAG.mcap [--encoding yuv422_yuy2] [--labels LABELS.json]

DIR is what ``eeball-simulate --out`` writes (frames.jsonl and the images, each with its pose and
ground truth). The bag holds /tf_static once, then per frame /tf, the camera info and the image
(topics of config/ros2/generic.toml); the labels file lists every image (its topic and stamp) and
an annotation per visible ball: bbox (the whole ball's circle), visible_fraction, ball_robot.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from eeball.ros2 import schemas
from eeball.ros2 import sim_robot as robot


def read_frames(folder: Path) -> list[dict]:
    lines = (folder / "frames.jsonl").read_text().splitlines()
    frames = [json.loads(line) for line in lines if line.strip()]
    return sorted(frames, key=lambda f: (f["utime"], f.get("camera", 0)))


def coco_labels(frames, topic_of) -> dict:
    images, annotations = [], []
    for i, f in enumerate(frames, start=1):
        stamp_ns = int(f["utime"]) * 1000
        sec, nanosec = divmod(stamp_ns, 1_000_000_000)
        images.append({"id": i, "file_name": f.get("file", ""), "width": f["width"], "height": f["height"],
                       "topic": topic_of(f.get("camera", 0)), "stamp": {"sec": sec, "nanosec": nanosec}})
        g = f.get("ground_truth") or {}
        if g.get("ball_visible"):
            (cx, cy), r = g["center"], float(g["radius"])
            annotations.append({"id": len(annotations) + 1, "image_id": i, "category_id": 1,
                                "bbox": [cx - r, cy - r, 2 * r, 2 * r], "area": 3.14159265 * r * r, "iscrowd": 0,
                                "visible_fraction": float(g.get("visible_fraction", g.get("visibility", 1.0))),
                                "ball_robot": g.get("ball_robot")})
    return {"info": {"description": "ball labels by image stamp (eeball-write-bag)"},
            "categories": [{"id": 1, "name": "ball"}], "images": images, "annotations": annotations}


def write_bag(frames_dir: Path, out: Path, encoding: str = "yuv422_yuy2", labels: Path | None = None) -> dict:
    import cv2
    from mcap.writer import Writer

    frames = read_frames(frames_dir)
    cameras = sorted({f.get("camera", 0) for f in frames})
    topics = robot.topics(cameras)
    out.parent.mkdir(parents=True, exist_ok=True)
    counts = {t.ros_name: 0 for t in topics}
    with open(out, "wb") as fh:
        w = Writer(fh)
        w.start(profile="ros2", library="eeball-write-bag")
        schema_ids, channel = {}, {}
        for t in topics:
            if t.type_name not in schema_ids:
                schema_ids[t.type_name] = w.register_schema(name=t.type_name, encoding="ros2msg",
                                                            data=schemas.schema_text(t.type_name).encode())
            # rosbag2 keeps the writer's QoS as channel metadata; the player uses it
            channel[t.ros_name] = w.register_channel(topic=t.ros_name, message_encoding="cdr",
                                                     schema_id=schema_ids[t.type_name],
                                                     metadata={"eeball_qos": t.qos})

        def add(topic, stamp_ns, data):
            w.add_message(channel[topic], log_time=stamp_ns, publish_time=stamp_ns, data=data)
            counts[topic] += 1

        first = int(frames[0]["utime"]) * 1000 if frames else 0
        add("/tf_static", first, robot.static_transforms(cameras))
        for f in frames:
            c = f.get("camera", 0)
            bgr = cv2.imread(str(frames_dir / f["file"]), cv2.IMREAD_COLOR)
            if bgr is None:
                raise SystemExit(f"eeball-write-bag: cannot read {frames_dir / f['file']}")
            stamp = int(f["utime"]) * 1000
            tf, info, img = robot.frame_messages(c, stamp, f["width"], f["height"], (f["fx"], f["fy"], f["cx"], f["cy"]),
                                                 f["rotation"], f["translation"], encoding, bgr=bgr)
            name = robot.CAMERA_NAMES[c]
            add("/tf", stamp, tf)
            add(f"/camera/{name}/camera_info", stamp, info)
            add(f"/camera/{name}/image_raw", stamp, img)
        w.finish()
    if labels:
        labels.write_text(json.dumps(coco_labels(frames, lambda c: f"/camera/{robot.CAMERA_NAMES[c]}/image_raw"),
                                     indent=1))
    return counts


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=Path, required=True, help="a folder of eeball-simulate --out")
    ap.add_argument("--out", type=Path, required=True, help="the bag (.mcap)")
    ap.add_argument("--encoding", default="yuv422_yuy2", choices=robot.ENCODINGS)
    ap.add_argument("--labels", type=Path, help="write the COCO-style labels here")
    args = ap.parse_args(argv)
    counts = write_bag(args.frames, args.out, args.encoding, args.labels)
    print(json.dumps({"bag": str(args.out), "messages": counts}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
