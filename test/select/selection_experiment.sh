#!/usr/bin/env bash
# The selection experiment end to end on a small run (selection.sh --quick:
# 20 instances, 500 for the gaps), then its content checked
# (check_selection_experiment.py).
set -uo pipefail
SRC=${CPOBU_SOURCE_DIR:?} BLD=${CPOBU_BUILD_DIR:?}
OUT=$BLD/test/selection_quick
rm -rf "$OUT"
"$SRC/tools/experiments/selection.sh" --quick --out "$OUT" || { echo "selection.sh failed"; exit 1; }
PY=${CPOBU_PYTHON:-${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python}
"$PY" "$SRC/test/select/check_selection_experiment.py" "$OUT" 20 500
