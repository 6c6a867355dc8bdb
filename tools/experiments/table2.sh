#!/usr/bin/env bash
# table2.sh: the offline, reproducible Table II experiment (helper selection
# measured over paired, seeded episodes; tools/experiments/table2/README.md).
# Sets up and builds on a fresh clone (tools/setup.sh, CMake + Ninja into
# build/), runs build/bin/cp-table2, then draws the plot with the project venv.
# usage: tools/experiments/table2.sh [--episodes N] [--seed S] [--out DIR]
#                                    [--threads T] [--band-check K] [--table1-episodes K]
#                                    [--detector band|full] [--share]
#   --share: also compare frame and object-list sharing (DIR/share.json, share.md, share.png;
#            every volunteer's own frames are detected, about 80 more detections per episode)
#   defaults: --episodes 300 --seed 1 --out runs/table2 --threads 2 --band-check 2
#             --table1-episodes 30
#   outputs: DIR/table2.json, DIR/table2.md, DIR/episodes.jsonl, DIR/table2.png (a partial
#   report of the finished episodes every 25); DIR/scenes holds each episode as a cp-world
#   dataset export and DIR/cache its detections, so a rerun into the same DIR (another
#   method added) reads frames instead of rendering them and detects only new ones
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
EPISODES=300 SEED=1 OUT=$ROOT/runs/table2 THREADS=2 BAND=2 T1=30 DET=band SHARE=
die() { echo "table2.sh: $*" >&2; exit 2; }
num() { case "$2" in ''|*[!0-9]*) die "$1: '$2' is not a non-negative integer" ;; esac; }
while [ $# -gt 0 ]; do
  case "$1" in
    --episodes) num "$1" "${2:-}"; EPISODES=$2; shift 2 ;;
    --seed) num "$1" "${2:-}"; SEED=$2; shift 2 ;;
    --out) OUT=${2:-}; [ -n "$OUT" ] || die "--out needs a directory"; shift 2 ;;
    --threads) num "$1" "${2:-}"; THREADS=$2; shift 2 ;;
    --band-check) num "$1" "${2:-}"; BAND=$2; shift 2 ;;
    --table1-episodes) num "$1" "${2:-}"; T1=$2; shift 2 ;;
    --detector) DET=${2:-}; case "$DET" in band|full) ;; *) die "--detector: band or full" ;; esac; shift 2 ;;
    --share) SHARE=--share; shift ;;
    -h|--help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
[ "$EPISODES" -ge 1 ] || die "--episodes must be >= 1"
[ "$THREADS" -ge 1 ] || die "--threads must be >= 1"
# Under ctest use the build being tested; otherwise set up and build.
if [ -n "${CPOBU_BUILD_DIR:-}" ]; then
  BIN=$CPOBU_BUILD_DIR/bin/cp-table2
else
  "$ROOT/tools/setup.sh" --quiet || { echo "table2.sh: setup failed" >&2; exit 1; }
  echo "table2: building (log: $ROOT/build.build.log)"
  cmake -S "$ROOT" -B "$ROOT/build" -G Ninja >"$ROOT/build.configure.log" 2>&1 || { cat "$ROOT/build.configure.log"; exit 1; }
  cmake --build "$ROOT/build" -j 2 --target cp-table2 >"$ROOT/build.build.log" 2>&1 ||
    { tail -40 "$ROOT/build.build.log"; echo "table2.sh: build failed" >&2; exit 1; }
  BIN=$ROOT/build/bin/cp-table2
fi
[ -x "$BIN" ] || die "$BIN not built"
PY=${CPOBU_PYTHON:-${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python}
[ -x "$PY" ] || die "no Python venv at $PY (run tools/setup.sh)"
mkdir -p "$OUT" || die "cannot create $OUT"
"$BIN" --out "$OUT" --episodes "$EPISODES" --seed "$SEED" --threads "$THREADS" --band-check "$BAND" \
  --detector "$DET" --cache "$OUT/cache" --scenes "$OUT/scenes" --report-every 25 \
  --table1-episodes "$T1" $SHARE || { echo "table2.sh: cp-table2 failed" >&2; exit 1; }
"$PY" "$ROOT/tools/experiments/table2/plot_table2.py" "$OUT/table2.json" "$OUT/table2.png" ||
  { echo "table2.sh: plot failed" >&2; exit 1; }
FILES="table2.json table2.md episodes.jsonl table2.png"
if [ -n "$SHARE" ]; then
  "$PY" "$ROOT/tools/experiments/table2/plot_share.py" "$OUT/share.json" "$OUT/share.png" ||
    { echo "table2.sh: share plot failed" >&2; exit 1; }
  FILES="$FILES share.json share.md share.png"
fi
for f in $FILES; do
  [ -s "$OUT/$f" ] || { echo "table2.sh: $OUT/$f was not produced" >&2; exit 1; }
done
cat "$OUT/table2.md"
[ -z "$SHARE" ] || cat "$OUT/share.md"
echo "table2.sh: $OUT/table2.json, table2.md, episodes.jsonl, table2.png"
