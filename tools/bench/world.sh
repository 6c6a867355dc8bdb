#!/usr/bin/env bash
# world.sh: cp-world render benchmark. Frames per second at
# 640x480 with JPEG encoding for 1 and 4 cameras on the paper_n10 preset
# (parallel over cameras as in live mode); target 4 cameras at 10 Hz.
# usage: tools/bench/world.sh [TICKS] (default 100); needs a build in build/
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
B=$ROOT/build/test/bench_world_render
[ -x "$B" ] || { echo "world.sh: $B missing: cmake --build build" >&2; exit 1; }
CPOBU_SOURCE_DIR=$ROOT exec "$B" "${1:-100}"
