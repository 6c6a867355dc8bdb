#!/usr/bin/env bash
# world_sweep.sh: the cp-world realism sweep. Exports the
# distance / fog / speed sweeps and the paper presets and measures them with
# cp-eval (the detector branch's tool); writes results.json, results.md and
# recall_curves.png into OUT (default build/world_sweep).
# usage: tools/experiments/world_sweep.sh [OUT] [world_sweep.py options...]
#   e.g. tools/experiments/world_sweep.sh build/world_sweep --set input_size=608
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${1:-$ROOT/build/world_sweep}
[ $# -gt 0 ] && shift
PY=$HOME/.cache/cpobu/venv/bin/python
[ -x "$PY" ] || { echo "world_sweep: $PY missing: run tools/setup.sh" >&2; exit 1; }
[ -x "$ROOT/build/bin/cp-eval" ] || { echo "world_sweep: build/bin/cp-eval missing: build with the detector first" >&2; exit 1; }
exec "$PY" "$ROOT/tools/experiments/world_sweep.py" --build "$ROOT/build" --out "$OUT" "$@"
