#!/usr/bin/env bash
# mutate.sh: the mutation check. Applies each entry of the mutation list
# (test/mutations/mutations.txt: a file, an exact snippet, its replacement and
# the CTests that must catch it) to a scratch copy of the tree, one at a time;
# rebuilds incrementally only what the named tests need (their executables,
# everything for a script test, and the entry's build targets; one reused
# Ninja build there), runs only
# those tests, restores the file. Reports per mutation KILLED (a named test failed),
# SURVIVED (all passed), BROKEN (the snippet no longer matches exactly once)
# or NO-BUILD (the mutant does not compile; fix the entry), then a summary.
# The unmutated tree must build and pass the named tests first. Exit 0 only
# when every mutation tried was killed. Not part of tools/test.sh.
#
# usage: tools/mutate.sh [--only REGEX] [--list FILE] [--scratch DIR] [--fresh]
#                        [-j N] [--out FILE] [--no-baseline]
#   --only REGEX   mutations whose name matches (grep -E)
#   --scratch DIR  the scratch tree (default: $CPOBU_MUTATE_DIR or
#                  /tmp/cpobu-mutate-<uid>, kept between runs so the second run
#                  rebuilds only what changed; --fresh starts it anew)
#   --out FILE     also write the report there
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
LIST=$ROOT/test/mutations/mutations.txt
SCRATCH=${CPOBU_MUTATE_DIR:-/tmp/cpobu-mutate-$(id -u)}
ONLY="" JOBS=2 FRESH=0 OUT="" BASELINE=1
while [ $# -gt 0 ]; do
  case "$1" in
    --only) ONLY=${2:-}; shift 2 ;;
    --list) LIST=$(realpath "${2:-}"); shift 2 ;;
    --scratch) SCRATCH=${2:-}; shift 2 ;;
    --fresh) FRESH=1; shift ;;
    -j) JOBS=${2:-}; shift 2 ;;
    --out) OUT=${2:-}; shift 2 ;;
    --no-baseline) BASELINE=0; shift ;;
    -h|--help) sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "mutate.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case "$JOBS" in ''|*[!0-9]*) echo "mutate.sh: -j needs a number" >&2; exit 2 ;; esac
[ -f "$LIST" ] || { echo "mutate.sh: no mutation list $LIST" >&2; exit 2; }
[ -n "$SCRATCH" ] || { echo "mutate.sh: --scratch needs a folder" >&2; exit 2; }
SCRATCH=$(realpath -m "$SCRATCH")
case "$SCRATCH/" in "$ROOT"/*) echo "mutate.sh: the scratch folder must be outside the tree" >&2; exit 2 ;; esac

PY=$(command -v python3) || { echo "mutate.sh: needs python3" >&2; exit 2; }
mut() { "$PY" "$ROOT/test/mutations/mutation.py" "$@"; }
SRC=$SCRATCH/src BLD=$SCRATCH/src/build LOGS=$SCRATCH/logs
REPORT=$SCRATCH/report.txt
say() { echo "$*" | tee -a "$REPORT"; }

names=$(mut names "$LIST" ${ONLY:+"$ONLY"}) || exit 2
[ -n "$names" ] || { echo "mutate.sh: no mutation matches '$ONLY'" >&2; exit 2; }
[ $FRESH -eq 1 ] && rm -rf "$SCRATCH"
mkdir -p "$SRC" "$LOGS"
: >"$REPORT"
t_start=$(date +%s)

# A copy of the tree: the mutations run on the list as it is in the tree.
mut sync "$ROOT" "$SRC" >"$LOGS/sync.log" || { cat "$LOGS/sync.log"; exit 1; }
cp "$LIST" "$SCRATCH/mutations.txt"
LIST=$SCRATCH/mutations.txt
"$ROOT/tools/setup.sh" --quiet || { echo "mutate.sh: setup failed" >&2; exit 1; }
cmake -S "$SRC" -B "$BLD" -G Ninja >"$LOGS/configure.log" 2>&1 \
  || { tail -30 "$LOGS/configure.log"; echo "mutate.sh: configure failed" >&2; exit 1; }
build() { # log targets... (none: nothing to build)
  local log=$1; shift
  [ $# -gt 0 ] || { : >"$log"; return 0; }
  cmake --build "$BLD" -j "$JOBS" --target "$@" >"$log" 2>&1
}
ninja -C "$BLD" -t targets all 2>/dev/null | sed -n 's/^\([^:]*\): .*/\1/p' | sort -u >"$LOGS/targets.txt"
targets_of() { # mutation -> the build targets its tests need
  local t
  for t in $(mut get "$LIST" "$1" tests); do
    # a test with an executable of its name builds that; a script test runs
    # the daemons and tools, so everything the mutated file goes into is rebuilt
    if grep -qx -- "$t" "$LOGS/targets.txt"; then echo "$t"; else echo all; fi
  done
  mut get "$LIST" "$1" build | tr ' ' '\n' | grep .
}
all_targets=$(for n in $names; do targets_of "$n"; done | sort -u)
# shellcheck disable=SC2086
build "$LOGS/build-pristine.log" $all_targets \
  || { tail -30 "$LOGS/build-pristine.log"; echo "mutate.sh: the unmutated tree does not build" >&2; exit 1; }

# Entries whose snippet does not match once, or whose tests are not registered.
mut check "$SRC" "$LIST" --ctest-dir "$BLD" >"$LOGS/check.log" 2>&1
broken_list=$(sed -n 's/^BROKEN \([^:]*\):.*/\1/p' "$LOGS/check.log" | sort -u)

regex_of() { # test names -> ^(a|b)$
  local r; r=$(printf '%s|' "$@"); echo "^(${r%|})\$"
}
failed_tests() { # ctest log -> names of the failed tests
  sed -n 's/^[[:space:]]*[0-9][0-9]* - \([^ ]*\) (.*/\1/p' "$1" | sort -u | tr '\n' ' '
}

if [ $BASELINE -eq 1 ]; then
  all_tests=$(for n in $names; do mut get "$LIST" "$n" tests; done | tr ' ' '\n' | sort -u)
  # shellcheck disable=SC2086
  rx=$(regex_of $all_tests)
  echo "== baseline: the unmutated tree on $(echo "$all_tests" | wc -w) tests"
  if ! ctest --test-dir "$BLD" -R "$rx" -j "$JOBS" >"$LOGS/baseline.log" 2>&1; then
    echo "mutate.sh: the unmutated tree fails $(failed_tests "$LOGS/baseline.log")(log: $LOGS/baseline.log)" >&2
    exit 1
  fi
fi

tried=0 killed=0 survived=0 broken=0 nobuild=0
for n in $names; do
  tried=$((tried + 1))
  t0=$(date +%s)
  if printf '%s\n' "$broken_list" | grep -qx -- "$n"; then
    broken=$((broken + 1))
    say "BROKEN    $n: $(grep "^BROKEN $n:" "$LOGS/check.log" | head -1 | cut -d: -f2-)"
    continue
  fi
  file=$(mut get "$LIST" "$n" file)
  tests=$(mut get "$LIST" "$n" tests)
  cp "$SRC/$file" "$SCRATCH/pristine"
  if ! mut apply "$SRC" "$LIST" "$n" 2>"$LOGS/$n.apply.log"; then
    broken=$((broken + 1))
    say "BROKEN    $n: $(cat "$LOGS/$n.apply.log")"
    continue
  fi
  # shellcheck disable=SC2046
  if ! build "$LOGS/$n.build.log" $(targets_of "$n"); then
    nobuild=$((nobuild + 1))
    say "NO-BUILD  $n: the mutant does not compile ($LOGS/$n.build.log)"
  else
    # shellcheck disable=SC2086
    ctest --test-dir "$BLD" -R "$(regex_of $tests)" -j "$JOBS" --stop-on-failure >"$LOGS/$n.ctest.log" 2>&1
    rc=$?
    by=$(failed_tests "$LOGS/$n.ctest.log")
    if [ $rc -ne 0 ]; then
      killed=$((killed + 1))
      say "KILLED    $n by ${by:-ctest exit $rc} ($(( $(date +%s) - t0 )) s)"
    else
      survived=$((survived + 1))
      say "SURVIVED  $n: $tests all passed ($(( $(date +%s) - t0 )) s)"
    fi
  fi
  cp "$SCRATCH/pristine" "$SRC/$file"   # a new mtime: the next build recompiles it
done
# shellcheck disable=SC2086
build "$LOGS/build-restored.log" $all_targets || echo "mutate.sh: the restored scratch tree does not build" >&2
secs=$(( $(date +%s) - t_start ))
say "mutations: $tried tried, $killed killed, $survived survived, $broken broken pattern, $nobuild not building; ${secs} s"
[ -n "$OUT" ] && cp "$REPORT" "$OUT"
[ $killed -eq $tried ]
