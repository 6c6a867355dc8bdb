#!/usr/bin/env bash
# A run that cannot start says so. tools/demo.sh with a scenario that has a
# misspelt key, then one with a vehicle in lane 7 of a 3-lane road: it must
# stop at the first phase, print cp-world's own message on the terminal and
# exit non-zero. Then a daemon that dies mid-run (cp-detect, killed by this
# test by its pid): the demo must name it and why, and the summary must say
# the phase is incomplete.
set -uo pipefail
SRC=${CPOBU_SOURCE_DIR:?} BLD=${CPOBU_BUILD_DIR:?}
PY=${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python
export CPOBU_BUILD_DIR=$BLD
T=$(mktemp -d); DEMO=""
trap '[ -n "$DEMO" ] && kill -INT $DEMO 2>/dev/null; wait 2>/dev/null; rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
passed=0
SCEN=$SRC/tools/scenarios/demo_foggy_n10.json

"$PY" - "$SCEN" "$T" <<'PYEOF'
import json, sys
sc = json.load(open(sys.argv[1]))
bad = json.loads(json.dumps(sc)); bad["weather"]["visibilty_m"] = bad["weather"].pop("visibility_m")
json.dump(bad, open(sys.argv[2] + "/bad_key.json", "w"))
lane = json.loads(json.dumps(sc)); lane["vehicles"][1]["lane"] = 7
json.dump(lane, open(sys.argv[2] + "/lane7.json", "w"))
PYEOF

bad_start() { # scenario-file expected-message
  local out=$T/$(basename "$1" .json)
  "$SRC/tools/demo.sh" --no-build --duration 5 --phases "perfect emulated" --scenario "$1" --out "$out" >"$out.txt" 2>&1
  local rc=$?
  cat "$out.txt"
  [ $rc != 0 ] || fail "$(basename "$1"): demo exited 0"
  grep -q "^    cp-world: .*$2" "$out.txt" || fail "$(basename "$1"): cp-world's message '$2' not on the terminal"
  grep -q "cp-world exited with 2 during start-up" "$out.txt" || fail "$(basename "$1"): no start-up failure line"
  grep -q "phase 'perfect' could not start: cp-world died during start-up" "$out.txt" || fail "$(basename "$1"): demo's verdict"
  [ ! -d "$out/emulated" ] || fail "$(basename "$1"): the demo went on to the next phase"
  if grep -q '^Table I' "$out.txt"; then fail "$(basename "$1"): printed tables for a run that did not start"; fi
  echo "ok: $(basename "$1") stops the demo with cp-world's message"; passed=$((passed+1))
}
bad_start "$T/bad_key.json" 'weather.visibilty_m: unknown key'
bad_start "$T/lane7.json" 'lane.*must be < road.lanes (3), got 7'

# Mid-run: kill cp-detect once the run is past its start-up (run_phase.sh
# prints its "run:" line then).
"$SRC/tools/demo.sh" --no-build --duration 9 --phases emulated --out "$T/mid" >"$T/mid.txt" 2>&1 &
DEMO=$!
pid=""
for _ in $(seq 900); do
  grep -q '^run: ' "$T/mid.txt" && pid=$(awk '$1 == "cp-detect" {print $2}' "$T/mid/emulated/pids.txt") && break
  sleep 0.1
done
[ -n "$pid" ] || { cat "$T/mid.txt"; fail "the mid-run phase never started"; }
sleep 2
kill -KILL "$pid" || fail "cp-detect ($pid) was not running"
wait $DEMO; rc=$?; DEMO=""
cat "$T/mid.txt"
[ $rc != 0 ] || fail "mid-run: demo exited 0"
grep -q 'run_phase.sh: cp-detect killed by signal SIGKILL during mid-run (t = [0-9]* s)' "$T/mid.txt" || fail "mid-run: death not named"
grep -q "phase 'emulated' ended early: cp-detect died mid-run" "$T/mid.txt" || fail "mid-run: demo's verdict"
grep -q 'PHASE INCOMPLETE: cp-detect killed by signal SIGKILL during mid-run' "$T/mid/summary.txt" || fail "mid-run: summary"
[ -f "$T/mid/report.html" ] && grep -q 'cp-detect killed by signal SIGKILL' "$T/mid/report.html" || fail "mid-run: report"
echo "ok: a daemon that dies mid-run is named with why"; passed=$((passed+1))
echo "$passed passed, 0 failed"
