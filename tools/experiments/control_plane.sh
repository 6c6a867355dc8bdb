#!/usr/bin/env bash
# control_plane.sh: paired live runs of the whole system (tools/run_phase.sh,
# no detector) with one cp-chemu or cp-obu setting changed, and the ego's
# control plane measured in each (control_plane.py): requests that reached
# no OBU, Acks lost, cycles with no Ack, the ego's packets lost to half
# duplex and collisions, helper frames delivered. Run A has the A settings,
# run B the B settings, both with the same seed; writes OUT/summary.json.
# usage: tools/experiments/control_plane.sh [--out DIR] [--duration S]
#          [--seeds "1 2 3"] [--scenario FILE] [--a-chemu KEY=V]... [--b-chemu KEY=V]...
#          [--a-obu KEY=V]... [--b-obu KEY=V]...
#   default: A protect_peer=false, B protect_peer=true (the default), 240 s, seeds 1 2 3
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
OUT=$ROOT/build/control_plane DURATION=240 SEEDS="1 2 3"
SCENARIO=$ROOT/tools/scenarios/demo_foggy_n10.json
A=() B=()
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT=${2:?}; shift 2 ;;
    --duration) DURATION=${2:?}; shift 2 ;;
    --seeds) SEEDS=${2:?}; shift 2 ;;
    --scenario) SCENARIO=${2:?}; shift 2 ;;
    --a-chemu) A+=(--chemu-set "${2:?}"); shift 2 ;;
    --b-chemu) B+=(--chemu-set "${2:?}"); shift 2 ;;
    --a-obu) A+=(--obu-set "${2:?}"); shift 2 ;;
    --b-obu) B+=(--obu-set "${2:?}"); shift 2 ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "control_plane.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ ${#A[@]} -eq 0 ] && [ ${#B[@]} -eq 0 ] && A=(--chemu-set protect_peer=false) B=(--chemu-set protect_peer=true)
PY=$HOME/.cache/cpobu/venv/bin/python
[ -x "$PY" ] || { echo "control_plane.sh: $PY missing: run tools/setup.sh" >&2; exit 1; }
for b in cp-chemu cp-obu cp-world; do
  [ -x "$ROOT/build/bin/$b" ] || { echo "control_plane.sh: build/bin/$b missing: build first" >&2; exit 1; }
done
mkdir -p "$OUT"
RUNS=()
for s in $SEEDS; do
  for side in a b; do
    if [ $side = a ]; then SETS=("${A[@]}"); else SETS=("${B[@]}"); fi
    d=$OUT/seed$s-$side
    rm -rf "$d"
    echo "control_plane: seed $s, run $side (${SETS[*]}), $DURATION s" >&2
    "$ROOT/tools/netns.sh" "$ROOT/tools/run_phase.sh" --out "$d" --duration "$DURATION" --seed "$s" \
      --scenario "$SCENARIO" --no-detect --quiet "${SETS[@]}" || { echo "control_plane.sh: run $d failed" >&2; exit 1; }
    RUNS+=("$d")
  done
done
PYTHONPATH="$ROOT/build/lcmtypes/python${PYTHONPATH:+:$PYTHONPATH}" \
  "$PY" "$ROOT/tools/experiments/control_plane.py" --pair --json "$OUT/summary.json" "${RUNS[@]}"
