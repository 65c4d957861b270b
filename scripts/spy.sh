#!/usr/bin/env bash
# Opens lcm-spy with the project's generated types on the classpath, so every
# channel (CAMERA_*, BALL_PERCEPT, PERCEPTION_TIMING, ...) decodes field by field.
# lcm-spy is a Swing program: it needs a display (X11, or Xvfb for screenshots).
#
#   ./scripts/spy.sh [--lcm-url URL]      (default: the project's udpm URL)
set -euo pipefail
cd "$(dirname "$0")/.."
JAR=${EEBALL_BUILD_DIR:-build}/lcmtypes/spl_types.jar
[ -f "$JAR" ] || { echo "spy.sh: $JAR not found: run ./scripts/setup.sh" >&2; exit 1; }
LCM_JAR=$(.venv/bin/python -c 'import lcm, pathlib; print(pathlib.Path(lcm.__file__).resolve().parents[1] / "share/java/lcm.jar")')
URL="udpm://239.255.76.67:7667?ttl=0"
if [ "${1:-}" = "--lcm-url" ] && [ -n "${2:-}" ]; then URL=$2; shift 2; fi
if [ -z "${DISPLAY:-}" ]; then
  echo "spy.sh: no DISPLAY; lcm-spy needs one (e.g. run under 'xvfb-run -a ./scripts/spy.sh')" >&2
  exit 1
fi
exec java -server -Djava.net.preferIPv4Stack=true -Xmx256m -cp "$LCM_JAR:$PWD/$JAR" lcm.spy.Spy --lcm-url="$URL" "$@"
