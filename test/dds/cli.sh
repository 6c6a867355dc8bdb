#!/usr/bin/env bash
# cli.sh: cp-dds-bridge refuses bad input with one clear line and exit 2,
# naming the key; --help and --print-config work; the shipped example
# routes files are valid. Opens no socket (every case exits before LCM/DDS).
set -u
ROOT=${CPOBU_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
BUILD=${CPOBU_BUILD_DIR:-$ROOT/build}
B=$BUILD/bin/cp-dds-bridge
T=$(mktemp -d /tmp/cpb-cli.XXXXXX)
trap 'rm -rf "$T"' EXIT
pass=0 failn=0
# check WANT_RC NEEDLE ARGS...
check() {
  local want=$1 needle=$2; shift 2
  local out rc
  out=$("$B" "$@" 2>&1); rc=$?
  if [ "$rc" = "$want" ] && printf '%s' "$out" | grep -qF -- "$needle"; then pass=$((pass + 1))
  else failn=$((failn + 1)); echo "FAIL: cp-dds-bridge $* -> rc=$rc (want $want), output: $(printf '%s' "$out" | head -3)"; fi
}
printf '[route]\nchannel = A\ntopic = rt/a\ntype = grant\ndirection = both\nreliability = fast\n' > "$T/bad.routes"
printf '[route]\nchannel = A\ntopic = rt/a\ntype = grant\ndirection = both\n' > "$T/ok.routes"
printf 'domain_id = 7\nroutes = %s\n' "$T/ok.routes" > "$T/bridge.conf"
printf 'colour = red\n' > "$T/bad.conf"
check 2 "routes: no routes file" 
check 0 "status_period_ms" --help
check 2 "unknown option '--frobnicate'" --frobnicate
check 2 "unknown key 'bogus'" --set bogus=1
check 2 "domain_id: 999 outside" --set domain_id=999
check 2 "status_period_ms" --set status_period_ms=5
check 2 "log_level: 'loud'" --set routes="$T/ok.routes" --set log_level=loud
check 2 "status_channel: 'A.*'" --set routes="$T/ok.routes" --set status_channel='A.*'
check 2 "--set: needs a value" --set
check 2 "$T/missing.routes" --set routes="$T/missing.routes"
check 2 "bad.routes:1: reliability: 'fast'" --set routes="$T/bad.routes"
check 2 "unknown key 'colour'" --config "$T/bad.conf"
check 0 "domain_id = 7" --config "$T/bridge.conf" --print-config
check 0 "domain_id = 9" --config "$T/bridge.conf" --set domain_id=9 --print-config
for f in "$ROOT"/tools/dds_bridge/config/*.routes; do
  check 0 "route " --set routes="$f" --print-config
done
echo "cli: $pass passed, $failn failed"
[ "$failn" = 0 ]
