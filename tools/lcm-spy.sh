#!/usr/bin/env bash
# lcm-spy.sh [--lcm-url URL]: start lcm-spy with cpobu's types jar on the
# classpath. Debian's /usr/bin/lcm-spy passes -Xincgc, which OpenJDK 17
# rejects, so java is called directly. Needs a
# display; run it inside tools/netns.sh with the rest of the system.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
JAR=${CPOBU_BUILD_DIR:-$ROOT/build}/lcmtypes/cp_types.jar
URL=()
while [ $# -gt 0 ]; do
  case "$1" in
    -l|--lcm-url) [ $# -ge 2 ] || { echo "lcm-spy.sh: $1 needs a URL" >&2; exit 2; }; URL=(--lcm-url="$2"); shift 2 ;;
    --lcm-url=*) URL=("$1"); shift ;;
    -h|--help) sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "lcm-spy.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[ -f "$JAR" ] || { echo "lcm-spy.sh: $JAR missing: build first (tools/test.sh or cmake --build build)" >&2; exit 1; }
for j in /usr/share/java/lcm.jar /usr/share/java/jchart2d.jar; do
  [ -f "$j" ] || { echo "lcm-spy.sh: $j missing: run tools/setup.sh" >&2; exit 1; }
done
command -v java >/dev/null || { echo "lcm-spy.sh: java missing: run tools/setup.sh" >&2; exit 1; }
[ -n "${DISPLAY:-}" ] || { echo "lcm-spy.sh: no DISPLAY (use Xvfb for a headless run)" >&2; exit 1; }
exec java -Djava.net.preferIPv4Stack=true -Xmx256m -Xms64m -ea \
  -cp "/usr/share/java/lcm.jar:/usr/share/java/jchart2d.jar:$JAR" lcm.spy.Spy "${URL[@]}"
