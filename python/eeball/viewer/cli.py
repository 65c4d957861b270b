"""eeball-view: the running stack (or an lcm-logger log) in rerun.

  eeball-view [--url URL | --log FILE [--realtime X]] [--save FILE.rrd] [--serve] [--spawn]
              [--connect URL] [--duration S] [--jpeg-quality Q] [--image-every N]
              [--robot-pose X,Y,THETA] [--json]

Sinks (any combination; with none, the native viewer is spawned when there is a display):
  --save FILE.rrd   record to a file (headless); open it later with `rerun FILE.rrd`
                    or serve it to a browser with `rerun --web-viewer FILE.rrd`
  --serve           host rerun's gRPC server and web viewer: open the printed URL in a browser
  --spawn           start the native viewer (needs a display)
  --connect URL     stream to a viewer that already runs (rerun+http://HOST:9876/proxy)
See docs/viewer.md.
"""
from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import time
import urllib.parse


def parse_pose(text: str):
    try:
        x, y, th = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y,THETA (metres, metres, radians), got {text!r}") from None
    return x, y, th


def build_parser() -> argparse.ArgumentParser:
    from eeball.viewer.sources import DEFAULT_URL
    ap = argparse.ArgumentParser(prog="eeball-view", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    src = ap.add_mutually_exclusive_group()
    src.add_argument("--url", default=None, help=f"LCM URL to listen on (default {DEFAULT_URL})")
    src.add_argument("--log", metavar="FILE", help="read an lcm-logger log instead of listening")
    ap.add_argument("--realtime", type=float, default=0.0, metavar="X",
                    help="with --log: replay at X times the recorded speed (default: as fast as possible)")
    ap.add_argument("--duration", type=float, default=None, metavar="S", help="live: stop after S seconds")
    ap.add_argument("--save", metavar="FILE.rrd", help="record to a rerun .rrd file")
    ap.add_argument("--serve", action="store_true", help="serve to a browser (rerun gRPC server + web viewer)")
    ap.add_argument("--bind", default="0.0.0.0", help="--serve: address the gRPC server binds (default 0.0.0.0)")
    ap.add_argument("--grpc-port", type=int, default=9876, help="--serve: gRPC port (default 9876)")
    ap.add_argument("--web-port", type=int, default=9090, help="--serve: web viewer port (default 9090)")
    ap.add_argument("--spawn", action="store_true", help="start the native rerun viewer (needs a display)")
    ap.add_argument("--connect", metavar="URL", help="stream to a running viewer (rerun+http://HOST:9876/proxy)")
    ap.add_argument("--jpeg-quality", type=int, default=80, metavar="Q",
                    help="camera images as JPEG of this quality, 0: raw RGB (about 16x larger) (default 80)")
    ap.add_argument("--image-every", type=int, default=1, metavar="N",
                    help="log every N-th image of each camera (overlays are logged for every frame)")
    ap.add_argument("--robot-pose", type=parse_pose, default=(0.0, 0.0, 0.0), metavar="X,Y,THETA",
                    help="robot on the field when no SIM_GROUND_TRUTH says where it is (default 0,0,0)")
    ap.add_argument("--json", action="store_true", help="print a JSON summary of what was logged at the end")
    ap.add_argument("--quiet", action="store_true")
    return ap


def has_display() -> bool:
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")) or sys.platform in ("darwin", "win32")


def web_url(web_port: int, grpc_uri: str) -> str:
    return f"http://localhost:{web_port}/?url={urllib.parse.quote(grpc_uri, safe='')}"


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    if not (args.save or args.serve or args.spawn or args.connect):
        if not has_display():
            print("eeball-view: no display: use --save FILE.rrd or --serve (see --help)", file=sys.stderr)
            return 2
        args.spawn = True
    if args.image_every < 1 or not 0 <= args.jpeg_quality <= 100:
        print("eeball-view: --image-every must be >= 1 and --jpeg-quality in 0..100", file=sys.stderr)
        return 2

    try:
        import spl  # noqa: PLC0415  (the generated LCM types, installed by ./scripts/setup.sh)
        spl.image_t  # noqa: B018
    except (ImportError, AttributeError):
        print("eeball-view: the generated LCM types (package 'spl') are not importable: run ./scripts/setup.sh",
              file=sys.stderr)
        return 2
    import rerun as rr  # noqa: PLC0415

    from eeball.viewer import sources, view  # noqa: PLC0415

    rr.init("eeball", spawn=False)
    bp = view.blueprint()
    sinks, notes = [], []
    if args.save:
        sinks.append(rr.FileSink(args.save))
        notes.append(f"recording to {args.save}")
    if args.serve:
        server = rr.GrpcServerSink(args.bind, args.grpc_port)
        sinks.append(server)
        uri = server.uri.replace("0.0.0.0", "localhost")   # from elsewhere: this machine's address instead
        rr.serve_web_viewer(web_port=args.web_port, open_browser=False, connect_to=uri)
        notes.append(f"serving: open {web_url(args.web_port, uri)} in a browser, from another machine with "
                     f"its address instead of localhost (or `rerun --connect {uri}`)")
    if args.spawn:
        rr.spawn(connect=False, default_blueprint=bp)
        sinks.append(rr.GrpcSink())
        notes.append("spawned the native viewer")
    if args.connect:
        sinks.append(rr.GrpcSink(args.connect))
        notes.append(f"streaming to {args.connect}")
    rr.set_sinks(*sinks, default_blueprint=bp)

    stack = view.StackView(spl, jpeg_quality=args.jpeg_quality, image_every=args.image_every,
                           robot_pose=args.robot_pose)
    stop = sources.Stop()
    signal.signal(signal.SIGINT, stop.set)
    signal.signal(signal.SIGTERM, stop.set)
    channels = list(stack.types)
    if args.log:
        if not os.path.isfile(args.log):
            print(f"eeball-view: {args.log}: no such file", file=sys.stderr)
            return 2
        messages = sources.log_file(args.log, channels, stop, realtime=args.realtime)
        what = args.log
    else:
        url = args.url or sources.DEFAULT_URL
        messages = sources.live(url, channels, stop, duration=args.duration)
        what = url
    if not args.quiet:
        print(f"[eeball-view] {what}: " + "; ".join(notes), file=sys.stderr, flush=True)

    t0 = time.monotonic()
    for channel, data, recv_utime in messages:
        stack.handle(channel, data, recv_utime)
    rr.get_global_data_recording().flush()
    seconds = time.monotonic() - t0
    summary = {"source": what, "seconds": round(seconds, 3), "messages": dict(sorted(stack.counts.items()))}
    if args.json:
        print(json.dumps(summary), flush=True)
    elif not args.quiet:
        print(f"[eeball-view] logged {sum(v for k, v in stack.counts.items() if ':' not in k)} messages in "
              f"{seconds:.1f} s: " + ", ".join(f"{k} {v}" for k, v in summary["messages"].items()),
              file=sys.stderr, flush=True)
    if (args.serve or args.connect or args.spawn) and args.log and not stop.flag:
        if args.serve:
            if not args.quiet:
                print("[eeball-view] log done; still serving, Ctrl-C to stop", file=sys.stderr, flush=True)
            while not stop.flag:
                time.sleep(0.2)
    rr.disconnect()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
