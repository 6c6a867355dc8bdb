# Shared by the fault-injection tests (sourced; runs inside tools/netns.sh):
# brings up lcm-logger, cp-chemu, cp-detect (optional), one cp-obu per
# vehicle of faults_n4.json and cp-world, lets faults be injected by daemon
# name, and stops everything with SIGINT at the end. Every start, stop and
# fault is written to $OUT/events.csv (wall-clock seconds, event, daemon) so
# the checker can measure recovery against the LCM log.
set -uo pipefail
SRC=${CPOBU_SOURCE_DIR:?} BLD=${CPOBU_BUILD_DIR:?}
BIN=$BLD/bin
PY=${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python
SCENARIO=$SRC/test/obu/faults/faults_n4.json
[ "${CPOBU_NETNS:-}" = 1 ] || { echo "fault test: must run inside tools/netns.sh" >&2; exit 2; }
OUT=$(mktemp -d /tmp/cpobu-fault.XXXXXX)
KEEP=${CP_FAULT_KEEP:-0}
mkdir -p "$OUT/logs"
declare -A PID
# The paper's objective always fills M when M helpers answer, so "a full
# selection" is what recovery means; the need objective (the live default)
# may rightly take fewer when a helper adds nothing, which a recovery check
# cannot tell from a fault.
OBU_SETS=(--set seed=1 --set cycle_ms=1000 --set objective=paper)

# Bash's own wall clock: no process is started, so an event's time is the
# moment of the fault, not a Python start-up (hundreds of ms on the loaded
# machine) after it.
event() { echo "${3:-$EPOCHREALTIME},$1,$2" >>"$OUT/events.csv"; }   # wall seconds, event, daemon[, when]

start_daemon() { # name cmd...
  local name=$1; shift
  "$@" >>"$OUT/logs/$name.log" 2>&1 &
  PID[$name]=$!
  event start "$name"
}
EGO_LCM_URL=${EGO_LCM_URL:-}   # a test may give the ego its own LCM URL (socket options)
start_obu() { # id role
  local extra=()
  [ "$2" = ego ] && extra=(--set help_mode=always)
  [ "$2" = ego ] && [ -n "$EGO_LCM_URL" ] && extra+=(--lcm-url "$EGO_LCM_URL")
  start_daemon "cp-obu.$1" "$BIN/cp-obu" --id "$1" --role "$2" "${OBU_SETS[@]}" "${extra[@]}"
}
start_world() { start_daemon cp-world "$BIN/cp-world" --scenario "$SCENARIO" --live --seed 1 --duration 300; }
# cp-chemu's subframe clock runs SCHED_FIFO, as in tools/run_phase.sh: on the
# loaded machine normal scheduling delivers in bursts that look like silence.
start_chemu() { start_daemon cp-chemu "$BIN/cp-chemu" --seed 1 --set rt_priority=20; }
start_detect() { start_daemon cp-detect "$BIN/cp-detect" --ego-id 0 --set fuse_max_age_ms=2500; }

bring_up() { # [detect]
  event begin bed
  start_daemon lcm-logger lcm-logger -f -q -c '^(?!CAM_[1-9]|BUS_LOAD).*' "$OUT/run.lcmlog"
  start_chemu
  [ "${1:-}" = detect ] && start_detect
  sleep 0.5
  start_obu 0 ego
  for h in 1 2 3; do start_obu $h helper; done
  sleep 0.3
  start_world
}

# Faults. SIGKILL leaves no chance to clean up; a restart is SIGINT, a pause,
# and the same command line again.
kill_hard() { kill -KILL "${PID[$1]}" 2>/dev/null; wait "${PID[$1]}" 2>/dev/null; event kill "$1"; unset "PID[$1]"; }
stop_clean() { kill -INT "${PID[$1]}" 2>/dev/null; wait "${PID[$1]}" 2>/dev/null; event stop "$1"; unset "PID[$1]"; }
# A pause and a resume are both stamped just before their signal, so from
# the logged pause plus a syscall's time to the logged resume the daemon was
# truly stopped: nothing it stamped can fall there.
pause() { local t=$EPOCHREALTIME; kill -STOP "${PID[$1]}"; event pause "$1" "$t"; }
resume() { local t=$EPOCHREALTIME; kill -CONT "${PID[$1]}"; event resume "$1" "$t"; }
rss_kb() { awk '/^VmRSS:/ {print $2}' "/proc/${PID[$1]}/status" 2>/dev/null; }

# The helper the ego granted most recently (from its log), or empty.
granted_helper() {
  local best="" bt=0
  for h in 1 2 3; do
    local f=$OUT/logs/cp-obu.$h.log
    [ -f "$f" ] || continue
    local n; n=$(grep -c "grant .* from ego 0" "$f" 2>/dev/null)
    if [ "${n:-0}" -gt "$bt" ] && [ -n "${PID[cp-obu.$h]:-}" ]; then best=$h; bt=$n; fi
  done
  echo "$best"
}

finish() { # checker args...: stops all, runs the checker, prints logs on failure
  local unclean=0
  for name in cp-world cp-obu.3 cp-obu.2 cp-obu.1 cp-obu.0 cp-detect cp-chemu lcm-logger; do
    [ -n "${PID[$name]:-}" ] || continue
    event shutdown "$name"
    kill -INT "${PID[$name]}" 2>/dev/null
    local t=0
    while kill -0 "${PID[$name]}" 2>/dev/null && [ $t -lt 50 ]; do sleep 0.1; t=$((t+1)); done
    if kill -0 "${PID[$name]}" 2>/dev/null; then
      kill -KILL "${PID[$name]}"; echo "fault test: $name did not stop on SIGINT" >&2; unclean=1
    fi
    wait "${PID[$name]}" 2>/dev/null; local rc=$?
    [ "$name" = lcm-logger ] || [ $rc -eq 0 ] || { echo "fault test: $name exited $rc" >&2; unclean=1; }
  done
  event end bed
  CPOBU_BUILD_DIR=$BLD "$PY" "$SRC/test/obu/faults/check_faults.py" "$OUT" "$@"
  local chk=$?
  if [ $chk -ne 0 ] || [ $unclean -ne 0 ]; then
    for f in "$OUT"/logs/*.log; do echo "--- $(basename "$f") (tail)"; tail -4 "$f"; done
    echo "fault test: run kept in $OUT"
    exit 1
  fi
  [ "$KEEP" = 1 ] && echo "run kept in $OUT" || rm -rf "$OUT"
  exit 0
}
trap 'for p in "${PID[@]}"; do kill -KILL "$p" 2>/dev/null; done' EXIT
