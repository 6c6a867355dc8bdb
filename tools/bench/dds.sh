#!/usr/bin/env bash
# tools/bench/dds.sh: cp-dds-bridge benchmark. Two "hosts" (network
# namespaces joined by a veth pair, tools/dds_bridge/netns_pair.sh), an LCM
# publisher and a bridge on A, a bridge and an LCM subscriber on B; and, in
# the same run, plain LCM udpm with publisher and subscriber on one host
# (inside A). For fused_objects_t (64 objects, 5.9 kB encoded) and a
# frame-sized camera_frame_t (JPEG of --jpeg bytes, default 100000):
#   latency     LCM publish -> LCM receive at a paced rate, p50 / p99 / max
#               (the sender stamps CLOCK_MONOTONIC, shared by the namespaces)
#   throughput  paced steps (fused 1-8 kHz, frames 100-3200 Hz): offered and
#               received rate, losses; sustained = highest step with no loss
# Every number printed is measured in this run.
#
# usage: tools/bench/dds.sh [--quick] [--jpeg BYTES]
set -u
ROOT=${CPOBU_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
BUILD=${CPOBU_BUILD_DIR:-$ROOT/build}
BRIDGE=$BUILD/bin/cp-dds-bridge
PROBE=$BUILD/test/dds_probe
JPEG=100000 SCALE=1
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) SCALE=4 ;;
    --jpeg) JPEG=${2:?--jpeg needs a byte count}; shift ;;
    -h|--help) sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "dds.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
[ -x "$BRIDGE" ] && [ -x "$PROBE" ] || { echo "dds.sh: build first ($BRIDGE, $PROBE)" >&2; exit 2; }
. "$ROOT/tools/dds_bridge/netns_pair.sh"
WORK=$(mktemp -d /tmp/cpb-bench.XXXXXX)
cleanup() {
  for ns in "$NSA" "$NSB"; do for p in $(ip netns pids "$ns" 2>/dev/null); do kill "$p" 2>/dev/null; done; done
  sleep 0.2
  for ns in "$NSA" "$NSB"; do for p in $(ip netns pids "$ns" 2>/dev/null); do kill -9 "$p" 2>/dev/null; done; done
  pair_down; rm -rf "$WORK"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
pair_up "$WORK"

URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
# The plain-LCM baseline uses another port, so the idle bridges' sockets
# never see (or spend CPU on) its traffic.
URL_LCM='udpm://239.255.76.67:7668?ttl=0&recv_buf_size=4194304'
route() { printf '[route]\nchannel = %s\ntopic = %s\ntype = %s\ndirection = %s\nhistory = 64\n\n' "$@"; }
{ route FUSED_1 rt/cpobu/veh1/fused_objects fused_objects lcm_to_dds
  route CAM_1   rt/cpobu/veh1/camera_frame  camera_frame  lcm_to_dds; } > "$WORK/routes-a.conf"
{ route FUSED_1 rt/cpobu/veh1/fused_objects fused_objects dds_to_lcm
  route CAM_1   rt/cpobu/veh1/camera_frame  camera_frame  dds_to_lcm; } > "$WORK/routes-b.conf"
in_a "$BRIDGE" --set routes="$WORK/routes-a.conf" --set lcm_url="$URL" --set status_channel= > "$WORK/bridge-a.log" 2>&1 &
in_b "$BRIDGE" --set routes="$WORK/routes-b.conf" --set lcm_url="$URL" --set status_channel= > "$WORK/bridge-b.log" 2>&1 &
for i in $(seq 1 150); do
  [ "$(grep -c 'matched 1 remote' "$WORK/bridge-a.log")" -ge 2 ] && break; sleep 0.1
done
[ "$(grep -c 'matched 1 remote' "$WORK/bridge-a.log")" -ge 2 ] || { cat "$WORK"/bridge-*.log; echo "dds.sh: bridges did not match" >&2; exit 1; }

# run PATH(bridge|lcm) KIND TYPE CHANNEL COUNT RATE -> one result line:
# path, kind, type, then the publisher's and the subscriber's own lines.
run() {
  local path=$1 kind=$2 type=$3 ch=$4 count=$5 rate=$6 subns url
  if [ "$path" = bridge ]; then subns=in_b url=$URL; else subns=in_a url=$URL_LCM; fi
  "$subns" "$PROBE" sub "$type" "$ch" "$count" 60 --stamp --jpeg "$JPEG" --linger 200 --idle 1500 \
    --url "$url" > "$WORK/sub.out" 2>&1 &
  local sp=$!
  sleep 0.5
  in_a "$PROBE" pub "$type" "$ch" "$count" "$rate" --stamp --jpeg "$JPEG" --url "$url" > "$WORK/pub.out" 2>&1
  wait "$sp"
  local pl sl
  pl=$(tail -1 "$WORK/pub.out" | sed 's/^probe-pub [^ ]* type=[^ ]* //')
  sl=$(tail -1 "$WORK/sub.out" | sed 's/^probe [^ ]* type=[^ ]* //')
  printf '%-6s %-10s %-13s offered: %s | received: %s\n' "$path" "$kind" "$type" "$pl" "$sl" | tee -a "$WORK/results"
}
NF=$((2000 / SCALE)) NC=$((300 / SCALE)) SWEEP_S=$((SCALE > 1 ? 1 : 2))
echo "dds bench: $(date -u +%FT%TZ), $(nproc) cores (shared, loaded machine), jpeg=$JPEG bytes"
echo "latency: fused_objects ${NF} at 200 Hz, camera_frame ${NC} at 30 Hz; throughput: paced rate steps of ${SWEEP_S} s"
# Each measurement runs the bridge path and the plain-LCM path back to back,
# so both see about the same load on a shared machine.
both() { run bridge "$@"; run lcm "$@"; }
both latency fused_objects FUSED_1 "$NF" 200
both latency camera_frame  CAM_1   "$NC" 30
for rate in 1000 2000 4000 8000; do
  both rate="$rate" fused_objects FUSED_1 $((rate * SWEEP_S)) "$rate"
done
for rate in 100 200 400 800 1600 3200; do
  both rate="$rate" camera_frame CAM_1 $((rate * SWEEP_S)) "$rate"
done
# Sustained throughput: the highest paced step at which every message arrived.
echo "sustained (highest step with every message delivered, received rate):"
awk '$2 ~ /^rate=/ {
       key = $1 " " $3; split($2, r, "="); ok = ($0 ~ / OK$/);
       match($0, /received: .*rate_hz=[0-9.]+/); s = substr($0, RSTART, RLENGTH); sub(/.*rate_hz=/, "", s);
       match($0, /mbit_s=[0-9.]+ (OK|FAIL)$/); m = substr($0, RSTART, RLENGTH); sub(/mbit_s=/, "", m); sub(/ .*/, "", m);
       if (ok && r[2] + 0 > best[key] + 0) { best[key] = r[2]; rate[key] = s; mb[key] = m }
       if (!(key in best)) best[key] = 0 }
     END { for (k in best)
             if (best[k] > 0) printf "  %-22s step %s Hz: received %s msg/s, %s Mbit/s\n", k, best[k], rate[k], mb[k]
             else printf "  %-22s no step delivered every message\n", k }' "$WORK/results" | sort
for p in $(ip netns pids "$NSA") $(ip netns pids "$NSB"); do kill -TERM "$p" 2>/dev/null; done
sleep 0.5
# Where the bridge path lost messages: A's LCM socket (sent - lcm_to_dds on A)
# or the DDS hop (lcm_to_dds on A - dds_to_lcm on B; KEEP_LAST histories
# replace samples silently), the rest on B's LCM socket.
SENT=$(awk '$1 == "bridge" { for (i = 1; i <= NF; i++) if ($i ~ /^sent=/) { sub(/sent=/, "", $i); s += $i } } END { print s + 0 }' "$WORK/results")
echo "bridge path: publishers sent $SENT"
echo "bridge A: $(grep -o 'lcm_to_dds=.*' "$WORK/bridge-a.log" | tail -1)"
echo "bridge B: $(grep -o 'lcm_to_dds=.*' "$WORK/bridge-b.log" | tail -1)"
