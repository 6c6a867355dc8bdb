#!/usr/bin/env bash
# demo.sh: the main job. Brings the paper's foggy scenario up inside a private
# network namespace: cp-world, cp-chemu with background traffic, one cp-obu per
# vehicle (ten volunteers and the ego: N = 10, M = 3), cp-detect on the ego and
# lcm-logger; runs it once per phase, shuts everything down cleanly, and prints
# the summary (helpers chosen and why, per-link delivery, frames whole and
# partial, detection metrics, the paper's Tables I and II side by side,
# deadline statistics). Phases: perfect channel, then the emulated channel with
# our selection (the need objective, cp-obu's default), random, nearest and
# farthest, then our selection with helpers sharing object lists instead of
# frames (phase "objects": each helper runs its own cp-detect,
# docs/object_lists.md); on request also the paper's own objective (phase "paper").
#
# usage: tools/demo.sh [--duration SECONDS] [--scenario FILE] [--seed N] [--out DIR]
#                      [--phases "perfect emulated random nearest farthest objects [paper]"]
#                      [--experiment DIR] [--no-build]
#   --duration  seconds per phase (default 30)
#   --out       the run folder (default runs/demo-<time>); each phase's LCM log
#               is <out>/<phase>/run.lcmlog (and run.mcap for Foxglove),
#               <out>/run.lcmlog is the main run's (emulated channel, our
#               selection), the summary <out>/summary.json, the report
#               <out>/report.html
#   --experiment DIR  a folder with table2.json and its PNG (tools/experiments/
#               table2.sh) to show in the report (default: <out> if it has one)
#   --no-build  use the build in $CPOBU_BUILD_DIR (or build/) as it is: no
#               setup, no cmake (the tests use it)
# A daemon that dies during a phase's start-up stops the demo there, with the
# daemon's own message on the terminal; one that dies mid-run is named (and
# why) and the demo goes on; either way the exit status is non-zero.
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
DURATION=30 SCENARIO=$ROOT/tools/scenarios/demo_foggy_n10.json SEED=1 OUT="" PHASES="perfect emulated random nearest farthest objects"
EXPERIMENT="" BUILD=1
die() { echo "demo.sh: $*" >&2; exit 2; }
need() { [ $# -ge 2 ] || die "$1 needs a value"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) need "$@"; DURATION=$2; shift 2 ;;
    --scenario) need "$@"; SCENARIO=$2; shift 2 ;;
    --seed) need "$@"; SEED=$2; shift 2 ;;
    --out) need "$@"; OUT=$2; shift 2 ;;
    --phases) need "$@"; PHASES=$2; shift 2 ;;
    --experiment) need "$@"; EXPERIMENT=$2; shift 2 ;;
    --no-build) BUILD=0; shift ;;
    -h|--help) sed -n '2,/^[^#]/{/^#/p}' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
[[ "$DURATION" =~ ^[0-9]+$ ]] && [ "$DURATION" -ge 5 ] || die "--duration must be a whole number of seconds >= 5"
[[ "$SEED" =~ ^[0-9]+$ ]] || die "--seed must be a non-negative integer"
[ -f "$SCENARIO" ] || die "no such scenario file: $SCENARIO"
for p in $PHASES; do
  case "$p" in perfect|emulated|random|nearest|farthest|paper|objects) ;; *) die "--phases: unknown phase '$p'" ;; esac
done
SCENARIO=$(cd "$(dirname "$SCENARIO")" && pwd)/$(basename "$SCENARIO")
[ -n "$OUT" ] || OUT=$ROOT/runs/demo-$(date +%Y%m%d-%H%M%S)
mkdir -p "$OUT" || die "cannot create $OUT"
OUT=$(cd "$OUT" && pwd)

[ -z "$EXPERIMENT" ] || [ -d "$EXPERIMENT" ] || die "--experiment: no such folder: $EXPERIMENT"
if [ $BUILD = 1 ]; then
  BLD=$ROOT/build
  "$ROOT/tools/setup.sh" --quiet || { echo "demo.sh: setup failed" >&2; exit 1; }
  echo "demo: building (log: $ROOT/build.build.log)"
  cmake -S "$ROOT" -B "$BLD" -G Ninja >"$ROOT/build.configure.log" 2>&1 || { cat "$ROOT/build.configure.log"; exit 1; }
  # only what a run needs: the daemons and the Python types (tests build with tools/test.sh)
  cmake --build "$BLD" -j 2 --target cp-world cp-chemu cp-obu cp-detect cp_lcmtypes_py >"$ROOT/build.build.log" 2>&1 \
    || { tail -40 "$ROOT/build.build.log"; echo "demo.sh: build failed" >&2; exit 1; }
else
  BLD=${CPOBU_BUILD_DIR:-$ROOT/build}
  [ -x "$BLD/bin/cp-world" ] || die "--no-build: no build in $BLD"
fi
export CPOBU_BUILD_DIR=$BLD
PY=${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python

n=$(wc -w <<<"$PHASES")
echo "demo: $n phases of $DURATION s on $(basename "$SCENARIO"), seed $SEED -> $OUT"
rc=0
for p in $PHASES; do
  args=(--out "$OUT/$p" --duration "$DURATION" --scenario "$SCENARIO" --seed "$SEED" --detect-set eval_every=1 --detect-set fuse_max_age_ms=2500 --security on)
  case "$p" in
    perfect) args+=(--channel perfect --algo auto) ;;
    emulated) args+=(--channel emulated --algo auto) ;;
    paper) args+=(--channel emulated --algo ga --obu-set objective=paper) ;;
    objects) args+=(--channel emulated --algo auto --share objects) ;;
    *) args+=(--channel emulated --algo "$p") ;;
  esac
  echo "demo: phase '$p'"
  "$ROOT/tools/netns.sh" "$ROOT/tools/run_phase.sh" "${args[@]}"; prc=$?
  # failure.txt lines: start-up|mid-run DAEMON STATUS SECONDS
  failed=$(awk '{print $2}' "$OUT/$p/failure.txt" 2>/dev/null | paste -sd, -)
  case $prc in
    0) ;;
    10) echo "demo.sh: phase '$p' could not start: ${failed:-a daemon} died during start-up (its own message is above; logs in $OUT/$p/logs); stopping here" >&2
        exit 1 ;;
    11) echo "demo.sh: phase '$p' ended early: ${failed:-a daemon} died mid-run (why: above; logs in $OUT/$p/logs); going on with the next phase" >&2
        rc=1 ;;
    *) echo "demo.sh: phase '$p' did not run cleanly (run_phase.sh exit $prc; logs in $OUT/$p/logs)" >&2; rc=1 ;;
  esac
  if [ -f "$OUT/$p/run.lcmlog" ]; then     # Foxglove: the same topics as the live view
    "$PY" "$ROOT/tools/foxglove_bridge/lcm2mcap.py" -q "$OUT/$p/run.lcmlog" -o "$OUT/$p/run.mcap" \
      || { echo "demo.sh: lcm2mcap failed on $OUT/$p/run.lcmlog" >&2; rc=1; }
  fi
done
for p in emulated $PHASES; do     # the main run's log at the top of the run folder
  if [ -f "$OUT/$p/run.lcmlog" ]; then
    ln -sfn "$p/run.lcmlog" "$OUT/run.lcmlog"
    [ -f "$OUT/$p/run.mcap" ] && ln -sfn "$p/run.mcap" "$OUT/run.mcap"
    break
  fi
done
"$PY" "$ROOT/tools/demo_summary.py" "$OUT" --phases $PHASES | tee "$OUT/summary.txt"
[ "${PIPESTATUS[0]}" = 0 ] || rc=1
rep=(--out "$OUT/report.html")
[ -n "$EXPERIMENT" ] && rep+=(--experiment "$EXPERIMENT")
"$PY" "$ROOT/tools/report/make_report.py" "$OUT" "${rep[@]}" || { echo "demo.sh: the report could not be made" >&2; rc=1; }
echo "demo: run folder $OUT (LCM log: $OUT/run.lcmlog, per phase $OUT/<phase>/run.lcmlog; summary: $OUT/summary.json)"
echo "demo: report: $OUT/report.html (open it in a browser)"
echo "demo: Foxglove: open $OUT/run.mcap (or a phase's run.mcap) with layout $ROOT/tools/foxglove_bridge/cpobu-layout.json;"
echo "      live view: tools/foxglove.sh tools/demo.sh ... and connect Foxglove to ws://localhost:8765"
exit $rc
