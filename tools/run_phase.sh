#!/usr/bin/env bash
# run_phase.sh: one live run of the whole system, inside tools/netns.sh:
# lcm-logger, cp-chemu, cp-world, one cp-obu per vehicle of the scenario (the
# ego and its volunteers), cp-detect on the ego. Runs for a stated time with a
# progress line, stops every daemon with SIGINT (in reverse start order) and
# reports which ones did not exit cleanly. A daemon that dies is named on the
# terminal with its exit status and the last lines of its own log. tools/demo.sh
# runs it once per phase; the scenario test runs it once.
#
# exit status: 0 clean; 1 a daemon did not stop cleanly; 10 a daemon died during
# start-up (the phase never ran); 11 a daemon died mid-run. DIR/failure.txt
# names the daemon, when and why; DIR/pids.txt lists each daemon's pid.
#
# usage: tools/run_phase.sh --out DIR [--duration S] [--scenario FILE] [--seed N]
#          [--channel emulated|perfect] [--algo auto|ga|exact|random|nearest|farthest|slowest]
#          [--no-detect] [--obu-set KEY=VALUE]... [--chemu-set KEY=VALUE]...
#          [--detect-set KEY=VALUE]... [--world-set KEY=VALUE]... [--rss-every S]
#          [--security on|off] [--share frames|objects] [--objects-hz HZ] [--quiet]
#   --security   signed over-the-air messages (docs/security.md; default off,
#                tools/demo.sh turns it on): tools/sec_keys.sh makes the
#                scenario's keys in DIR/keys
#   --rss-every  sample every daemon's resident memory each S seconds into
#                DIR/rss.csv (seconds, daemon, VmRSS kB)
#   --share      what granted helpers send (docs/object_lists.md): frames
#                (default) or objects, their own perception as object lists;
#                with objects every helper gets its own cp-detect node (all in
#                one process, log cp-detect.helpers) publishing OBJECTS_<id>, on the horizon band,
#                at most --objects-hz frames a second each (default 1: ten
#                helpers' detectors share this machine's two cores)
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN=${CPOBU_BUILD_DIR:-$ROOT/build}/bin
OUT="" DURATION=30 SCENARIO=$ROOT/tools/scenarios/paper_foggy.json SEED=1 CHANNEL=emulated ALGO=ga
DETECT=1 QUIET=0 RSS_EVERY=0 SECURITY=off SHARE=frames OBJECTS_HZ=1 LOW_CAMERA_HZ=1
OBU_SETS=() CHEMU_SETS=() DETECT_SETS=() WORLD_SETS=()
die() { echo "run_phase.sh: $*" >&2; exit 2; }
need() { [ $# -ge 2 ] || die "$1 needs a value"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --out) need "$@"; OUT=$2; shift 2 ;;
    --duration) need "$@"; DURATION=$2; shift 2 ;;
    --scenario) need "$@"; SCENARIO=$2; shift 2 ;;
    --seed) need "$@"; SEED=$2; shift 2 ;;
    --channel) need "$@"; CHANNEL=$2; shift 2 ;;
    --algo) need "$@"; ALGO=$2; shift 2 ;;
    --no-detect) DETECT=0; shift ;;
    --obu-set) need "$@"; OBU_SETS+=(--set "$2"); shift 2 ;;
    --chemu-set) need "$@"; CHEMU_SETS+=(--set "$2"); shift 2 ;;
    --detect-set) need "$@"; DETECT_SETS+=(--set "$2"); shift 2 ;;
    --world-set) need "$@"; WORLD_SETS+=(--set "$2"); shift 2 ;;
    --quiet) QUIET=1; shift ;;
    --rss-every) need "$@"; RSS_EVERY=$2; shift 2 ;;
    --security) need "$@"; SECURITY=$2; shift 2 ;;
    --share) need "$@"; SHARE=$2; shift 2 ;;
    --objects-hz) need "$@"; OBJECTS_HZ=$2; shift 2 ;;
    -h|--help) sed -n '2,/^[^#]/{/^#/p}' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
[ -n "$OUT" ] || die "--out DIR is required"
[[ "$DURATION" =~ ^[0-9]+$ ]] && [ "$DURATION" -ge 1 ] || die "--duration must be a whole number of seconds >= 1"
[[ "$SEED" =~ ^[0-9]+$ ]] || die "--seed must be a non-negative integer"
[[ "$RSS_EVERY" =~ ^[0-9]+$ ]] || die "--rss-every must be a whole number of seconds"
[ -f "$SCENARIO" ] || die "no such scenario file: $SCENARIO"
case "$CHANNEL" in emulated|perfect) ;; *) die "--channel must be emulated or perfect" ;; esac
case "$SECURITY" in on|off) ;; *) die "--security must be on or off" ;; esac
case "$SHARE" in frames|objects) ;; *) die "--share must be frames or objects" ;; esac
[[ "$OBJECTS_HZ" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--objects-hz must be a number of frames per second"
[ "$SHARE" = objects ] && [ $DETECT = 0 ] && die "--share objects needs cp-detect (not --no-detect)"
case "$ALGO" in auto|ga|exact|greedy|random|nearest|farthest|slowest) ;; *) die "--algo: unknown algorithm '$ALGO'" ;; esac
[ "${CPOBU_NETNS:-}" = 1 ] || die "must run inside tools/netns.sh (LCM multicast stays on a private loopback)"
for b in cp-world cp-chemu cp-obu; do [ -x "$BIN/$b" ] || die "$BIN/$b missing: build first"; done
[ $DETECT = 0 ] || [ -x "$BIN/cp-detect" ] || die "$BIN/cp-detect missing: build first"

mkdir -p "$OUT/logs" "$OUT/instances" || die "cannot create $OUT"
say() { [ $QUIET = 1 ] || echo "$@"; }

# Vehicles and roles come from the scenario: every vehicle with role ego or
# helper gets an OBU.
PY=${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python
mapfile -t OBUS < <("$PY" - "$SCENARIO" <<'PYEOF'
import json, sys
sc = json.load(open(sys.argv[1]))
for v in sc.get("vehicles", []):
    if v.get("role") in ("ego", "helper"):
        print(v["id"], v["role"])
PYEOF
)
[ ${#OBUS[@]} -ge 2 ] || die "scenario $SCENARIO has no ego and helpers"
EGO=""
for l in "${OBUS[@]}"; do set -- $l; [ "$2" = ego ] && EGO=$1; done
[ -n "$EGO" ] || die "scenario $SCENARIO has no vehicle with role ego"
if [ "$SECURITY" = on ]; then   # every OBU's key and certificate, from the project CA of this run
  KEYS=$("$ROOT/tools/sec_keys.sh" --scenario "$SCENARIO" --out "$OUT/keys") || die "tools/sec_keys.sh failed"
  OBU_SETS=(--set sec_enable=true --set "sec_dir=$KEYS" "${OBU_SETS[@]}")
fi

PIDS=() NAMES=()
declare -A REAPED=()   # pid -> exit status of a daemon that died by itself
start() { # name cmd...
  local name=$1; shift
  "$@" >"$OUT/logs/$name.log" 2>&1 &
  PIDS+=($!); NAMES+=("$name")
  echo "$name $!" >>"$OUT/pids.txt"
}
why() { # exit status -> words
  if [ "$1" -gt 128 ]; then echo "killed by signal SIG$(kill -l $(($1 - 128)) 2>/dev/null || echo $(($1 - 128)))"
  else echo "exited with $1"; fi
}
# The daemon's own last words: the last lines of its log, indented.
log_tail() { # name
  local f="$OUT/logs/$1.log"
  if [ -s "$f" ]; then grep -v "^[[:space:]]*$" "$f" | tail -n 8 | sed "s/^/    /"
  else echo "    (its log $f is empty)"; fi
}
# Reap every daemon that is gone; print who, when and why.
reap_dead() { # phase-word (start-up|mid-run) seconds
  local found=0
  for ((i=0; i<${#PIDS[@]}; i++)); do
    local pid=${PIDS[$i]} name=${NAMES[$i]}
    [ -n "${REAPED[$pid]:-}" ] && continue
    kill -0 "$pid" 2>/dev/null && continue
    wait "$pid"; local rc=$?
    REAPED[$pid]=$rc; found=1
    echo "$1 $name $rc $2" >>"$OUT/failure.txt"
    echo "run_phase.sh: $name $(why $rc) during $1 (t = $2 s); its log ($OUT/logs/$name.log) ends:" >&2
    log_tail "$name" >&2
  done
  return $found
}
stop_all() {
  local unclean=0
  for ((i=${#PIDS[@]}-1; i>=0; i--)); do
    local pid=${PIDS[$i]} name=${NAMES[$i]}
    if [ -n "${REAPED[$pid]:-}" ]; then
      echo "$name ${REAPED[$pid]}" >>"$OUT/exit_status.txt"; unclean=$((unclean+1)); continue
    fi
    kill -INT "$pid" 2>/dev/null
    local t=0
    while kill -0 "$pid" 2>/dev/null && [ $t -lt 100 ]; do sleep 0.1; t=$((t+1)); done
    if kill -0 "$pid" 2>/dev/null; then
      kill -KILL "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
      echo "run_phase.sh: $name did not stop within 10 s (killed)" >&2; unclean=$((unclean+1))
      echo "$name killed" >>"$OUT/exit_status.txt"
      continue
    fi
    wait "$pid"; local rc=$?
    echo "$name $rc" >>"$OUT/exit_status.txt"
    if [ $rc -ne 0 ]; then echo "run_phase.sh: $name exited with $rc (log: $OUT/logs/$name.log)" >&2; unclean=$((unclean+1)); fi
  done
  return $unclean
}
trap 'stop_all; exit 130' INT TERM
: >"$OUT/exit_status.txt"; : >"$OUT/pids.txt"; rm -f "$OUT/failure.txt"

# Bulk camera frames of non-ego vehicles stay out of the log (they are large
# and only the helper frames that crossed the air matter); everything else is kept.
start lcm-logger lcm-logger -f -q -c "^(?!CAM_(?!${EGO}\$)).*" "$OUT/run.lcmlog"
# The emulator's 1 ms subframe clock runs SCHED_FIFO: on a loaded 2-core
# machine normal scheduling slipped 26 % of its subframes (10-minute run),
# priority 20 slipped 0.5 %. It sleeps between subframes, so it does not
# starve the others. A --chemu-set later on the line overrides it.
# The OBUs' packet delay budget: their SPS windows end 25 ms after new data
# and resources are reselected when new data arrives, so a helper's frame,
# sent as a burst at its capture, finds its reservations right after it
# (channel_emu/README.md).
CHEMU_ARGS=(--seed "$SEED" --set rt_priority=20 --set obu_pdb_ms=25 "${CHEMU_SETS[@]}")
[ "$CHANNEL" = perfect ] && CHEMU_ARGS+=(--perfect)
start cp-chemu "$BIN/cp-chemu" "${CHEMU_ARGS[@]}"
[ $DETECT = 1 ] && start cp-detect "$BIN/cp-detect" --ego-id "$EGO" "${DETECT_SETS[@]}"
if [ "$SHARE" = objects ]; then
  # Each helper's own perception: a cp-detect node on its own camera, on
  # the horizon band (the real-time path, detector/README.md: 44 ms a frame
  # on one thread against 102 for the whole frame), at most OBJECTS_HZ
  # frames a second, its lists on OBJECTS_<id>. On this one machine all of
  # them live in one process on one thread (cp-detect.helpers): ten
  # processes each took the multicast traffic again, and with the whole
  # frame at 5 Hz they held 0.97 of the two cores and their lists left
  # 1.8 s after the capture.
  OBU_SETS+=(--set share=objects)
  LOW_CAMERA_HZ=0.2
  ids=""
  for l in "${OBUS[@]}"; do set -- $l; [ "$2" = helper ] && ids="$ids${ids:+,}$1"; done
  start cp-detect.helpers "$BIN/cp-detect" --ego-id "$ids" "${DETECT_SETS[@]}" --set publish_objects=true \
    --set "own_max_hz=$OBJECTS_HZ" --set threads=1 --set band=true
fi
sleep 0.5
for l in "${OBUS[@]}"; do
  set -- $l
  extra=()
  [ "$2" = ego ] && extra=(--set "algo=$ALGO" --set "instance_dir=$OUT/instances")
  start "cp-obu.$1" "$BIN/cp-obu" --id "$1" --role "$2" --set "seed=$SEED" "${OBU_SETS[@]}" "${extra[@]}"
done
sleep 0.3
# The cameras that matter (the ego's and its granted helpers') at the
# scenario's camera rate, the others at 1 Hz (cp-world logs which); with
# helpers sharing objects at 0.2 Hz, since each of those frames costs a
# detection too (only a granted helper's perception is sent).
start cp-world "$BIN/cp-world" --scenario "$SCENARIO" --live --seed "$SEED" --duration $((DURATION + 60)) \
  --set "low_camera_hz=$LOW_CAMERA_HZ" "${WORLD_SETS[@]}"

# Start-up: over when every daemon has said its first line (each logs one
# when it is up, or its error and exits) or died; a loaded machine can take
# seconds to start cp-world. A daemon that is gone by then never started.
STARTUP_MAX_S=60
for ((w=0; w<STARTUP_MAX_S*5; w++)); do
  waiting=0
  for ((i=0; i<${#PIDS[@]}; i++)); do
    [ "${NAMES[$i]}" = lcm-logger ] && continue        # silent until it stops
    [ -s "$OUT/logs/${NAMES[$i]}.log" ] || ! kill -0 "${PIDS[$i]}" 2>/dev/null || waiting=1
  done
  [ $waiting = 0 ] && break
  sleep 0.2
done
sleep 0.5
if ! reap_dead start-up 0; then
  echo "run_phase.sh: the run did not start; stopping the other daemons" >&2
  stop_all >/dev/null 2>&1
  trap - INT TERM
  exit 10
fi

say "run: $((${#OBUS[@]})) OBUs (ego $EGO), channel $CHANNEL, selection $ALGO, helpers share $SHARE, ${DURATION} s -> $OUT"
sample_rss() { # seconds
  for ((i=0; i<${#PIDS[@]}; i++)); do
    local kb; kb=$(awk '/^VmRSS:/ {print $2}' "/proc/${PIDS[$i]}/status" 2>/dev/null) || continue
    [ -n "$kb" ] && echo "$1,${NAMES[$i]},$kb" >>"$OUT/rss.csv"
  done
}
[ "$RSS_EVERY" -gt 0 ] && echo "seconds,daemon,rss_kb" >"$OUT/rss.csv"
# CPU seconds (user + system) per daemon since it started, at the end of the
# run, before the stop: DIR/cpu.csv (daemon, cpu_s, run_s).
CLK_TCK=$(getconf CLK_TCK)
sample_cpu() { # run seconds
  local run_s=$1
  echo "daemon,cpu_s,run_s" >"$OUT/cpu.csv"
  for ((i=0; i<${#PIDS[@]}; i++)); do
    local st; st=$(cat "/proc/${PIDS[$i]}/stat" 2>/dev/null) || continue
    st=${st##*) }     # the fields after the command name
    set -- $st        # utime and stime are fields 14 and 15 of stat, 12 and 13 here
    echo "${NAMES[$i]},$(awk -v u="${12}" -v s="${13}" -v hz="$CLK_TCK" 'BEGIN {printf "%.2f", (u + s) / hz}'),$run_s" >>"$OUT/cpu.csv"
  done
}
dead=0 t=0 last_rss=0
START=$SECONDS      # the run's length counts from the end of start-up
while [ $((SECONDS - START)) -lt "$DURATION" ]; do
  sleep 1
  t=$((SECONDS - START))
  if [ "$RSS_EVERY" -gt 0 ] && [ $((t - last_rss)) -ge "$RSS_EVERY" ]; then sample_rss "$t"; last_rss=$t; fi
  reap_dead mid-run "$t" 2>"$OUT/.dead.txt" || { dead=1; [ $QUIET = 1 ] || [ ! -t 1 ] || echo; cat "$OUT/.dead.txt" >&2; }
  rm -f "$OUT/.dead.txt"
  if [ $QUIET = 0 ]; then
    if [ -t 1 ]; then printf '\r  t = %3d / %d s' "$t" "$DURATION"
    elif [ $((t % 10)) = 0 ]; then echo "  t = $t / $DURATION s"; fi
  fi
  [ $dead = 1 ] && break
done
[ $QUIET = 1 ] || [ ! -t 1 ] || echo
if [ $dead = 1 ]; then echo "run_phase.sh: the run ended early at t = $t of $DURATION s because a daemon died (above)" >&2; fi
sample_cpu $((SECONDS - START))
stop_all; unclean=$?
trap - INT TERM
[ $dead = 1 ] && exit 11
[ $unclean = 0 ]
