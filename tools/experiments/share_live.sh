#!/usr/bin/env bash
# share_live.sh: frames against object lists on the live bench, paired by
# seed: for each seed one run with the helpers sharing frames and one with
# them sharing object lists (tools/run_phase.sh --share objects: each
# helper's own perception in cp-detect.helpers), the same scenario, channel
# and selection; share_live.py compares them (Table II recall under the
# oracle rule and the ground-plane fusion, helpers served, air bytes per
# helper, helper capture to fused output, CPU) with paired 95 % intervals
# over the seeds. Writes OUT/share_live.json and OUT/share_live.md.
# usage: tools/experiments/share_live.sh [--out DIR] [--duration S] [--seeds "1 2 3 4 5"]
#          [--scenario FILE] [--objects-hz HZ]
#   default: 60 s per run, seeds 1-5 (about 13 minutes), objects at 1 Hz per helper
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
OUT=$ROOT/build/share_live DURATION=60 SEEDS="1 2 3 4 5" OBJECTS_HZ=1
SCENARIO=$ROOT/tools/scenarios/demo_foggy_n10.json
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT=${2:?}; shift 2 ;;
    --duration) DURATION=${2:?}; shift 2 ;;
    --seeds) SEEDS=${2:?}; shift 2 ;;
    --scenario) SCENARIO=${2:?}; shift 2 ;;
    --objects-hz) OBJECTS_HZ=${2:?}; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "share_live.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
PY=$HOME/.cache/cpobu/venv/bin/python
[ -x "$PY" ] || { echo "share_live.sh: $PY missing: run tools/setup.sh" >&2; exit 1; }
for b in cp-chemu cp-obu cp-world cp-detect; do
  [ -x "$ROOT/build/bin/$b" ] || { echo "share_live.sh: build/bin/$b missing: build first" >&2; exit 1; }
done
mkdir -p "$OUT"
RUNS=()
for s in $SEEDS; do
  for share in frames objects; do
    d=$OUT/seed$s-$share
    rm -rf "$d"
    echo "share_live: seed $s, helpers share $share, $DURATION s" >&2
    # the demo's settings (tools/demo.sh): security on, helper frames fused up to 2.5 s old
    "$ROOT/tools/netns.sh" "$ROOT/tools/run_phase.sh" --out "$d" --duration "$DURATION" --seed "$s" \
      --scenario "$SCENARIO" --channel emulated --algo auto --security on --quiet \
      --detect-set eval_every=1 --detect-set fuse_max_age_ms=2500 --share "$share" --objects-hz "$OBJECTS_HZ" \
      || { echo "share_live.sh: run $d failed" >&2; exit 1; }
    RUNS+=("$d")
  done
done
CPOBU_BUILD_DIR=$ROOT/build "$PY" "$ROOT/tools/experiments/share_live.py" --json "$OUT/share_live.json" \
  --md "$OUT/share_live.md" "${RUNS[@]}"
