#!/usr/bin/env bash
# selection.sh: the selection experiments in one command: the data
# behind the paper's Figs. 5-8 plus the GA optimality gap and the two-step vs
# joint gap (build/bin/sel-experiment, fixed seeds), then the PNG plots and
# summary.txt (tools/experiments/selection_*.py, the project venv).
# usage: tools/experiments/selection.sh [--out DIR] [--instances R] [--gap-instances G] [--seed S] [--quick]
#   defaults: --out runs/selection --instances 200 --gap-instances 10000 --seed 1; --quick: 20 and 500
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
OUT=$ROOT/runs/selection R=200 G=10000 SEED=1
die() { echo "selection.sh: $*" >&2; exit 2; }
num() { case "$2" in ''|*[!0-9]*) die "$1: '$2' is not a non-negative integer" ;; esac; }
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT=${2:-}; [ -n "$OUT" ] || die "--out needs a directory"; shift 2 ;;
    --instances) num "$1" "${2:-}"; R=$2; shift 2 ;;
    --gap-instances) num "$1" "${2:-}"; G=$2; shift 2 ;;
    --seed) num "$1" "${2:-}"; SEED=$2; shift 2 ;;
    --quick) R=20 G=500; shift ;;
    -h|--help) sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown flag '$1' (see --help)" ;;
  esac
done
PY=${CPOBU_PYTHON:-$HOME/.cache/cpobu/venv/bin/python}
[ -x "$PY" ] || die "no Python venv at $PY (run tools/setup.sh)"
# Under ctest use the build being tested; otherwise build the driver.
if [ -n "${CPOBU_BUILD_DIR:-}" ]; then
  BIN=$CPOBU_BUILD_DIR/bin/sel-experiment
else
  [ -f "$ROOT/build/build.ninja" ] || cmake -S "$ROOT" -B "$ROOT/build" -G Ninja -DWERROR=ON >/dev/null
  cmake --build "$ROOT/build" --target sel-experiment >/dev/null
  BIN=$ROOT/build/bin/sel-experiment
fi
[ -x "$BIN" ] || die "$BIN not built"
mkdir -p "$OUT"
"$BIN" --out "$OUT" --instances "$R" --gap-instances "$G" --seed "$SEED"
cd "$ROOT/tools/experiments"
"$PY" selection_figs.py "$OUT"
"$PY" selection_gaps.py "$OUT"
"$PY" selection_summary.py "$OUT"
for f in fig56.csv fig78.csv gap_ga.csv gap_joint.csv fig5.png fig6.png fig7.png fig8.png gap_ga.png \
         gap_joint.png summary.txt; do
  [ -s "$OUT/$f" ] || { echo "selection.sh: $OUT/$f was not produced" >&2; exit 1; }
done
echo "selection.sh: CSV, PNG and summary.txt in $OUT"
