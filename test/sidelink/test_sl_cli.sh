#!/bin/sh
# The sidelink command lines. cp-slsim: --analytical writes the CSV with the
# exact header and 21 rows, a short simulation prints its seed, --set and the
# named options are the same settings, --print-config shows them, bad or
# unknown flags exit 2 with a one-line reason. cp-chemu: --help prints the
# config table; a bad config file or --set exits 2. Needs CPOBU_BUILD_DIR.
set -u
sim=${CPOBU_BUILD_DIR:?}/bin/cp-slsim
bin=${CPOBU_BUILD_DIR:?}/bin/cp-chemu
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
expect() {  # expected-status description command...
  want=$1; what=$2; shift 2
  "$@" > "$tmp/out" 2> "$tmp/err"; got=$?
  if [ "$got" != "$want" ]; then
    echo "FAIL: $what: exit $got, expected $want"; cat "$tmp/err"; fail=1
  elif [ "$want" = 2 ] && [ "$(wc -l < "$tmp/err")" -lt 1 ]; then
    echo "FAIL: $what: no error message"; fail=1
  else
    echo "ok: $what (exit $got) $(head -1 "$tmp/err")"
  fi
}
expect 0 "analytical CSV" "$sim" --analytical --csv "$tmp/a.csv"
[ "$(head -1 "$tmp/a.csv")" = "distance_m,pdr,p_hd,p_sen,p_pro,p_col" ] || { echo "FAIL: CSV header"; fail=1; }
[ "$(wc -l < "$tmp/a.csv")" = 22 ] || { echo "FAIL: CSV rows"; fail=1; }
grep -q '^300,0.887' "$tmp/a.csv" || { echo "FAIL: PDR at 300 m"; fail=1; }
expect 0 "analytical with HARQ" "$sim" --analytical --harq --csv "$tmp/h.csv"
grep -q '^300,0.94' "$tmp/h.csv" || { echo "FAIL: HARQ PDR at 300 m"; fail=1; }
expect 0 "short simulation" "$sim" --road-m 1500 --density 0.05 --duration-s 1 --warmup-s 0.5 --seed 3 --csv "$tmp/s.csv"
grep -q 'seed=3' "$tmp/out" || { echo "FAIL: seed not printed"; fail=1; }
[ "$(head -1 "$tmp/s.csv")" = "distance_m,pdr,p_hd,p_sen,p_pro,p_col" ] || { echo "FAIL: sim CSV header"; fail=1; }
expect 0 "the same run through --set" "$sim" --set road_m=1500 --set density=0.05 --set duration_s=1 --set warmup_s=0.5 --set seed=3 --csv "$tmp/s2.csv"
cmp -s "$tmp/s.csv" "$tmp/s2.csv" || { echo "FAIL: --set and the named options differ"; fail=1; }
printf 'density = 0.05\nroad_m = 1500\n' > "$tmp/sim.conf"
expect 0 "--config then --set" "$sim" --config "$tmp/sim.conf" --set seed=9 --print-config
grep -q '^density = 0.05' "$tmp/out" && grep -q '^seed = 9' "$tmp/out" || { echo "FAIL: --print-config"; fail=1; }
expect 0 "--help" "$sim" --help
grep -q 'interf_cut_db' "$tmp/out" || { echo "FAIL: --help lacks the settings table"; fail=1; }
expect 2 "unknown flag" "$sim" --bogus 1
expect 2 "non-numeric density" "$sim" --density abc
expect 2 "density out of range" "$sim" --density 2
expect 2 "sub-channels 3" "$sim" --subchannels 3
expect 2 "rate 15 Hz" "$sim" --rate-hz 15
expect 2 "negative seed" "$sim" --seed -4
expect 2 "missing value" "$sim" --csv
expect 2 "stray argument" "$sim" extra
expect 2 "analytical beyond 190 B" "$sim" --analytical --packet-bytes 400
expect 2 "three threads" "$sim" --threads 3
expect 0 "daemon --help" "$bin" --help
grep -q 'bg_density' "$tmp/out" || { echo "FAIL: --help lacks the config table"; fail=1; }
expect 2 "daemon unknown flag" "$bin" --frobnicate
expect 2 "daemon bad --set" "$bin" --set subchannels=3
expect 2 "daemon unknown key" "$bin" --set nope=1
printf 'bg_density = lots\n' > "$tmp/bad.conf"
expect 2 "daemon bad config file" "$bin" --config "$tmp/bad.conf"
expect 2 "daemon missing config file" "$bin" --config "$tmp/none.conf"
expect 2 "daemon bad log level" "$bin" --set log_level=loud
exit $fail
