#!/bin/sh
# tools/bench/sidelink.sh: the sidelink benchmarks (CTest label bench).
# 1. Offline cost curve (cp-slsim, 10 Hz, 3 lanes): vehicle-seconds per wall
#    and per CPU second and peak resident memory at 100, 500, 1000, 2000 and
#    5000 vehicles, on a 5 km ring (the density grows with the count) and at
#    a fixed 0.1 veh/m (the road grows), with 1 and 2 threads. Target: 1000
#    vehicles >= 10x real time on one core.
# 2. The interference cut: paired runs (same seed) with and without it on a
#    long road, PDR difference per distance bin.
# 3. Live daemon: added delivery latency with 10 OBUs (bench_sl_live inside
#    tools/netns.sh), normal scheduling and rt_priority=20.
# Env: BUILD (build), SIM_S (10), BENCH_S (20), LIVE (1: run part 3).
# Results also go to $BUILD/bench/sidelink.txt.
set -eu
here=$(cd "$(dirname "$0")/../.." && pwd)
build=${BUILD:-$here/build}
sim_s=${SIM_S:-10}
sim=$build/bin/cp-slsim
[ -x "$sim" ] || { echo "bench/sidelink.sh: $sim not built" >&2; exit 2; }
mkdir -p "$build/bench"
out=$build/bench/sidelink.txt
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

one() {  # label vehicles road threads
  dens=$(awk -v n="$2" -v r="$3" 'BEGIN { printf "%.6f", n / r }')
  /usr/bin/time -f 'maxrss_kb=%M' -o "$tmp/time" "$sim" --density "$dens" --road-m "$3" \
    --lanes 3 --duration-s "$sim_s" --warmup-s 2 --seed 1 --threads "$4" > "$tmp/log"
  echo "$1 vehicles=$2 road_m=$3 threads=$4 $(grep '^speed' "$tmp/log" | cut -d' ' -f2-) $(cat "$tmp/time") $(grep -o 'cbr=[0-9.]*' "$tmp/log" | head -1)"
}

{
  echo "# sidelink benchmarks $(date -u +%Y-%m-%dT%H:%MZ) $(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo '?'), load: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"
  for n in 100 500 1000 2000 5000; do
    one ring5km "$n" 5000 1
  done
  for n in 1000 5000; do
    one ring5km "$n" 5000 2
  done
  for n in 500 1000 2000 5000; do
    one fixed0.1 "$n" "$((n * 10))" 1
  done
  for cut in 33 0; do   # the cut (default 33 dB) against none, 0.3 veh/m, S = 2, 14 km
    "$sim" --density 0.3 --subchannels 2 --road-m 14000 --duration-s "$sim_s" --warmup-s 2 \
      --seed 1 --set interf_cut_db=$cut --csv "$tmp/cut$cut.csv" > "$tmp/cut$cut.log"
    echo "cut_db=$cut $(grep '^speed' "$tmp/cut$cut.log" | cut -d' ' -f2-) $(grep -o 'interf_cut_m=[0-9]*' "$tmp/cut$cut.log")"
  done
  paste -d, "$tmp/cut33.csv" "$tmp/cut0.csv" | awk -F, 'NR > 1 { d = ($2 - $8) * 100; s += (d < 0 ? -d : d); if ((d < 0 ? -d : d) > m) m = (d < 0 ? -d : d); n++ }
    END { printf "cut effect on PDR: mean |diff| %.3f points, max %.3f points over %d bins\n", s / n, m, n }'
  if [ "${LIVE:-1}" = 1 ]; then
    for rt in 0 20; do
      BENCH_RT=$rt BENCH_S=${BENCH_S:-20} CPOBU_BUILD_DIR=$build \
        "$here/tools/netns.sh" "$build/test/bench_sl_live" 2>/dev/null | grep '^bench_sl_live' |
        sed "s/^/rt_priority=$rt /"
    done
  fi
} | tee "$out"
