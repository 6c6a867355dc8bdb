#!/usr/bin/env bash
# two_hosts.sh: two "hosts" on one machine (netns_pair.sh), each with its own
# LCM bus and a cp-dds-bridge; LCM publishers on either side, subscribers on
# the other. Checks that every message of every route arrives once, in order,
# byte-identical, in both directions; that no injected message loops back
# (the "both" routes, and sender-side subscribers that would see echoes);
# that the bridges' final counters are exact; and that an independent DDS
# client (PyPI cyclonedds + idlc's Python backend, IDL only) reads two topics
# (fused objects, and camera frames with their JPEG sequence).
# Bounded: about 5 s (at most ~60 s when things fail). CPOBU_KEEP_WORK=1 keeps
# the logs.
set -u
ROOT=${CPOBU_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
BUILD=${CPOBU_BUILD_DIR:-$ROOT/build}
BRIDGE=$BUILD/bin/cp-dds-bridge
PROBE=$BUILD/test/dds_probe
VENV=${CPOBU_HOME:-$HOME/.cache/cpobu}/venv-dds
IDL=$ROOT/tools/dds_bridge/idl/cpobu_msgs.idl
. "$ROOT/tools/dds_bridge/netns_pair.sh"
[ -x "$BRIDGE" ] && [ -x "$PROBE" ] || { echo "two_hosts: build first ($BRIDGE, $PROBE)" >&2; exit 2; }
[ -x "$VENV/bin/python" ] || { echo "two_hosts: independent DDS client missing: $VENV (run tools/setup.sh)" >&2; exit 2; }

WORK=$(mktemp -d /tmp/cpb-two-hosts.XXXXXX)
cleanup() {
  for ns in "$NSA" "$NSB"; do
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill "$p" 2>/dev/null; done
  done
  sleep 0.2
  for ns in "$NSA" "$NSB"; do
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -9 "$p" 2>/dev/null; done
  done
  pair_down
  if [ "${CPOBU_KEEP_WORK:-0}" = 1 ]; then echo "two_hosts: logs kept in $WORK"; else rm -rf "$WORK"; fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM
pair_up "$WORK"
FAILS=0
fail() { echo "two_hosts: FAIL: $*"; FAILS=$((FAILS + 1)); }

# route CHANNEL TOPIC TYPE DIRECTION [HISTORY]
route() { printf '[route]\nchannel = %s\ntopic = %s\ntype = %s\ndirection = %s\nhistory = %s\n\n' "$1" "$2" "$3" "$4" "${5:-64}"; }
# Host A: the ego (veh1) side; host B: helper veh2 plus a monitoring host.
{ route FUSED_1      rt/cpobu/veh1/fused_objects fused_objects both
  route CAM_1        rt/cpobu/veh1/camera_frame  camera_frame  lcm_to_dds 8
  route EGO_CYCLE_1  rt/cpobu/veh1/ego_cycle     ego_cycle     both
  route LINK_STATS   rt/cpobu/link_stats         link_stats    lcm_to_dds
  route VEH_STATE_2  rt/cpobu/veh2/vehicle_state vehicle_state both
  route DETECTIONS_2 rt/cpobu/veh2/detections    detections    dds_to_lcm
  route GRANT_2      rt/cpobu/veh2/grant         grant         dds_to_lcm; } > "$WORK/routes-a.conf"
{ route FUSED_1      rt/cpobu/veh1/fused_objects fused_objects both
  route CAM_1        rt/cpobu/veh1/camera_frame  camera_frame  dds_to_lcm 8
  route EGO_CYCLE_1  rt/cpobu/veh1/ego_cycle     ego_cycle     both
  route LINK_STATS   rt/cpobu/link_stats         link_stats    dds_to_lcm
  route VEH_STATE_2  rt/cpobu/veh2/vehicle_state vehicle_state both
  route DETECTIONS_2 rt/cpobu/veh2/detections    detections    lcm_to_dds
  route GRANT_2      rt/cpobu/veh2/grant         grant         lcm_to_dds; } > "$WORK/routes-b.conf"

# Independent client's types, from the IDL alone.
IDLPY=$("$VENV/bin/python" -m cyclonedds.__idlc__) || { echo "two_hosts: cyclonedds idlc plugin not found" >&2; exit 2; }
mkdir -p "$WORK/idlpy"
# (idlc's Python backend writes the package into the working directory.)
(cd "$WORK/idlpy" && idlc -l "$IDLPY" -Wno-implicit-extensibility "$IDL") || { echo "two_hosts: idlc -l py failed" >&2; exit 2; }

URL='udpm://239.255.76.67:7667?ttl=0'
in_a "$BRIDGE" --set routes="$WORK/routes-a.conf" --set lcm_url="$URL" > "$WORK/bridge-a.log" 2>&1 &
in_b "$BRIDGE" --set routes="$WORK/routes-b.conf" --set lcm_url="$URL" > "$WORK/bridge-b.log" 2>&1 &

# Wait until every writer of each bridge matched its remote reader (5 each).
for i in $(seq 1 150); do
  ma=$(grep -c 'matched 1 remote' "$WORK/bridge-a.log"); mb=$(grep -c 'matched 1 remote' "$WORK/bridge-b.log")
  [ "$ma" -ge 5 ] && [ "$mb" -ge 5 ] && break
  sleep 0.1
done
[ "$ma" -ge 5 ] && [ "$mb" -ge 5 ] || { cat "$WORK"/bridge-*.log; fail "bridges did not discover each other in 15 s (A $ma/5, B $mb/5)"; exit 1; }
echo "two_hosts: bridges matched (A $ma writers, B $mb writers)"

# sub HOST NAME TYPE CHANNEL COUNT / pub HOST TYPE CHANNEL COUNT RATE
sub() { local h=$1 n=$2; shift 2; "in_$h" "$PROBE" sub "$@" 20 --seed 7 --url "$URL" > "$WORK/sub-$n.out" 2>&1 & }
pub() { local h=$1; shift; "in_$h" "$PROBE" pub "$@" --seed 7 --url "$URL" > /dev/null 2>&1 & }
sub b fused        fused_objects FUSED_1      100
sub b cam          camera_frame  CAM_1        20
sub b ego          ego_cycle     EGO_CYCLE_1  50
sub b links        link_stats    LINK_STATS   20
sub a vstate       vehicle_state VEH_STATE_2  100
sub a dets         detections    DETECTIONS_2 50
sub a grant        grant         GRANT_2      20
# Sender-side listeners on the "both" channels: a loop would show as duplicates.
sub a fused-echo   fused_objects FUSED_1      100
sub b vstate-echo  vehicle_state VEH_STATE_2  100
in_b "$VENV/bin/python" "$ROOT/test/dds/dds_read.py" "$WORK/idlpy" rt/cpobu/veh1/fused_objects FusedObjects_ 100 20 \
  > "$WORK/indep-fused.out" 2>&1 &
in_b "$VENV/bin/python" "$ROOT/test/dds/dds_read.py" "$WORK/idlpy" rt/cpobu/veh1/camera_frame CameraFrame_ 20 20 \
  > "$WORK/indep-cam.out" 2>&1 &
for f in "$WORK/indep-fused.out" "$WORK/indep-cam.out"; do
  for i in $(seq 1 100); do grep -q ready "$f" 2>/dev/null && break; sleep 0.1; done
  grep -q ready "$f" || fail "independent DDS reader did not start: $(cat "$f")"
done
sleep 1  # the reader's discovery by bridge A's writer (volatile durability)

pub a fused_objects FUSED_1      100 100
pub a camera_frame  CAM_1        20  20
pub a ego_cycle     EGO_CYCLE_1  50  50
pub a link_stats    LINK_STATS   20  20
pub b vehicle_state VEH_STATE_2  100 100
pub b detections    DETECTIONS_2 50  50
pub b grant         GRANT_2      20  20
wait_subs() {
  for i in $(seq 1 250); do
    local n=0
    for f in "$WORK"/sub-*.out "$WORK"/indep-*.out; do grep -qE ' (OK|FAIL)$' "$f" && n=$((n + 1)); done
    [ "$n" -ge 11 ] && return 0
    sleep 0.1
  done
  return 1
}
wait_subs || fail "not every subscriber finished within 25 s"
for f in "$WORK"/sub-*.out "$WORK"/indep-*.out; do
  line=$(tail -1 "$f")
  echo "  $line"
  case "$line" in *" OK") ;; *) fail "$(basename "$f" .out): $line";; esac
done

# Stop the bridges (SIGTERM, clean shutdown) and check their final counters.
for p in $(ip netns pids "$NSA") $(ip netns pids "$NSB"); do kill -TERM "$p" 2>/dev/null; done
for i in $(seq 1 50); do
  grep -q stopping "$WORK/bridge-a.log" && grep -q stopping "$WORK/bridge-b.log" && break; sleep 0.1
done
expect() { # LOG EXPECTED-COUNTERS
  local got; got=$(grep -o 'lcm_to_dds=.*' "$1" | tail -1)
  [ "$got" = "$2" ] && echo "  $(basename "$1" .log): $got" || fail "$(basename "$1" .log) counters '$got', expected '$2'"
}
# A sends 100+20+50+20 and receives 100+50+20; its 100 VEH_STATE_2 injections echo back and are held.
expect "$WORK/bridge-a.log" "lcm_to_dds=190 dds_to_lcm=170 dropped=0 conversion_errors=0 deadline_missed=0 loops_suppressed=100"
# B: the mirror; its FUSED_1 and EGO_CYCLE_1 injections (150) are "both" routes.
expect "$WORK/bridge-b.log" "lcm_to_dds=170 dds_to_lcm=190 dropped=0 conversion_errors=0 deadline_missed=0 loops_suppressed=150"
grep -q 'stopping (signal 15)' "$WORK/bridge-a.log" && grep -q 'stopping (signal 15)' "$WORK/bridge-b.log" \
  || fail "a bridge did not shut down cleanly on SIGTERM"
if [ "$FAILS" -ne 0 ]; then
  echo "--- bridge A"; cat "$WORK/bridge-a.log"; echo "--- bridge B"; cat "$WORK/bridge-b.log"
  echo "two_hosts: $FAILS check(s) failed"; exit 1
fi
echo "two_hosts: all routes carried every message once, in order, identical, both directions; independent reader OK"
