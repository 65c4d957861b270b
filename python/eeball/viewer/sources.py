"""Where the viewer's messages come from: a live LCM bus or an lcm-logger file. Both yield
(channel, data, receive utime)."""
from __future__ import annotations

import collections
import time
from collections.abc import Iterator

import lcm

from eeball.bus import channels as CH

DEFAULT_URL = CH.IMAGE_URL


class Stop:
    """Set by SIGINT / SIGTERM (cli installs the handlers) or by a caller."""

    def __init__(self):
        self.flag = False

    def set(self, *_):
        self.flag = True


def live(url: str, channels, stop: Stop, duration: float | None = None) -> Iterator[tuple[str, bytes, int]]:
    """Messages of the given channels as they arrive, until stop is set or duration seconds
    passed. Subscribes at once: nothing published after this call returns is missed."""
    lc = lcm.LCM(url)
    queue = collections.deque()

    def on_message(channel, data):
        queue.append((channel, data, int(time.time() * 1e6)))

    subs = [lc.subscribe(c, on_message) for c in channels]

    def messages():
        end = None if not duration else time.monotonic() + duration
        errors = 0
        try:
            while not stop.flag and (end is None or time.monotonic() < end):
                try:
                    lc.handle_timeout(50)
                    errors = 0
                except OSError:
                    # a signal interrupts the wait (EINTR; the handler that sets stop runs right
                    # after); a broken socket fails every time
                    errors += 1
                    if errors > 20:
                        raise
                while queue:
                    yield queue.popleft()
        finally:
            for s in subs:
                lc.unsubscribe(s)
    return messages()


def log_file(path: str, channels, stop: Stop, realtime: float = 0.0) -> Iterator[tuple[str, bytes, int]]:
    """Events of an lcm-logger file in order; with realtime > 0 paced at that multiple of the
    recorded speed (for --serve / the native viewer), else as fast as they can be logged."""
    wanted = set(channels)
    log = lcm.EventLog(str(path), "r")
    t0_log = t0_wall = None
    try:
        for ev in log:
            if stop.flag:
                break
            if ev.channel not in wanted:
                continue
            if realtime > 0:
                if t0_log is None:
                    t0_log, t0_wall = ev.timestamp, time.monotonic()
                delay = (ev.timestamp - t0_log) * 1e-6 / realtime - (time.monotonic() - t0_wall)
                if delay > 0:
                    time.sleep(delay)
            yield ev.channel, ev.data, int(ev.timestamp)
    finally:
        log.close()
