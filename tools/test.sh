#!/usr/bin/env bash
# test.sh: the README's test command. Sets the machine up (tools/setup.sh),
# configures and builds with warnings as errors, and runs the whole CTest
# suite (labels unit, scenario, timing; bench is not run by default). A second
# leg builds with SANITIZER=address,undefined and runs the unit label. A third
# leg builds the libFuzzer targets with clang under ASan+UBSan (build-fuzz,
# FUZZ=ON) and runs each for a bounded time (label fuzz, test/fuzz).
# Prints CTest's summary; the exit status is the suite's.
#
# usage: tools/test.sh [--leg all|main|sanitize|fuzz] [-j N] [-R REGEX] [-L LABEL]
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
LEG=all JOBS=2 REGEX="" LABEL=""
while [ $# -gt 0 ]; do
  case "$1" in
    --leg) LEG=${2:-}; shift 2 ;;
    -j) JOBS=${2:-}; shift 2 ;;
    -R) REGEX=${2:-}; shift 2 ;;
    -L) LABEL=${2:-}; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "test.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case "$LEG" in all|main|sanitize|fuzz) ;; *) echo "test.sh: --leg must be all, main, sanitize or fuzz" >&2; exit 2 ;; esac
case "$JOBS" in ''|*[!0-9]*) echo "test.sh: -j needs a number" >&2; exit 2 ;; esac

"$ROOT/tools/setup.sh" --quiet || { echo "test.sh: setup failed" >&2; exit 1; }

build() { # dir extra-cmake-args...   (BUILD_TARGET=t builds only t)
  local dir=$1; shift
  cmake -S "$ROOT" -B "$dir" -G Ninja -DWERROR=ON "$@" >"$dir.configure.log" 2>&1 \
    || { cat "$dir.configure.log"; echo "test.sh: configure of $dir failed" >&2; return 1; }
  cmake --build "$dir" -j "$JOBS" ${BUILD_TARGET:+--target "$BUILD_TARGET"} >"$dir.build.log" 2>&1 \
    || { tail -60 "$dir.build.log"; echo "test.sh: build of $dir failed (full log: $dir.build.log)" >&2; return 1; }
}
run_ctest() { # dir args...
  local dir=$1; shift
  local sel=()
  [ -n "$REGEX" ] && sel+=(-R "$REGEX")
  ctest --test-dir "$dir" --output-on-failure -j "$JOBS" "${sel[@]}" "$@"
}

rc=0
if [ "$LEG" = all ] || [ "$LEG" = sanitize ]; then
  echo "== sanitizer leg (address,undefined): build-asan, label unit"
  mkdir -p "$ROOT/build-asan"
  if build "$ROOT/build-asan" -DSANITIZER=address,undefined -DCMAKE_BUILD_TYPE=Debug; then
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:suppressions=$ROOT/test/asan.supp \
    LSAN_OPTIONS=suppressions=$ROOT/test/lsan.supp:print_suppressions=0 \
    UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
      run_ctest "$ROOT/build-asan" -L "${LABEL:-unit}" || rc=1
  else
    rc=1
  fi
fi
if [ "$LEG" = all ] || [ "$LEG" = fuzz ]; then
  echo "== fuzz leg (clang, libFuzzer, address+undefined): build-fuzz, label fuzz"
  mkdir -p "$ROOT/build-fuzz"
  if BUILD_TARGET=fuzz_all build "$ROOT/build-fuzz" -DWERROR=OFF -DFUZZ=ON -DFUZZ_COVERAGE=OFF \
       -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14; then
    run_ctest "$ROOT/build-fuzz" -L fuzz || rc=1
  else
    rc=1
  fi
fi
if [ "$LEG" = all ] || [ "$LEG" = main ]; then
  echo "== main leg: build, labels ${LABEL:-unit|scenario|timing}"
  mkdir -p "$ROOT/build"
  if build "$ROOT/build"; then
    if [ -n "$LABEL" ]; then run_ctest "$ROOT/build" -L "$LABEL" || rc=1
    else run_ctest "$ROOT/build" -LE bench || rc=1; fi
  else
    rc=1
  fi
fi
exit $rc
