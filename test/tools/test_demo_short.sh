#!/usr/bin/env bash
# A short tools/demo.sh (perfect and emulated phases) as a user runs it: it
# must end cleanly and print where the report, the MCAP files and the live
# view are. Its run folder is the fixture of the MCAP and browser tests.
set -uo pipefail
SRC=${CPOBU_SOURCE_DIR:?} BLD=${CPOBU_BUILD_DIR:?}
OUT=$BLD/test-runs/demo_short
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$OUT"; mkdir -p "$(dirname "$OUT")"
CPOBU_BUILD_DIR=$BLD "$SRC/tools/demo.sh" --no-build --duration 10 --phases "perfect emulated" --out "$OUT" \
  >"$OUT.txt" 2>&1; rc=$?
cat "$OUT.txt"
[ $rc = 0 ] || fail "demo exited $rc"
grep -q "^demo: report: $OUT/report.html" "$OUT.txt" || fail "the report's path not printed"
grep -q "ws://localhost:8765" "$OUT.txt" || fail "how to open the live view not printed"
for p in perfect emulated; do
  [ -s "$OUT/$p/run.mcap" ] || fail "no $p/run.mcap"
done
[ -s "$OUT/report.html" ] && [ -s "$OUT/summary.json" ] || fail "no report or summary"
[ "$(readlink "$OUT/run.mcap")" = emulated/run.mcap ] || fail "run.mcap is not the main run's"
echo "1 passed, 0 failed"
