"""An LCM client for tests: publish, and collect decoded messages per channel
on a background thread."""
from __future__ import annotations

import threading
from collections import defaultdict

import lcm

TEST_URL = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608"


class Client:
    def __init__(self, url: str = TEST_URL):
        self.lc = lcm.LCM(url)
        self.received = defaultdict(list)
        self._types = {}
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def subscribe(self, channel: str, msg_type):
        self._types[channel] = msg_type
        self.lc.subscribe(channel, self._on_message)

    def _on_message(self, channel, data):
        msg = self._types[channel].decode(data)
        with self._lock:
            self.received[channel].append(msg)

    def messages(self, channel: str):
        with self._lock:
            return list(self.received[channel])

    def publish(self, channel: str, msg_or_bytes):
        data = msg_or_bytes if isinstance(msg_or_bytes, (bytes, bytearray)) else msg_or_bytes.encode()
        self.lc.publish(channel, bytes(data))

    def _run(self):
        while not self._stop.is_set():
            self.lc.handle_timeout(20)

    def close(self):
        self._stop.set()
        self._thread.join()
