#!/usr/bin/env bash
# replay.sh LOG [--speed X] [--channel REGEX]: replay a recorded LCM log onto
# the bus with lcm-logplayer. Run it inside tools/netns.sh next to whatever
# should receive it (daemons, lcm-echo, lcm-spy).
set -euo pipefail
usage() { echo "usage: tools/replay.sh LOG [--speed X] [--channel REGEX]" >&2; exit 2; }
[ $# -ge 1 ] || usage
LOG="" SPEED=1 CHAN=""
while [ $# -gt 0 ]; do
  case "$1" in
    --speed) [ $# -ge 2 ] || usage; SPEED=$2; shift 2 ;;
    --channel) [ $# -ge 2 ] || usage; CHAN=$2; shift 2 ;;
    -h|--help) sed -n '2,4p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "replay.sh: unknown option '$1'" >&2; exit 2 ;;
    *) [ -z "$LOG" ] || usage; LOG=$1; shift ;;
  esac
done
[ -n "$LOG" ] || usage
[ -f "$LOG" ] || { echo "replay.sh: no such log file: $LOG" >&2; exit 2; }
[[ "$SPEED" =~ ^[0-9]*\.?[0-9]+$ ]] || { echo "replay.sh: --speed must be a positive number" >&2; exit 2; }
if [ "${CPOBU_NETNS:-}" != 1 ]; then
  echo "replay.sh: not inside tools/netns.sh; refusing to multicast on the host network" >&2; exit 3
fi
command -v lcm-logplayer >/dev/null || { echo "replay.sh: lcm-logplayer missing: run tools/setup.sh" >&2; exit 1; }
ARGS=(-s "$SPEED")
[ -n "$CHAN" ] && ARGS+=(-e "$CHAN")
exec lcm-logplayer "${ARGS[@]}" "$LOG"
