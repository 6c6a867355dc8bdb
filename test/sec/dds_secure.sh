#!/usr/bin/env bash
# dds_secure.sh: cp-dds-bridge with DDS Security (Debian Cyclone DDS 0.10.2
# plugins) between two "hosts" (tools/dds_bridge/netns_pair.sh), with
# credentials from tools/dds_bridge/dds_security.sh. Checks that
#   - two authenticated bridges with permissions carry every message (host A
#     publishes FUSED_1, host B receives all of them, in order, identical);
#   - a bridge without credentials on host B receives nothing (it cannot
#     join: unauthenticated participants are not allowed);
#   - an authenticated bridge whose permissions do not allow the topic is
#     refused the topic by its own access control plugin and receives
#     nothing (a participant that skipped that local check would still meet
#     host A's check of the remote reader's permissions: read access control
#     is on in config/security/governance.xml).
# Bounded: about 10 s.
set -u
ROOT=${CPOBU_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
BUILD=${CPOBU_BUILD_DIR:-$ROOT/build}
BRIDGE=$BUILD/bin/cp-dds-bridge
PROBE=$BUILD/test/dds_probe
. "$ROOT/tools/dds_bridge/netns_pair.sh"
[ -x "$BRIDGE" ] && [ -x "$PROBE" ] || { echo "dds_secure: build first ($BRIDGE, $PROBE)" >&2; exit 2; }
WORK=$(mktemp -d /tmp/cpb-dds-secure.XXXXXX)
cleanup() {
  for ns in "$NSA" "$NSB"; do for p in $(ip netns pids "$ns" 2>/dev/null); do kill "$p" 2>/dev/null; done; done
  sleep 0.2
  for ns in "$NSA" "$NSB"; do for p in $(ip netns pids "$ns" 2>/dev/null); do kill -9 "$p" 2>/dev/null; done; done
  pair_down
  if [ "${CPOBU_KEEP_WORK:-0}" = 1 ]; then echo "dds_secure: logs kept in $WORK"; else rm -rf "$WORK"; fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM
pair_up "$WORK"
FAILS=0
fail() { echo "dds_secure: FAIL: $*"; FAILS=$((FAILS + 1)); }

"$ROOT/tools/dds_bridge/dds_security.sh" --out "$WORK/creds" --days 2 \
  --allow 'denied_host:rt/cpobu/veh9/*:rt/cpobu/veh9/*' ego_host helper_host denied_host >/dev/null \
  || { echo "dds_secure: credentials failed" >&2; exit 1; }
route() { printf '[route]\nchannel = FUSED_1\ntopic = rt/cpobu/veh1/fused_objects\ntype = fused_objects\ndirection = %s\nhistory = 64\n' "$1"; }
route lcm_to_dds > "$WORK/out.routes"
route dds_to_lcm > "$WORK/in.routes"
# Each receiver has its own LCM bus (port) on host B, so each subscriber sees one bridge.
U_A='udpm://239.255.76.67:7667?ttl=0' U_OK='udpm://239.255.76.67:7671?ttl=0'
U_PLAIN='udpm://239.255.76.67:7672?ttl=0' U_DENIED='udpm://239.255.76.67:7673?ttl=0'
sec() { echo "file://$WORK/cyclone-$1.xml,file://$WORK/creds/$2.xml"; }
in_a env CYCLONEDDS_URI="$(sec a ego_host)" "$BRIDGE" --set routes="$WORK/out.routes" --set lcm_url="$U_A" \
  --set log_level=info > "$WORK/bridge-a.log" 2>&1 &
in_b env CYCLONEDDS_URI="$(sec b helper_host)" "$BRIDGE" --set routes="$WORK/in.routes" --set lcm_url="$U_OK" \
  --set status_channel= > "$WORK/bridge-ok.log" 2>&1 &
in_b "$BRIDGE" --set routes="$WORK/in.routes" --set lcm_url="$U_PLAIN" --set status_channel= > "$WORK/bridge-plain.log" 2>&1 &
in_b env CYCLONEDDS_URI="$(sec b denied_host)" "$BRIDGE" --set routes="$WORK/in.routes" --set lcm_url="$U_DENIED" \
  --set status_channel= > "$WORK/bridge-denied.log" 2>&1 &

# Authentication and the key exchange take a few round trips: wait for the match.
for i in $(seq 1 200); do grep -q 'matched 1 remote' "$WORK/bridge-a.log" && break; sleep 0.1; done
grep -q 'matched 1 remote' "$WORK/bridge-a.log" || fail "the secure bridges did not match in 20 s"
sleep 1
N=100
in_b "$PROBE" sub fused_objects FUSED_1 $N 15 --seed 7 --url "$U_OK" > "$WORK/sub-ok.out" 2>&1 &
in_b "$PROBE" sub fused_objects FUSED_1 $N 6 --seed 7 --idle 500 --url "$U_PLAIN" > "$WORK/sub-plain.out" 2>&1 &
in_b "$PROBE" sub fused_objects FUSED_1 $N 6 --seed 7 --idle 500 --url "$U_DENIED" > "$WORK/sub-denied.out" 2>&1 &
sleep 0.5
in_a "$PROBE" pub fused_objects FUSED_1 $N 100 --seed 7 --url "$U_A" > /dev/null 2>&1
wait_file() { for i in $(seq 1 200); do grep -q '^probe ' "$1" 2>/dev/null && return 0; sleep 0.1; done; return 1; }
for f in ok plain denied; do wait_file "$WORK/sub-$f.out" || fail "subscriber $f did not finish"; done
ok=$(tail -1 "$WORK/sub-ok.out"); plain=$(tail -1 "$WORK/sub-plain.out"); denied=$(tail -1 "$WORK/sub-denied.out")
echo "  authenticated, permitted: $ok"
echo "  no credentials:           $plain"
echo "  permissions deny topic:   $denied"
case "$ok" in *" OK") ;; *) fail "the permitted bridge did not get every message: $ok" ;; esac
case "$plain" in *"received=0 "*) ;; *) fail "a bridge without credentials received data: $plain" ;; esac
grep -q 'running: 1 route' "$WORK/bridge-plain.log" || fail "the bridge without credentials did not run, so its 0 proves nothing"
grep -q 'Not Allowed By Security' "$WORK/bridge-denied.log" || fail "the unpermitted bridge was not refused by access control"
case "$denied" in *"received=0 "*) ;; *) fail "a bridge without permission for the topic received data: $denied" ;; esac
if [ "$FAILS" -ne 0 ]; then
  for f in "$WORK"/bridge-*.log; do echo "--- $f"; tail -20 "$f"; done
  echo "dds_secure: $FAILS check(s) failed"; exit 1
fi
echo "dds_secure: DDS Security holds: authenticated and permitted bridge got $N/$N; unauthenticated and unpermitted got 0"
