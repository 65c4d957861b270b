"""The Fast DDS peer (build/bin/ros2_cdr_pipe) from Python: publish serialized ROS 2 messages on
topics, receive the samples of others. DDS stays on loopback (dds_loopback_env, LOOPBACK)."""
from __future__ import annotations

import os
import struct
import subprocess
import threading
from dataclasses import dataclass
from pathlib import Path

from eeball import paths
from eeball.bus.process import binary
from eeball.ros2 import schemas

LOOPBACK = "127.0.0.1"


def dds_loopback_env(env: dict | None = None) -> dict:
    """The environment for Cyclone DDS processes (the bridge) that keeps DDS on loopback, with
    multicast there for discovery (test/integration/in_netns.sh routes 224.0.0.0/4 to lo)."""
    env = dict(os.environ if env is None else env)
    env["CYCLONEDDS_URI"] = (
        "<CycloneDDS><Domain><General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/>"
        "</Interfaces></General><Internal><SocketReceiveBufferSize min=\"8MB\"/></Internal></Domain></CycloneDDS>")
    return env


@dataclass(frozen=True)
class Topic:
    ros_name: str          # /camera/top/image_raw
    type_name: str         # sensor_msgs/msg/Image
    qos: str = "sensor"    # sensor | reliable | latched

    def spec(self) -> str:
        return f"{self.ros_name}={schemas.dds_type_name(self.type_name)}@{self.qos}"


class CdrPipe:
    """ros2_cdr_pipe with the given topics; publish(i, bytes) sends on publish[i]; samples of
    subscribe[j] go to on_sample(j, bytes) on a reader thread."""

    def __init__(self, publish=(), subscribe=(), on_sample=None, *, wait_match_ms: int = 0,
                 log_path: Path | None = None, domain: int | None = None, linger_ms: int = 500,
                 settle_ms: int | None = None):
        self.publish_topics, self.subscribe_topics = list(publish), list(subscribe)
        args = [str(binary("ros2_cdr_pipe")), "--interface", LOOPBACK, "--linger-ms", str(linger_ms)]
        for t in self.publish_topics:
            args += ["--publish", t.spec()]
        for t in self.subscribe_topics:
            args += ["--subscribe", t.spec()]
        if wait_match_ms:
            # the bridge (Cyclone) learns of our writers up to a heartbeat period (1-3 s) after we
            # matched its readers: what is written before that is lost
            args += ["--wait-match-ms", str(wait_match_ms), "--settle-ms",
                     str(3000 if settle_ms is None else settle_ms)]
        if domain is not None:
            args += ["--domain", str(domain)]
        self.log = open(log_path, "ab") if log_path else None
        self.proc = subprocess.Popen(args, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=self.log if self.log else None, cwd=paths.root(), bufsize=0)
        self.on_sample = on_sample
        self.received = 0
        self.ready = threading.Event()
        self._lock = threading.Lock()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        # records written before the peer is ready would arrive as one burst (and overrun the
        # writers' keep-last history): wait for its ready record
        if not self.ready.wait(wait_match_ms / 1000 + 20):
            self.close(1)
            raise RuntimeError("ros2_cdr_pipe did not get ready" + (f" (see {log_path})" if log_path else ""))

    def _read(self):
        out = self.proc.stdout
        while True:
            head = out.read(5)
            if len(head) < 5:
                return
            index, n = head[0], struct.unpack("<I", head[1:])[0]
            if index == 255 and n == 0:
                self.ready.set()
                continue
            data = out.read(n)
            if len(data) < n:
                return
            self.received += 1
            if self.on_sample:
                self.on_sample(index, data)

    def publish(self, index: int, data: bytes):
        with self._lock:
            self.proc.stdin.write(struct.pack("<BI", index, len(data)))
            self.proc.stdin.write(data)

    def close(self, timeout: float = 10.0) -> int:
        """Ends the input (the peer lingers, then exits) and waits for it."""
        try:
            self.proc.stdin.close()
        except BrokenPipeError:
            pass
        try:
            rc = self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.proc.terminate()
            rc = self.proc.wait()
        self._reader.join(2)
        if self.log:
            self.log.close()
        return rc

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
