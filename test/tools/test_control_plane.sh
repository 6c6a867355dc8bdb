#!/usr/bin/env bash
# Runs test_control_plane.py with the project's Python (tools/setup.sh).
set -euo pipefail
: "${CPOBU_SOURCE_DIR:?}" "${CPOBU_BUILD_DIR:?}"
exec "${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python" "$CPOBU_SOURCE_DIR/test/tools/test_control_plane.py"
