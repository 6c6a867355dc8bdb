#!/usr/bin/env bash
# cp-select bad-input test (docs/selection.md section 12): every kind of bad
# input exits 2 with exactly one line on stderr naming the field or flag;
# a good instance exits 0 with one JSON object. usage: cp_select_cli.sh CP_SELECT
set -u
BIN=${1:?usage: cp_select_cli.sh path/to/cp-select}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0

veh() { # id x [extra json]
  printf '{"id": %s, "x": %s, "lane": 0, "speed_mps": 10, "beta": 0.1, "mean_delay_ms": 20, "demand_bits": 80000%s}' "$1" "$2" "${3:-}"
}
good_body() { printf '"M": 2, "vehicles": [%s, %s, %s]' "$(veh 1 10)" "$(veh 2 40)" "$(veh 3 70)"; }

# expect_bad NAME WANT_IN_STDERR ARGS...
expect_bad() {
  local name=$1 want=$2; shift 2
  "$BIN" "$@" >"$T/out" 2>"$T/err"
  local rc=$? lines
  lines=$(wc -l <"$T/err")
  if [ "$rc" -ne 2 ] || [ "$lines" -ne 1 ] || ! grep -qF -- "$want" "$T/err" || [ -s "$T/out" ]; then
    echo "FAIL $name: rc=$rc lines=$lines stderr='$(cat "$T/err")' (want exit 2, one line with '$want', no stdout)"
    fails=$((fails + 1))
  else
    echo "ok   $name: $(cat "$T/err")"
  fi
}
file() { printf '%s' "$2" >"$T/$1.json"; echo "$T/$1.json"; }

# good run
printf '{%s}' "$(good_body)" >"$T/good.json"
if out=$("$BIN" --instance "$T/good.json" --algo exact 2>"$T/err") && [ ! -s "$T/err" ] \
   && printf '%s' "$out" | grep -q '^{"algo": "exact".*"selected": \[.*"grants": \[.*"deadline_hit": false.*}$'; then
  echo "ok   good instance: $out"
else
  echo "FAIL good instance: $out $(cat "$T/err")"; fails=$((fails + 1))
fi
"$BIN" --instance "$T/good.json" --deadline-us 2000 --seed 5 --pop 16 --generations 10 --stall 0 --alloc ga --joint >/dev/null \
  || { echo "FAIL all flags"; fails=$((fails + 1)); }

# --evaluate scores a given set on the whole instance: the exact solver's
# choice scores its F, and a worse set scores less.
F_of() { printf '%s' "$1" | grep -o '"F": [0-9.e-]*' | cut -d' ' -f2; }
best=$("$BIN" --instance "$T/good.json" --algo exact)
ids=$(printf '%s' "$best" | grep -o '"selected": \[[0-9, ]*\]' | grep -o '[0-9][0-9, ]*' | tr -d ' ')
ev=$("$BIN" --instance "$T/good.json" --evaluate "$ids")
other=$("$BIN" --instance "$T/good.json" --evaluate 3)
if [ -n "$ids" ] && [ "$(F_of "$ev")" = "$(F_of "$best")" ] && printf '%s' "$ev" | grep -q '"evaluations": 1,' \
   && awk -v a="$(F_of "$other")" -v b="$(F_of "$best")" 'BEGIN { exit !(a < b) }'; then
  echo "ok   --evaluate $ids: F $(F_of "$ev") as solved; {3}: $(F_of "$other")"
else
  echo "FAIL --evaluate: solved $best; evaluated $ev; {3}: $other"; fails=$((fails + 1))
fi

# --cycle seeds as cp-obu's decision of that cycle does: reproducible per
# cycle, a fresh draw across cycles (random over 6 helpers, M 2: 15 sets).
printf '{"M": 2, "vehicles": [%s, %s, %s, %s, %s, %s]}' "$(veh 1 10)" "$(veh 2 20)" "$(veh 3 30)" "$(veh 4 40)" \
  "$(veh 5 50)" "$(veh 6 60)" >"$T/six.json"
sel() { "$BIN" --instance "$T/six.json" --algo random --seed 7 "$@" | grep -o '"selected": \[[0-9, ]*\]'; }
by_cycle=$(for k in 0 1 2 3 4 5 6 7; do sel --cycle "$k"; done | sort -u | wc -l)
plain=$(for k in 0 1 2 3 4 5 6 7; do sel; done | sort -u | wc -l)
if [ "$(sel --cycle 3)" = "$(sel --cycle 3)" ] && [ "$by_cycle" -ge 3 ] && [ "$plain" = 1 ]; then
  echo "ok   --cycle: the same cycle the same draw, $by_cycle distinct sets over 8 cycles (without: $plain)"
else
  echo "FAIL --cycle: $by_cycle distinct sets over 8 cycles, $plain without"; fails=$((fails + 1))
fi

expect_bad "missing file" "nope.json: cannot open" --instance "$T/nope.json"
expect_bad "empty file" "empty file" --instance "$(file empty '')"
expect_bad "malformed JSON" "malformed JSON at line" --instance "$(file malformed '{"M": 3, "vehicles": [}')"
expect_bad "trailing garbage" "malformed JSON" --instance "$(file trailing "{$(good_body)} x")"
expect_bad "not an object" "top level: not an object" --instance "$(file array '[1, 2]')"
expect_bad "M wrong type" "M: expected an integer" --instance "$(file mtype '{"M": "3", "vehicles": []}')"
expect_bad "M fractional" "M: expected an integer" --instance "$(file mfrac '{"M": 2.5, "vehicles": []}')"
expect_bad "M negative" "M: -1" --instance "$(file mneg '{"M": -1, "vehicles": []}')"
expect_bad "M missing" "M: missing" --instance "$(file mmiss '{"vehicles": []}')"
expect_bad "vehicles missing" "vehicles: missing" --instance "$(file vmiss '{"M": 1}')"
expect_bad "vehicles not array" "vehicles: not an array" --instance "$(file varr '{"M": 1, "vehicles": {}}')"
expect_bad "beta >= 1" "vehicles[1].beta: 1 outside [0, 1)" --instance "$(file beta "{\"M\": 2, \"vehicles\": [$(veh 1 10), {\"id\": 2, \"x\": 5, \"beta\": 1.0}]}")"
expect_bad "beta wrong type" "vehicles[0].beta: expected a number" --instance "$(file betat "{\"M\": 2, \"vehicles\": [{\"id\": 1, \"x\": 3, \"beta\": \"low\"}]}")"
expect_bad "negative speed" "vehicles[0].speed_mps" --instance "$(file speed "{\"M\": 2, \"vehicles\": [{\"id\": 1, \"x\": 3, \"speed_mps\": -2}]}")"
expect_bad "negative delay" "vehicles[0].mean_delay_ms" --instance "$(file delay "{\"M\": 2, \"vehicles\": [{\"id\": 1, \"x\": 3, \"mean_delay_ms\": -2}]}")"
expect_bad "negative demand" "vehicles[0].demand_bits" --instance "$(file demand "{\"M\": 2, \"vehicles\": [{\"id\": 1, \"x\": 3, \"demand_bits\": -1}]}")"
expect_bad "negative slots" "rb.slots" --instance "$(file slots '{"M": 2, "rb": {"slots": -5}, "vehicles": []}')"
expect_bad "slots wrong type" "rb.slots: expected an integer" --instance "$(file slotst '{"M": 2, "rb": {"slots": true}, "vehicles": []}')"
expect_bad "candidate wrong type" "vehicles[0].candidate: expected true or false" --instance "$(file cand "{\"M\": 2, \"vehicles\": [{\"id\": 1, \"x\": 3, \"candidate\": 1}]}")"
expect_bad "coverage unknown" "coverage: expected" --instance "$(file cov '{"M": 2, "coverage": "max", "vehicles": []}')"
expect_bad "unknown key" "weights.blurr: unknown key" --instance "$(file key '{"M": 2, "weights": {"blurr": 1}, "vehicles": []}')"
expect_bad "repeated key" "M: repeated key" --instance "$(file rep '{"M": 2, "M": 3, "vehicles": []}')"
expect_bad "id missing" "vehicles[0].id: missing" --instance "$(file idm '{"M": 2, "vehicles": [{"x": 1}]}')"
expect_bad "duplicate ids" "vehicles[1].id: duplicate id 4" --instance "$(file dup "{\"M\": 2, \"vehicles\": [$(veh 4 10), $(veh 4 20)]}")"
many=$(for i in $(seq 0 64); do veh "$i" "$i"; [ "$i" -lt 64 ] && printf ', '; done)
expect_bad "too many vehicles" "vehicles: 65 vehicles, capacity is 64" --instance "$(file many "{\"M\": 2, \"vehicles\": [$many]}")"
expect_bad "unknown flag" "unknown option '--fast'" --instance "$T/good.json" --fast
expect_bad "missing --instance" "--instance: missing"
expect_bad "flag without value" "--seed: needs a value" --instance "$T/good.json" --seed
expect_bad "bad --algo" "--algo: unknown algorithm 'best'" --instance "$T/good.json" --algo best
expect_bad "bad --alloc" "--alloc: unknown allocation 'fair'" --instance "$T/good.json" --alloc fair
expect_bad "bad --pop" "--pop: '500'" --instance "$T/good.json" --pop 500
expect_bad "bad --generations" "--generations: '0'" --instance "$T/good.json" --generations 0
expect_bad "bad --stall" "--stall: 'x'" --instance "$T/good.json" --stall x
expect_bad "bad --seed" "--seed: '-3'" --instance "$T/good.json" --seed -3
expect_bad "bad --cycle" "--cycle: '-2'" --instance "$T/good.json" --cycle -2
expect_bad "bad --evaluate" "--evaluate: '1,'" --instance "$T/good.json" --evaluate 1,
expect_bad "--evaluate not a candidate" "--evaluate: an id is not a candidate" --instance "$T/good.json" --evaluate 1,9
expect_bad "--evaluate more than M" "--evaluate: an id is not a candidate" --instance "$T/good.json" --evaluate 1,2,3
expect_bad "bad --deadline-us" "--deadline-us: '10ms'" --instance "$T/good.json" --deadline-us 10ms
big=$(for i in $(seq 0 59); do veh "$i" "$((i * 5))"; [ "$i" -lt 59 ] && printf ', '; done)
expect_bad "joint too large" "too many subsets" --instance "$(file big "{\"M\": 8, \"vehicles\": [$big]}")" --algo exact --joint

# need mode: a good instance, then its inputs broken one at a time
need='"objective": "need", "visibility_m": 30, "need": {"sidewalks": [{"lo_m": 5, "hi_m": 7, "density_per_m2": 0.02}], "sightings": [{"x": 50, "y": 1, "age_s": 1}]}'
printf '{%s, %s}' "$(good_body)" "$need" >"$T/need.json"
if out=$("$BIN" --instance "$T/need.json" --algo exact 2>"$T/err") && [ ! -s "$T/err" ] \
   && printf '%s' "$out" | grep -q '"objective": "need", "need_covered": [0-9.e-]*, "need_total": [0-9.e-]*, "grid_cells": 525'; then
  echo "ok   need instance: $out"
else
  echo "FAIL need instance: $out $(cat "$T/err")"; fails=$((fails + 1))
fi
nb() { printf '{"M": 2, "objective": "need", %s, "vehicles": [%s]}' "$1" "${2:-$(veh 1 10)}"; }
expect_bad "objective unknown" "objective: expected \"paper\" or \"need\"" --instance "$(file obj '{"M": 2, "objective": "best", "vehicles": []}')"
expect_bad "urgency unknown" "need.urgency: expected" --instance "$(file urg "$(nb '"need": {"urgency": "soon"}')")"
expect_bad "need unknown key" "need.cell_m: unknown key" --instance "$(file nkey "$(nb '"need": {"cell_m": 2}')")"
expect_bad "grid too fine" "need.cell_x_m: 1500 cells along x" --instance "$(file fine "$(nb '"need": {"cell_x_m": 0.1}')")"
expect_bad "band reversed" "need.sidewalks[0].hi_m" --instance "$(file band "$(nb '"need": {"sidewalks": [{"lo_m": 3, "hi_m": 1, "density_per_m2": 0.1}]}')")"
expect_bad "band missing field" "need.crossings[0].density_per_m2: missing" --instance "$(file bandm "$(nb '"need": {"crossings": [{"lo_m": 3, "hi_m": 5}]}')")"
expect_bad "sightings not array" "need.sightings: not an array" --instance "$(file sna "$(nb '"need": {"sightings": {}}')")"
sights=$(for i in $(seq 0 64); do printf '{"x": %s, "y": 0}' "$i"; [ "$i" -lt 64 ] && printf ', '; done)
expect_bad "too many sightings" "need.sightings: 65 entries, capacity is 64" --instance "$(file sman "$(nb "\"need\": {\"sightings\": [$sights]}")")"
expect_bad "negative age" "need.sightings[0].age_s" --instance "$(file age "$(nb '"need": {"sightings": [{"x": 1, "y": 0, "age_s": -2}]}')")"
expect_bad "hfov out of range" "vehicles[0].hfov_deg: 200" --instance "$(file fov "$(nb '"need": {}' "$(veh 1 10 ', "hfov_deg": 200')")")"
expect_bad "frame delivery > 1" "vehicles[0].frame_delivery" --instance "$(file fd "$(nb '"need": {}' "$(veh 1 10 ', "frame_delivery": 1.5')")")"
expect_bad "frame count fractional" "vehicles[0].frame_count: expected an integer" --instance "$(file fc "$(nb '"need": {}' "$(veh 1 10 ', "frame_count": 2.5')")")"

if [ "$fails" -ne 0 ]; then echo "$fails failure(s)"; exit 1; fi
echo "all cp-select bad-input checks passed"
