#!/bin/sh
# tools/bench/sidelink.sh: the sidelink benchmarks (numbers for the report).
# 1. Offline speed: vehicle-seconds simulated per wall second (and per CPU
#    second) for 100, 500 and 1000 vehicles on a 5 km, 3-lane highway at
#    10 Hz; target: 500 vehicles >= 10x real time on one core.
# 2. Live daemon: added delivery latency p50/p99 with 10 OBUs beaconing at
#    10 Hz plus frame traffic (bench_sl_live, inside tools/netns.sh), with
#    normal scheduling and with rt_priority=20; target p99 <= 2 ms.
# Env: BUILD (build), SIM_S (10), BENCH_S (20). Results also go to
# $BUILD/bench/sidelink.txt.
set -eu
here=$(cd "$(dirname "$0")/../.." && pwd)
build=${BUILD:-$here/build}
sim_s=${SIM_S:-10}
chemu=$build/bin/cp-chemu
[ -x "$chemu" ] || { echo "bench/sidelink.sh: $chemu not built" >&2; exit 2; }
mkdir -p "$build/bench"
out=$build/bench/sidelink.txt
{
  echo "# sidelink benchmarks $(date -u +%Y-%m-%dT%H:%MZ) $(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo '?'), load: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"
  for n in 100 500 1000; do
    dens=$(awk -v n="$n" 'BEGIN { printf "%.4f", n / 5000 }')
    line=$("$chemu" --simulate --density "$dens" --road-m 5000 --lanes 3 --duration-s "$sim_s" \
           --warmup-s 2 --seed 1 | grep '^speed')
    echo "offline vehicles=$n $line"
  done
  for rt in 0 20; do
    BENCH_RT=$rt BENCH_S=${BENCH_S:-20} CPOBU_BUILD_DIR=$build \
      "$here/tools/netns.sh" "$build/test/bench_sl_live" 2>/dev/null | grep '^bench_sl_live' |
      sed "s/^/rt_priority=$rt /"
  done
} | tee "$out"
