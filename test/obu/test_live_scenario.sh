#!/usr/bin/env bash
# The live scenario test: the whole system (cp-world, cp-chemu with background
# traffic, ten helpers and the ego, cp-detect, lcm-logger) in a private
# network namespace for a short run, then check_live_run.py on its folder.
# The ego runs the paper objective here (cp-obu's default is need): the
# checker re-solves the paper instances it rebuilds from the air log.
set -uo pipefail
SRC=${CPOBU_SOURCE_DIR:?} BLD=${CPOBU_BUILD_DIR:?}
OUT=$(mktemp -d /tmp/cpobu-live.XXXXXX)
# CP_LIVE_KEEP=1 keeps the run folder (for measuring the checker's floors).
[ "${CP_LIVE_KEEP:-0}" = 1 ] && echo "run folder: $OUT" || trap 'rm -rf "$OUT"' EXIT
export CPOBU_BUILD_DIR=$BLD
"$SRC/tools/netns.sh" "$SRC/tools/run_phase.sh" --out "$OUT/run" --duration "${CP_LIVE_SECONDS:-40}" \
  --scenario "$SRC/tools/scenarios/demo_foggy_n10.json" --seed 1 --detect-set eval_every=1 --detect-set fuse_max_age_ms=2500 \
  --algo ga --obu-set objective=paper --quiet
rc=$?
[ $rc -eq 0 ] || echo "run_phase.sh exited $rc"
PY=${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python
"$PY" "$SRC/test/obu/check_live_run.py" "$OUT/run" --cp-select "$BLD/bin/cp-select" --cp-obu "$BLD/bin/cp-obu" \
  --seed 1 --algo ga --objective paper
chk=$?
if [ $chk -ne 0 ] || [ $rc -ne 0 ]; then
  for f in "$OUT"/run/logs/*.log; do echo "--- $(basename "$f") (tail)"; tail -3 "$f"; done
  exit 1
fi
