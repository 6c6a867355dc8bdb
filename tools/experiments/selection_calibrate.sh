#!/usr/bin/env bash
# selection_calibrate.sh: measure the detector's reach (recall vs distance,
# clear and in fog) on cp-world frames for the need-aware selector's curve
# (obu/select/calibration.c). Writes reach.json and reach.md into OUT
# (default build/selection_calibrate).
# usage: tools/experiments/selection_calibrate.sh [OUT] [selection_calibrate.py options...]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${1:-$ROOT/build/selection_calibrate}
[ $# -gt 0 ] && shift
PY=$HOME/.cache/cpobu/venv/bin/python
[ -x "$PY" ] || { echo "selection_calibrate: $PY missing: run tools/setup.sh" >&2; exit 1; }
exec "$PY" "$ROOT/tools/experiments/selection_calibrate.py" --build "$ROOT/build" --out "$OUT" "$@"
