#!/usr/bin/env bash
# End-to-end: tools/experiments/table2.sh on 2 episodes (2 threads), then
# the same seed on 1 episode with 1 thread and the share comparison
# (check_share.py), then the first run again over
# its detection cache; checks the JSON schema, the internal consistency of
# every number (check_table2.py), that episodes do not depend on the thread
# count or on how many episodes run, and that the cache reproduces them.
set -euo pipefail
SRC=${CPOBU_SOURCE_DIR:?}
OUT=$(mktemp -d /tmp/test_table2_e2e.XXXXXX)
trap 'rm -rf "$OUT"' EXIT
PY=${CPOBU_PYTHON:-${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python}
run() { "$SRC/tools/experiments/table2.sh" "$@" >"$OUT/log" 2>&1 || { cat "$OUT/log"; exit 1; }; }
run --episodes 2 --seed 5 --threads 2 --band-check 0 --out "$OUT/a"
grep -q "episode 2/2 done" "$OUT/log" || { echo "no progress line"; cat "$OUT/log"; exit 1; }
"$PY" "$SRC/test/experiments/check_table2.py" "$OUT/a" 2
run --episodes 1 --seed 5 --threads 1 --band-check 0 --share --out "$OUT/b"
"$PY" "$SRC/test/experiments/check_table2.py" "$OUT/b" 1
"$PY" "$SRC/test/experiments/check_share.py" "$OUT/b" 1
head -1 "$OUT/a/episodes.jsonl" | cmp - "$OUT/b/episodes.jsonl" || { echo "episode 0 differs with threads/episode count"; exit 1; }
cp "$OUT/a/episodes.jsonl" "$OUT/first.jsonl"
run --episodes 2 --seed 5 --threads 2 --band-check 0 --out "$OUT/a"
cmp "$OUT/first.jsonl" "$OUT/a/episodes.jsonl" || { echo "the cached rerun differs"; exit 1; }
"$PY" -c "import json,sys; d=json.load(open(sys.argv[1]))['detector']; sys.exit(d['frames_detected'] != 0)" \
  "$OUT/a/table2.json" || { echo "the rerun detected frames again (cache unused)"; exit 1; }
echo "e2e ok"
