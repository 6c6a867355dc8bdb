#!/usr/bin/env bash
# fuzz.sh: the long fuzzing campaign (test/fuzz, docs/security.md). Builds the
# libFuzzer targets with clang under ASan+UBSan (build-fuzz) and with
# source-based coverage (build-fuzz-cov), runs every target at nice 19 until
# it has made --execs executions or spent --seconds (whichever comes first),
# then replays each target's grown corpus through the coverage build and
# writes OUT/report.md and OUT/report.csv: executions, time, executions/s,
# crashes (inputs kept in OUT/<target>/), sanitizer reports, and line
# coverage of the code the target exercises (llvm-cov over the files listed
# below). Crash inputs belong in test/fuzz/corpus/<target>/ once fixed.
#
# usage: tools/fuzz.sh [--targets "fuzz_a fuzz_b"] [--execs N] [--seconds S] [--jobs J]
#                      [--out DIR] [--no-build] [--report-only]
#   defaults: every target, 10000000 executions, 7200 s, 1 job, runs/fuzz/<UTC time>
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
EXECS=10000000 SECS=7200 JOBS=1 OUT="" BUILD=1 RUN=1 TARGETS=""
while [ $# -gt 0 ]; do
  case "$1" in
    --targets) TARGETS=${2:?}; shift 2 ;;
    --execs) EXECS=${2:?}; shift 2 ;;
    --seconds) SECS=${2:?}; shift 2 ;;
    --jobs) JOBS=${2:?}; shift 2 ;;
    --out) OUT=${2:?}; shift 2 ;;
    --no-build) BUILD=0; shift ;;
    --report-only) RUN=0; shift ;;
    -h|--help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "fuzz.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for v in "$EXECS" "$SECS" "$JOBS"; do [[ "$v" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: numbers only" >&2; exit 2; }; done
[ -n "$OUT" ] || OUT=$ROOT/runs/fuzz/$(date -u +%Y%m%dT%H%M%SZ)
mkdir -p "$OUT" && OUT=$(cd "$OUT" && pwd)
FZ=$ROOT/build-fuzz COV=$ROOT/build-fuzz-cov
LLVM_PROFDATA=$(command -v llvm-profdata-14 || command -v llvm-profdata)
LLVM_COV=$(command -v llvm-cov-14 || command -v llvm-cov)

# The code each target is meant to cover (line coverage is reported over these).
declare -A CODE=(
  [fuzz_lcm_decode]="lcmtypes/cp_decode_safe.c"
  [fuzz_ota]="obu/core/obu.c obu/core/ota.c obu/core/ego.c obu/core/helper.c"
  [fuzz_reasm]="obu/core/reassembly.c obu/core/jpeg_abbrev.c obu/core/jpeg_codec.c"
  [fuzz_select]="obu/select/instance_json.c obu/select/select.c obu/select/instance.c obu/select/objective.c obu/select/ga.c obu/select/exact.c obu/select/baseline.c"
  [fuzz_link_est]="obu/core/link_est.c"
  [fuzz_config]="obu/common/cp_config.c obu/core/obu_config.c"
  [fuzz_routes]="tools/dds_bridge/routes.c"
  [fuzz_sec]="obu/sec/cp_sec.c obu/sec/sec_cert.c obu/sec/sec_wire.c obu/sec/sec_replay.c obu/sec/sec_crypto.c"
  [fuzz_scenario]="tools/world/scenario.cpp"
  [fuzz_dataset]="tools/world/replay.cpp"
  [fuzz_coco]="detector/coco.cpp"
)
[ -n "$TARGETS" ] || TARGETS=$(printf '%s\n' "${!CODE[@]}" | sort | tr '\n' ' ')

if [ $BUILD = 1 ]; then
  for spec in "$FZ:OFF" "$COV:ON"; do
    dir=${spec%%:*} cov=${spec##*:}
    mkdir -p "$dir"
    CC=clang-14 CXX=clang++-14 cmake -S "$ROOT" -B "$dir" -G Ninja -DFUZZ=ON -DFUZZ_COVERAGE=$cov \
      >"$dir.configure.log" 2>&1 || { tail -20 "$dir.configure.log"; exit 1; }
    nice -n 19 cmake --build "$dir" -j 2 --target fuzz_all >"$dir.build.log" 2>&1 \
      || { tail -40 "$dir.build.log"; echo "fuzz.sh: build of $dir failed" >&2; exit 1; }
  done
fi

run_one() { # target
  local t=$1 d=$OUT/$1
  mkdir -p "$d/corpus"
  local t0; t0=$(date +%s)
  ( cd "$d" && UBSAN_OPTIONS=halt_on_error=0:print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1 \
      nice -n 19 "$FZ/fuzz/$t" -runs="$EXECS" -max_total_time="$SECS" -timeout=25 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$d/" "$d/corpus" "$ROOT/test/fuzz/corpus/$t" >"$d/fuzz.log" 2>&1 )
  echo $? >"$d/rc"
  echo $(( $(date +%s) - t0 )) >"$d/seconds"
}
if [ $RUN = 1 ]; then
  running=0
  for t in $TARGETS; do
    [ -x "$FZ/fuzz/$t" ] || { echo "fuzz.sh: $FZ/fuzz/$t missing" >&2; continue; }
    echo "fuzz.sh: $t (up to $EXECS executions or $SECS s) -> $OUT/$t"
    run_one "$t" &
    running=$((running + 1))
    if [ $running -ge "$JOBS" ]; then wait -n; running=$((running - 1)); fi
  done
  wait
fi

# Coverage of each target's grown corpus, and the report.
{
  echo "# Fuzzing campaign $(basename "$OUT")"
  echo
  echo "Host: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg); nice 19; budget per target: $EXECS executions or $SECS s."
  echo
  echo "| target | executions | seconds | exec/s | corpus | crashes | sanitizer reports | line coverage of its code |"
  echo "|---|---|---|---|---|---|---|---|"
} >"$OUT/report.md"
echo "target,executions,seconds,exec_per_s,corpus,crashes,sanitizer_reports,lines_covered,lines,coverage_pct" >"$OUT/report.csv"
for t in $TARGETS; do
  d=$OUT/$t
  [ -f "$d/fuzz.log" ] || continue
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$d/fuzz.log" | tail -1 | awk '{print $2}')
  [ -n "$execs" ] || execs=$(grep -oE '^#[0-9]+' "$d/fuzz.log" | tail -1 | tr -d '#')
  secs=$(cat "$d/seconds" 2>/dev/null || echo 0)
  crashes=$(find "$d" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
  reports=$(grep -cE 'ERROR: (Address|Leak|Undefined)Sanitizer|runtime error:' "$d/fuzz.log")
  ncorpus=$(find "$d/corpus" -type f | wc -l)
  cov="n/a" covered="" lines=""
  if [ -x "$COV/fuzz/$t" ]; then
    rm -f "$d"/cov-*.profraw
    ( cd "$d" && LLVM_PROFILE_FILE="$d/cov-%p.profraw" ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=halt_on_error=0 \
        nice -n 19 "$COV/fuzz/$t" -runs=0 -timeout=25 -rss_limit_mb=2048 "$d/corpus" "$ROOT/test/fuzz/corpus/$t" \
        >"$d/cov-run.log" 2>&1 )
    if "$LLVM_PROFDATA" merge -sparse "$d"/cov-*.profraw -o "$d/cov.profdata" 2>/dev/null; then
      files=()
      for f in ${CODE[$t]}; do files+=("$ROOT/$f"); done
      "$LLVM_COV" report "$COV/fuzz/$t" -instr-profile="$d/cov.profdata" "${files[@]}" >"$d/coverage.txt" 2>/dev/null
      # TOTAL line: regions, missed, cover, functions, missed, executed, lines, missed, cover, ...
      read -r lines missed <<<"$(awk '/^TOTAL/ {print $8, $9}' "$d/coverage.txt")"
      if [ -n "${lines:-}" ] && [ "$lines" -gt 0 ]; then
        covered=$((lines - missed))
        cov=$(awk -v c="$covered" -v l="$lines" 'BEGIN {printf "%.1f %%", 100 * c / l}')
      fi
    fi
  fi
  rate=$(awk -v e="${execs:-0}" -v s="$secs" 'BEGIN {printf "%.0f", (s > 0 ? e / s : 0)}')
  echo "| $t | ${execs:-0} | $secs | $rate | $ncorpus | $crashes | $reports | $cov (${covered:-?}/${lines:-?} lines: ${CODE[$t]}) |" >>"$OUT/report.md"
  echo "$t,${execs:-0},$secs,$rate,$ncorpus,$crashes,$reports,${covered:-},${lines:-},${cov%% *}" >>"$OUT/report.csv"
done
cat "$OUT/report.md"
echo "fuzz.sh: report in $OUT/report.md"
