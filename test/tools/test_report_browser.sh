#!/usr/bin/env bash
# The short demo's report in headless Chromium (test_report_browser.py).
set -uo pipefail
SRC=${CPOBU_SOURCE_DIR:?} BLD=${CPOBU_BUILD_DIR:?}
PY=${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python
export CPOBU_BUILD_DIR=$BLD
exec "$PY" "$SRC/test/tools/test_report_browser.py" "$BLD/test-runs/demo_short" "$BLD/test-runs/report-screenshot.png"
