#!/usr/bin/env bash
# The summary, the report generator and the MCAP export on run folders made
# here with real LCM logs (test/tools/make_synthetic_run.py), no daemons:
# a phase with no evaluated frame says so instead of printing zeros; a daemon
# that died is named in the summary and the report; the bootstrap CI covers
# what it should; lcm2mcap exports every message, counts the malformed ones
# and refuses a file that is not a log.
set -uo pipefail
SRC=${CPOBU_SOURCE_DIR:?} BLD=${CPOBU_BUILD_DIR:?}
PY=${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python
export CPOBU_BUILD_DIR=$BLD
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
passed=0
ok() { echo "ok: $*"; passed=$((passed+1)); }

# 1. No detections: every phase says it has no frames; no table of zeros.
"$PY" "$SRC/test/tools/make_synthetic_run.py" "$T/nodet" --no-detections || fail "synthetic run"
"$PY" "$SRC/tools/demo_summary.py" "$T/nodet" --phases perfect emulated >"$T/nodet.txt" || fail "summary of a run without frames"
[ "$(grep -c 'no ego frame was evaluated in this phase' "$T/nodet.txt")" = 2 ] || { cat "$T/nodet.txt"; fail "phases without frames not said"; }
grep -q 'no frames evaluated in the perfect-channel phase' "$T/nodet.txt" || fail "Table I without frames not said"
grep -A4 '^Table II' "$T/nodet.txt" | grep -q 'no frames evaluated' || fail "Table II without frames not said"
if grep -qE '0\.00 / 0\.000 / 0\.000|^ +(ego|mean_iou|recall) .*0\.000' "$T/nodet.txt"; then cat "$T/nodet.txt"; fail "zeros printed for a phase without frames"; fi
"$PY" "$SRC/tools/report/make_report.py" "$T/nodet" >/dev/null || fail "report of a run without frames"
grep -q 'Table I: no frames evaluated in the perfect-channel phase' "$T/nodet/report.html" || fail "report: Table I without frames"
grep -q 'phase <code>emulated</code>: no ego frame was evaluated' "$T/nodet/report.html" || fail "report: no-frame phase not listed"
ok "a phase without evaluated frames says so (summary and report)"

# 2. A daemon that died mid-run is named, with why, in the summary and the report.
"$PY" "$SRC/test/tools/make_synthetic_run.py" "$T/died" || fail "synthetic run"
echo "mid-run cp-detect 137 4" >"$T/died/emulated/failure.txt"
"$PY" "$SRC/tools/demo_summary.py" "$T/died" --phases perfect emulated >"$T/died.txt" || fail "summary"
grep -q 'PHASE INCOMPLETE: cp-detect killed by signal SIGKILL during mid-run at t = 4 s' "$T/died.txt" \
  || { grep -n INCOMPLETE "$T/died.txt"; fail "death not in the summary"; }
[ "$(grep -c 'PHASE INCOMPLETE' "$T/died.txt")" = 1 ] || fail "death reported for the wrong phase"
"$PY" "$SRC/tools/report/make_report.py" "$T/died" >/dev/null || fail "report"
grep -q 'cp-detect killed by signal SIGKILL during mid-run' "$T/died/report.html" || fail "death not in the report"
ok "a daemon that died is named with its signal"

# 3. With frames: the numbers and their sample sizes reach summary.json, over
# the fixed denominator (make_synthetic_run.py's PEDS: per frame the region
# holds pedestrians 1, 2 and 6 whoever is fused; 3 and 4 are outside it).
"$PY" - "$T/died/summary.json" <<'EOF' || fail "summary numbers"
import json, sys
s = json.load(open(sys.argv[1]))["phases"]["perfect"]
assert s["ego_frames_evaluated"] == 6, s["ego_frames_evaluated"]
assert s["roi"]["pedestrian_frames"] == 18 and s["roi"]["pedestrians"] == 3, s["roi"]
t1 = s["table1"]
for k, tp in (("ego", 6), ("H3", 6), ("ego+H3", 6), ("H5", 12), ("ego+H5", 12)):
    assert (t1[k]["n_gt"], t1[k]["tp"]) == (18, tp), (k, t1[k])
    assert (t1[k]["episodes"], t1[k]["frames"], t1[k]["pedestrians"]) == (1, 6, 3), (k, t1[k])
assert abs(t1["ego"]["precision"] - 0.5) < 1e-9, t1["ego"]          # one hit, one false positive per frame
assert abs(t1["H5"]["precision"] - 1.0) < 1e-9, t1["H5"]            # pedestrian 3 is a real one, outside the region
assert len(s["table1_per_frame"]["ego+H3"]) == 6 and s["table1_per_frame"]["ego"][0][:3] == [3, 1, 2]
# Table II: the ego with the helpers granted at each frame (3 in cycles 0-2, 3 and 5 after)
o = s["table2"]["oracle"]
assert (o["n_gt"], o["tp"], o["n_det"]) == (18, 9, 24), o
assert abs(o["recall"] - 0.5) < 1e-9 and abs(o["precision"] - 0.75) < 1e-9, o
assert [r[1] for r in s["table2_per_frame"]["oracle"]] == [1, 1, 1, 2, 2, 2], s["table2_per_frame"]["oracle"]
g = s["table2"]["ground"]                                            # FUSED: pedestrian 1 found, 3 outside, one miss
assert (g["n_gt"], g["tp"], g["n_det"], g["frames"]) == (18, 6, 18, 6), g
assert abs(g["precision"] - 12 / 18) < 1e-9, g
steps = s["eval_steps"]["oracle_all"]
assert len(steps) == 6 and all(x[:4] == [1, 1, 1, 1] for x in steps), steps
EOF
ok "fixed denominator and per-frame counts for the bootstrap in summary.json"

# 4. The bootstrap: recall of 50 found out of 100 one-pedestrian frames.
"$PY" - "$SRC/tools/report" <<'EOF' || fail "bootstrap"
import sys
sys.path.insert(0, sys.argv[1])
from make_report import bootstrap, T1_COLS
# n_gt, tp, n_det, iou_sum, tp_all: the second kind of frame detects a real
# pedestrian outside the region (not found, yet not a false positive)
rows = [[1, 1, 2, 0.8, 1]] * 50 + [[1, 0, 1, 0.0, 1]] * 50
ci, n = bootstrap(rows, T1_COLS)
assert n == 100
lo, hi = ci["recall"]
assert 0.38 < lo < 0.44 and 0.56 < hi < 0.62, ci["recall"]     # binomial: 0.5 +- 0.098
lo, hi = ci["precision"]                                       # 100 of 150 detections are real pedestrians
assert 0.62 < lo < 0.65 and 0.69 < hi < 0.72, ci["precision"]
assert abs(ci["mean_iou"][0] - 0.8) < 1e-9 and abs(ci["mean_iou"][1] - 0.8) < 1e-9, ci["mean_iou"]
assert bootstrap(rows[:1], T1_COLS) == ({}, 1)                 # one frame: no interval
print("recall CI", ci["recall"], "precision CI", ci["precision"])
EOF
ok "bootstrap CI"

# 5. lcm2mcap: all converted, malformed counted, checked by the mcap reader.
"$SRC/tools/lcm2mcap" "$T/died/emulated/run.lcmlog" >"$T/l2m.txt" || { cat "$T/l2m.txt"; fail "lcm2mcap"; }
[ "$(grep -c 'undecodable' "$T/l2m.txt")" = 2 ] || { cat "$T/l2m.txt"; fail "malformed messages not counted"; }
"$PY" "$SRC/test/tools/check_mcap.py" "$T/died/emulated/run.lcmlog" "$T/died/emulated/run.mcap" || fail "mcap check"
ok "lcm2mcap export checked by the mcap reader"
if "$SRC/tools/lcm2mcap" "$T/none.lcmlog" 2>"$T/err.txt"; then fail "lcm2mcap accepted a missing file"; fi
grep -q 'no such log file' "$T/err.txt" || fail "missing file: $(cat "$T/err.txt")"
head -c 5000 /dev/urandom >"$T/junk.lcmlog"
"$SRC/tools/lcm2mcap" "$T/junk.lcmlog" -o "$T/junk.mcap" >"$T/junk.txt" 2>&1; rc=$?
[ $rc -le 1 ] || { cat "$T/junk.txt"; fail "lcm2mcap on junk exited $rc"; }
if grep -q Traceback "$T/junk.txt"; then cat "$T/junk.txt"; fail "lcm2mcap crashed on junk"; fi
ok "lcm2mcap refuses a missing file and survives junk"
echo "$passed passed, 0 failed"
