#!/usr/bin/env bash
# Every run.mcap the short demo wrote, checked against its run.lcmlog with the
# independent mcap reader (test/tools/check_mcap.py).
set -uo pipefail
SRC=${CPOBU_SOURCE_DIR:?} BLD=${CPOBU_BUILD_DIR:?}
PY=${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python
export CPOBU_BUILD_DIR=$BLD
OUT=$BLD/test-runs/demo_short
n=0
for p in perfect emulated; do
  echo "== $p"
  "$PY" "$SRC/test/tools/check_mcap.py" "$OUT/$p/run.lcmlog" "$OUT/$p/run.mcap" || { echo "FAIL: $p"; exit 1; }
  n=$((n+1))
done
echo "$n passed, 0 failed"
