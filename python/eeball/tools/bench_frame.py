"""Frame benchmark: what one camera frame costs in the perception process.

Renders simulator scenes (top and bottom image each; cached under
``data/bench_frames/<seed>-<frames>``), runs ``frame_bench`` (C++, the real module graph in one
process: every frame encoded as an image_t message and fed as raw bytes through the
ModuleManager, as the perception process does) for every CNN level it supports, and reports per
camera the median and p99 of the whole frame and the median of each module, next to the
reference: one OpenCV ``cvtColor(COLOR_YUV2RGB_YUYV)`` of a 640x480 frame, timed in the same
process. See docs/frame-cost.md.

  eeball-bench-frame [--frames N] [--seed S] [--json] [--levels avx2,sse42[,scalar]]
                     [--cache cold|warm] [--format yuyv|nv12]

--format nv12: the same frames as NV12 4:2:0 images (the Booster K1's camera layout), read by the
graph in place as it reads YUYV; the reference stays the YUYV conversion.

--cache: the frame's bytes before each run, outside the timing (and the reference's input alike):
cold (default) flushed from every cache, as a camera's DMA buffer leaves them; warm read once, as
LCM's copy of a just-received message leaves them.

Each level runs with the patch kernel set it would have on its machine (JSON
``levels.<level>.patch_kernels``): sse42 with the NAO's SSSE3 set, scalar with the scalar set,
avx2 with the best this machine runs.
"""
from __future__ import annotations

import argparse
import json
import shlex
import subprocess
import sys
from pathlib import Path

import platform

from eeball import paths
from eeball.bus.procstat import cpu_model


def find_exe(explicit: str | None) -> Path:
    if explicit:
        return Path(explicit)
    try:
        return paths.binary("frame_bench")
    except paths.NotBuilt as e:
        sys.exit(f"{e}; or pass --bench-exe")


def render(seed: int, frames: int) -> Path:
    """The simulator's frames (both cameras), rendered once and cached."""
    out = paths.root() / "data" / "bench_frames" / f"{seed}-{frames}"
    if (out / "frames.jsonl").is_file():
        return out
    tmp = out.with_name(out.name + ".tmp")
    exe = Path(sys.executable).with_name("eeball-simulate")
    cmd = [str(exe) if exe.exists() else "eeball-simulate", "--seed", str(seed), "--frames", str(frames),
           "--out", str(tmp), "--quiet"]
    subprocess.run(cmd, check=True, stdout=sys.stderr)  # stdout holds only this tool's table or JSON
    tmp.rename(out)
    return out


def table(res: dict) -> str:
    ref = res["reference_us_median"]
    lines = [f"CPU: {res['cpu']}",
             f"command: {res['command']}",
             f"seed {res['seed']}, {res['frames']} scenes ({res['frames_top']} top 640x480, "
             f"{res['frames_bottom']} bottom 320x240 frames)",
             f"reference: cvtColor(YUYV->RGB) 640x480, median {ref:.1f} us; frame bytes {res.get('cache', 'cold')} "
             "before each run", ""]
    order = None
    for cams in res["levels"].values():
        order = order or cams["top"]["module_order"]
    hdr = f"{'level':<26}{'camera':<8}{'median':>9}{'x ref':>7}{'p99':>9} | " + " ".join(f"{m[:14]:>14}" for m in order)
    lines += [hdr, "-" * len(hdr)]
    for level, cams in res["levels"].items():
        for cam in ("top", "bottom"):
            c = cams[cam]
            mods = " ".join(f"{c['modules_us_median'].get(m, 0.0):>14.1f}" for m in order)
            name = level + (f" ({cams['patch_kernels']})" if "patch_kernels" in cams else "")
            lines.append(f"{name:<26}{cam:<8}{c['frame_us_median']:>9.1f}{c['frame_us_median'] / ref:>7.2f}"
                         f"{c['frame_us_p99']:>9.1f} | {mods}")
    lines.append("(us; medians per module; frame = ModuleManager::runFrame from the image_t bytes)")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=300, help="simulator scenes (a top and a bottom frame each), >= 300")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    ap.add_argument("--levels", help="CNN levels, comma separated, or 'all' (default: every supported but scalar)")
    ap.add_argument("--cache", choices=["cold", "warm"], default="cold",
                    help="frame bytes flushed from the caches (cold) or read once (warm) before each run")
    ap.add_argument("--format", choices=["yuyv", "nv12"], default="yuyv",
                    help="pixel format of the images the graph gets (nv12: the same frames as NV12 4:2:0)")
    ap.add_argument("--config", help="perception modules file (default: the pose-in-image config)")
    ap.add_argument("--bench-exe", help="the frame_bench binary (default: build*/bin/frame_bench)")
    ap.add_argument("--taskset", default="", help="pin to this CPU list (taskset -c), e.g. 0")
    args = ap.parse_args(argv)

    exe = find_exe(args.bench_exe)
    sim = render(args.seed, args.frames)
    config = args.config or str(paths.pose_in_image_config())
    cmd = [str(exe), "--sim", str(sim), "--config", config, "--json", "--cache", args.cache, "--format", args.format]
    if args.levels:
        cmd += ["--levels", args.levels]
    if args.taskset:
        cmd = ["taskset", "-c", args.taskset] + cmd
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=paths.data_root())
    if proc.returncode not in (0, 1) or not proc.stdout.strip():
        sys.stderr.write(proc.stderr)
        sys.exit(f"frame_bench failed ({proc.returncode})")
    res = json.loads(proc.stdout)
    res = {"cpu": cpu_model(platform.processor() or "unknown"),
           "command": " ".join(shlex.quote(a) for a in ["eeball-bench-frame", *(argv if argv is not None else sys.argv[1:])]),
           "bench_command": " ".join(shlex.quote(a) for a in cmd),
           **res, "seed": args.seed, "frames": args.frames}
    if args.json:
        print(json.dumps(res, indent=2))
    else:
        print(table(res))
        print()
        print(json.dumps(res))
    return 1 if proc.returncode == 1 else 0


if __name__ == "__main__":
    sys.exit(main())
