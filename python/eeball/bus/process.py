"""Starting and stopping the project's processes from scripts and tests."""
from __future__ import annotations

import signal
import subprocess
import time
from pathlib import Path

from eeball import paths


binary = paths.binary  # the built program of that name (NotBuilt, a RuntimeError, when it is not)


class Process:
    """A child process that is always stopped (SIGTERM, then SIGKILL) on exit."""

    def __init__(self, args, *, log_path=None, cwd=None):
        self.args = [str(a) for a in args]
        cwd = paths.root() if cwd is None else cwd
        self.log = open(log_path, "wb") if log_path else subprocess.DEVNULL
        self.proc = subprocess.Popen(self.args, cwd=cwd, stdout=self.log, stderr=subprocess.STDOUT)

    def alive(self) -> bool:
        return self.proc.poll() is None

    def stop(self, timeout: float = 3.0) -> int:
        if self.alive():
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        if self.log is not subprocess.DEVNULL:
            self.log.close()
        return self.proc.returncode

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()


def wait_for(predicate, timeout: float, interval: float = 0.01) -> bool:
    """A bounded wait for an event: True as soon as predicate() holds. timeout is a deadline after
    which a test fails (the event did not come), never a measured time."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(interval)
    return predicate()
