#!/usr/bin/env bash
# Every project script answers an unknown flag, a bad value or a missing file
# with its own one-line error and a non-zero exit. Each case names the exit
# status and the message it expects (an extended regex matched against the
# whole stderr, which must be one line), so a script that fails for another
# reason (a check removed, a later check tripping first) fails the case.
set -uo pipefail
SRC=${CPOBU_SOURCE_DIR:?}
LOG=$(mktemp /tmp/cpobu-badinput.XXXXXX.lcmlog)   # an existing (empty) log file
trap 'rm -f "$LOG"' EXIT
pass=0 failc=0
check() { # description expected-rc stderr-regex cmd...
  local what=$1 want_rc=$2 want=$3; shift 3
  local err; err=$("$@" 2>&1 >/dev/null </dev/null); local rc=$?
  local lines; lines=$(printf '%s\n' "$err" | grep -c .)
  if [ $rc -eq "$want_rc" ] && [ "$lines" -eq 1 ] && printf '%s' "$err" | grep -Eqx -- "$want"; then
    pass=$((pass+1))
  else
    failc=$((failc+1))
    echo "FAIL: $what: want rc=$want_rc and stderr /$want/; got rc=$rc, stderr: $err"
  fi
}
check_argparse() { # description last-line-regex cmd...: Python argparse's usage line, then its error, exit 2
  local what=$1 want=$2; shift 2
  local err; err=$("$@" 2>&1 >/dev/null </dev/null); local rc=$?
  if [ $rc -eq 2 ] && [ "$(printf '%s\n' "$err" | grep -c .)" -eq 2 ] && printf '%s\n' "$err" | head -1 | grep -q '^usage: ' \
     && printf '%s\n' "$err" | tail -1 | grep -Eqx -- "$want"; then
    pass=$((pass+1))
  else
    failc=$((failc+1))
    echo "FAIL: $what: want rc=2, a usage line and /$want/; got rc=$rc, stderr: $err"
  fi
}
check "setup.sh unknown flag" 2 "setup\.sh: unknown option '--bogus' \(see --help\)" "$SRC/tools/setup.sh" --bogus
check "test.sh unknown flag" 2 "test\.sh: unknown option '--bogus' \(see --help\)" "$SRC/tools/test.sh" --bogus
check "test.sh bad leg" 2 "test\.sh: --leg must be all, main, sanitize or fuzz" "$SRC/tools/test.sh" --leg nope
check "test.sh -j not a number" 2 "test\.sh: -j needs a number" "$SRC/tools/test.sh" -j x
check "netns.sh no command" 2 "usage: tools/netns\.sh CMD \[ARG\.\.\.\]" "$SRC/tools/netns.sh"
check "netns.sh unknown flag" 2 "netns\.sh: unknown option '--bogus'" "$SRC/tools/netns.sh" --bogus
check "replay.sh missing file" 2 "replay\.sh: no such log file: /no/such\.lcmlog" "$SRC/tools/replay.sh" /no/such.lcmlog
check "replay.sh unknown flag" 2 "replay\.sh: unknown option '--bogus'" "$SRC/tools/replay.sh" --bogus
check "replay.sh bad speed" 2 "replay\.sh: --speed must be a positive number" "$SRC/tools/replay.sh" "$LOG" --speed -1
check "replay.sh outside the namespace" 3 "replay\.sh: not inside tools/netns\.sh; refusing to multicast on the host network" \
  env -u CPOBU_NETNS "$SRC/tools/replay.sh" "$LOG"
check "lcm-spy.sh unknown flag" 2 "lcm-spy\.sh: unknown option '--bogus'" "$SRC/tools/lcm-spy.sh" --bogus
check "lcm-echo missing file" 1 "lcm-echo: no such log file: /no/such\.lcmlog" "$SRC/tools/lcm-echo" /no/such.lcmlog
check "lcm-echo bad regex" 1 "lcm-echo: bad channel regex '\(': .*" "$SRC/tools/lcm-echo" -c '(' /dev/null
check "run_phase.sh unknown flag" 2 "run_phase\.sh: unknown option '--bogus' \(see --help\)" "$SRC/tools/run_phase.sh" --bogus
check "selection.sh unknown flag" 2 "selection\.sh: unknown flag '--bogus' \(see --help\)" \
  "$SRC/tools/experiments/selection.sh" --bogus
check "mutate.sh unknown flag" 2 "mutate\.sh: unknown option '--bogus' \(see --help\)" "$SRC/tools/mutate.sh" --bogus
check "mutate.sh -j not a number" 2 "mutate\.sh: -j needs a number" "$SRC/tools/mutate.sh" -j x
check "mutate.sh scratch inside the tree" 2 "mutate\.sh: the scratch folder must be outside the tree" \
  "$SRC/tools/mutate.sh" --scratch "$SRC/build/mut"
check "demo.sh unknown flag" 2 "demo\.sh: unknown option '--bogus' \(see --help\)" "$SRC/tools/demo.sh" --bogus
check "demo.sh missing scenario" 2 "demo\.sh: no such scenario file: /no/such\.json" \
  "$SRC/tools/demo.sh" --scenario /no/such.json
check "demo.sh missing experiment folder" 2 "demo\.sh: --experiment: no such folder: /no/such/dir" \
  "$SRC/tools/demo.sh" --experiment /no/such/dir
check "foxglove.sh unknown flag" 2 "foxglove\.sh: unknown option '--bogus' \(see --help\)" "$SRC/tools/foxglove.sh" --bogus
check "foxglove.sh bad port" 2 "foxglove\.sh: --port must be 1\.\.65535" "$SRC/tools/foxglove.sh" --port 70000
check "lcm2mcap missing file" 1 "lcm2mcap: no such log file: /no/such\.lcmlog" "$SRC/tools/lcm2mcap" /no/such.lcmlog
check_argparse "lcm2mcap unknown flag" "lcm2mcap: error: unrecognized arguments: --bogus" "$SRC/tools/lcm2mcap" --bogus /dev/null
check "make_report no summary" 1 "make_report: cannot read /no/such/run/summary\.json .*; run tools/demo_summary\.py first" \
  "${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python" "$SRC/tools/report/make_report.py" /no/such/run
echo "$pass passed, $failc failed"
[ $failc -eq 0 ]
