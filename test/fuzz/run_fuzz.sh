#!/usr/bin/env bash
# run_fuzz.sh BIN CORPUS SECONDS: the fuzz smoke of one target (CTest label
# fuzz). Runs BIN for SECONDS over a scratch copy of the committed corpus
# (every regression input in it runs first), so the committed seeds never
# grow; exits non-zero on a crash, a sanitizer report, a leak or a timeout.
set -uo pipefail
BIN=$(realpath "$1") CORPUS=$(realpath "$2") SECONDS_=$3
[ -x "$BIN" ] || { echo "run_fuzz.sh: $BIN missing"; exit 2; }
[ -d "$CORPUS" ] || { echo "run_fuzz.sh: no corpus $CORPUS"; exit 2; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/cpobu-fuzz-XXXXXX")
trap 'rm -rf "$WORK"' EXIT
mkdir -p "$WORK/corpus" "$WORK/artifacts"
cd "$WORK" || exit 2
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
  "$BIN" -max_total_time="$SECONDS_" -timeout=25 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$WORK/artifacts/" "$WORK/corpus" "$CORPUS" >"$WORK/log" 2>&1
rc=$?
grep -E "^(#[0-9]+.*(DONE|INITED)|stat::number_of_executed_units|stat::peak_rss_mb)" "$WORK/log" | tail -4
if [ $rc -ne 0 ] || grep -q "ERROR: \|runtime error:" "$WORK/log"; then
  tail -60 "$WORK/log"
  for a in "$WORK"/artifacts/*; do [ -f "$a" ] && echo "crash input: $(basename "$a") ($(wc -c <"$a") bytes): $(od -An -tx1 -N64 "$a" | tr -d '\n')"; done
  echo "run_fuzz.sh: $(basename "$BIN") failed (rc $rc)"
  exit 1
fi
exit 0
