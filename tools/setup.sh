#!/usr/bin/env bash
# setup.sh: install everything cpobu needs on Debian bookworm: Debian packages,
# a Python venv for the tools, and the registry files (models, test images,
# footage) that tools/setup.d/*.sh fetch. Idempotent: a second run on a ready
# machine only checks, and takes seconds. Says what it did; a failure names the
# missing piece and exits non-zero.
#
# usage: tools/setup.sh [--check] [--quiet]
#   --check  only report what is missing (exit 1 if anything is)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
export CPOBU_ROOT=$ROOT
export CPOBU_HOME=${CPOBU_HOME:-$HOME/.cache/cpobu}
CHECK=0 QUIET=0
for a in "$@"; do
  case "$a" in
    --check) CHECK=1 ;;
    --quiet) QUIET=1 ;;
    -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "setup.sh: unknown option '$a' (see --help)" >&2; exit 2 ;;
  esac
done
say() { [ "$QUIET" = 1 ] || echo "setup: $*"; }
die() { echo "setup: FAILED: $*" >&2; exit 1; }
export -f say die
export CHECK QUIET
mkdir -p "$CPOBU_HOME"

# Each step is a script in setup.d, run in name order; each checks first and
# only installs what is missing.
for step in "$ROOT"/tools/setup.d/*.sh; do
  [ -f "$step" ] || continue
  bash "$step" || die "step $(basename "$step") failed"
done
say "ready (cache: $CPOBU_HOME)"
