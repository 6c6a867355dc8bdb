#!/usr/bin/env bash
# demo.sh: the main job. Brings the paper's foggy scenario up inside a private
# network namespace: cp-world, cp-chemu with background traffic, one cp-obu per
# vehicle (ten volunteers and the ego: N = 10, M = 3), cp-detect on the ego and
# lcm-logger; runs it once per phase, shuts everything down cleanly, and prints
# the summary (helpers chosen and why, per-link delivery, frames whole and
# partial, detection metrics, the paper's Tables I and II side by side,
# deadline statistics). Phases: perfect channel, then the emulated channel with
# our selection, random, nearest and farthest.
#
# usage: tools/demo.sh [--duration SECONDS] [--scenario FILE] [--seed N] [--out DIR]
#                      [--phases "perfect emulated random nearest farthest"]
#   --duration  seconds per phase (default 30)
#   --out       the run folder (default runs/demo-<time>); each phase's LCM log
#               is <out>/<phase>/run.lcmlog, <out>/run.lcmlog is the main run's
#               (emulated channel, our selection), the summary <out>/summary.json
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
DURATION=30 SCENARIO=$ROOT/tools/scenarios/demo_foggy_n10.json SEED=1 OUT="" PHASES="perfect emulated random nearest farthest"
die() { echo "demo.sh: $*" >&2; exit 2; }
need() { [ $# -ge 2 ] || die "$1 needs a value"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) need "$@"; DURATION=$2; shift 2 ;;
    --scenario) need "$@"; SCENARIO=$2; shift 2 ;;
    --seed) need "$@"; SEED=$2; shift 2 ;;
    --out) need "$@"; OUT=$2; shift 2 ;;
    --phases) need "$@"; PHASES=$2; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
[[ "$DURATION" =~ ^[0-9]+$ ]] && [ "$DURATION" -ge 5 ] || die "--duration must be a whole number of seconds >= 5"
[[ "$SEED" =~ ^[0-9]+$ ]] || die "--seed must be a non-negative integer"
[ -f "$SCENARIO" ] || die "no such scenario file: $SCENARIO"
for p in $PHASES; do
  case "$p" in perfect|emulated|random|nearest|farthest) ;; *) die "--phases: unknown phase '$p'" ;; esac
done
SCENARIO=$(cd "$(dirname "$SCENARIO")" && pwd)/$(basename "$SCENARIO")
[ -n "$OUT" ] || OUT=$ROOT/runs/demo-$(date +%Y%m%d-%H%M%S)
mkdir -p "$OUT" || die "cannot create $OUT"
OUT=$(cd "$OUT" && pwd)

"$ROOT/tools/setup.sh" --quiet || { echo "demo.sh: setup failed" >&2; exit 1; }
echo "demo: building (log: $ROOT/build.build.log)"
cmake -S "$ROOT" -B "$ROOT/build" -G Ninja >"$ROOT/build.configure.log" 2>&1 || { cat "$ROOT/build.configure.log"; exit 1; }
cmake --build "$ROOT/build" -j 2 >"$ROOT/build.build.log" 2>&1 || { tail -40 "$ROOT/build.build.log"; echo "demo.sh: build failed" >&2; exit 1; }

n=$(wc -w <<<"$PHASES")
echo "demo: $n phases of $DURATION s on $(basename "$SCENARIO"), seed $SEED -> $OUT"
rc=0
for p in $PHASES; do
  args=(--out "$OUT/$p" --duration "$DURATION" --scenario "$SCENARIO" --seed "$SEED" --detect-set eval_every=1 --detect-set fuse_max_age_ms=2500)
  case "$p" in
    perfect) args+=(--channel perfect --algo ga) ;;
    emulated) args+=(--channel emulated --algo ga) ;;
    *) args+=(--channel emulated --algo "$p") ;;
  esac
  echo "demo: phase '$p'"
  "$ROOT/tools/netns.sh" "$ROOT/tools/run_phase.sh" "${args[@]}" || { echo "demo.sh: phase $p did not run cleanly" >&2; rc=1; }
done
for p in emulated $PHASES; do     # the main run's log at the top of the run folder
  if [ -f "$OUT/$p/run.lcmlog" ]; then ln -sfn "$p/run.lcmlog" "$OUT/run.lcmlog"; break; fi
done
PY=${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python
CPOBU_BUILD_DIR=$ROOT/build "$PY" "$ROOT/tools/demo_summary.py" "$OUT" --phases $PHASES | tee "$OUT/summary.txt"
[ "${PIPESTATUS[0]}" = 0 ] || rc=1
echo "demo: run folder $OUT (LCM log: $OUT/run.lcmlog, per phase $OUT/<phase>/run.lcmlog; summary: $OUT/summary.json)"
exit $rc
