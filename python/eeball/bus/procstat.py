"""Resident memory, open files and CPU time of a process, and the machine's CPU model, from /proc."""
from __future__ import annotations

import os


def rss_kb(pid: int) -> int:
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return -1


def open_fds(pid: int) -> int:
    return len(os.listdir(f"/proc/{pid}/fd"))


def cpu_seconds(pid: int) -> float:
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    ticks = os.sysconf("SC_CLK_TCK")
    return (int(fields[11]) + int(fields[12])) / ticks  # utime + stime


def udp_drops() -> int:
    """Datagrams the kernel dropped on this network namespace's UDP sockets (full receive buffers)."""
    total = 0
    for path in ("/proc/net/udp", "/proc/net/udp6"):
        try:
            with open(path) as f:
                next(f)
                for line in f:
                    total += int(line.split()[-1])
        except FileNotFoundError:
            pass
    return total


def cpu_model(default: str = "unknown") -> str:
    """The CPU's model name (/proc/cpuinfo), named beside every figure; default when unreadable."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return default
