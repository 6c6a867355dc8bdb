#!/usr/bin/env bash
# cp-world CLI: bad input exits 2 with the field named; export + replay run
# from the command line; live mode stops cleanly on SIGTERM with its counters.
set -uo pipefail
BIN=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
n_pass=0
ok() { n_pass=$((n_pass + 1)); echo "ok: $*"; }

"$BIN" --help | grep -q -- "--export DIR" || fail "--help"
ok "--help"
"$BIN" --bogus 2>"$T/e"; [ $? -eq 2 ] && grep -q "unknown option '--bogus'" "$T/e" || fail "unknown option"
ok "unknown option exits 2"
"$BIN" --scenario /nonexistent.json --export "$T/x" 2>"$T/e"; [ $? -eq 2 ] && grep -q "/nonexistent.json: cannot open" "$T/e" || fail "missing file"
ok "missing scenario exits 2"
cat > "$T/bad.json" <<'J'
{"format": "cpobu-scenario", "version": 1, "vehicles": [{"id": 0, "speed_mps": -2}]}
J
"$BIN" --scenario "$T/bad.json" --export "$T/x" 2>"$T/e"; rc=$?
[ $rc -eq 2 ] && grep -q "vehicles\[0\].speed_mps: must be >= 0" "$T/e" || { cat "$T/e"; fail "negative speed (rc $rc)"; }
ok "negative speed exits 2 naming vehicles[0].speed_mps"

cat > "$T/nocam.json" <<'J'
{"format": "cpobu-scenario", "version": 1, "vehicles": [{"id": 0, "speed_mps": 2}]}
J
"$BIN" --scenario "$T/nocam.json" --export "$T/nc" 2>"$T/e"; [ $? -eq 2 ] && grep -q "no vehicle has a camera" "$T/e" || fail "export without cameras"
ok "export without cameras exits 2"

cat > "$T/s.json" <<'J'
{"format": "cpobu-scenario", "version": 1, "name": "cli", "duration_s": 1, "rate_hz": 10, "camera_hz": 5,
 "camera_defaults": {"width": 160, "height": 120},
 "vehicles": [{"id": 0, "role": "ego", "speed_mps": 5, "camera": true},
              {"id": 1, "role": "helper", "lane": 1, "s_m": 10, "speed_mps": 5, "camera": true}],
 "pedestrians": [{"id": 0, "path": [[30, -5]]}]}
J
# A valid scenario, so only the flag's value can fail: a word, below 0, above 1000.
for case in "fast|cp-world: --realtime-factor: 'fast' is not a number" \
            "-1|cp-world: --realtime-factor: -1 outside [0, 1000]" \
            "1001|cp-world: --realtime-factor: 1001 outside [0, 1000]"; do
  v=${case%%|*} want=${case#*|}
  "$BIN" --scenario "$T/s.json" --live --lcm memq:// --duration 0.1 --realtime-factor "$v" 2>"$T/e"; rc=$?
  [ $rc -eq 2 ] && [ "$(cat "$T/e")" = "$want" ] || { cat "$T/e"; fail "--realtime-factor $v (rc $rc, want '$want')"; }
done
ok "bad --realtime-factor (fast, -1, 1001) exits 2 naming the flag, on a valid scenario"
"$BIN" --scenario "$T/s.json" --export "$T/ds" --frames 3 --log-level warn || fail "export"
[ "$(ls "$T/ds/cam_0" | wc -l)" = 3 ] && [ -f "$T/ds/cam_1.json" ] || fail "export layout"
grep -q '"name":"person"' "$T/ds/cam_0.json" || fail "COCO categories"
ok "export writes 3 frames per camera and COCO"
"$BIN" --scenario "$T/s.json" --export "$T/ds" --frames 1 2>"$T/e"; [ $? -ne 0 ] && grep -q "not empty" "$T/e" || fail "export into non-empty dir"
ok "export refuses a non-empty folder"
"$BIN" --replay "$T/ds" --lcm memq:// --realtime-factor 0 2>"$T/e" || { cat "$T/e"; fail "replay"; }
grep -q "frames 6 truths 6 states 12" "$T/e" || { cat "$T/e"; fail "replay counters"; }
ok "replay publishes 6 frames, 6 truths, 12 states (6 ticks: the two cameras are staggered by one tick)"

"$BIN" --scenario "$T/s.json" --live --lcm memq:// --duration 600 2>"$T/live" &
pid=$!
for _ in $(seq 100); do grep -q "scenario cli" "$T/live" && break; sleep 0.1; done
sleep 4   # the first ticks come after the renderer is up, slow on a loaded machine
kill -TERM $pid
wait $pid; rc=$?
[ $rc -eq 0 ] || { cat "$T/live"; fail "live exit $rc after SIGTERM"; }
grep -q "live done: ticks [1-9][0-9]* .*(signal)" "$T/live" || { cat "$T/live"; fail "live stop report"; }
ok "live stops on SIGTERM with exit 0: $(grep -o 'ticks [0-9]* camera_ticks [0-9]*.*slips [0-9]*' "$T/live")"
echo "$n_pass passed, 0 failed"
