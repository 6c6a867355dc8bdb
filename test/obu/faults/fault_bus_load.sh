#!/usr/bin/env bash
# Fault: twice the nominal LCM load. With the bed running (detector on),
# tools/bus_load.py measures the bus for 3 s and then publishes as much
# again, in the bus's own mix of sizes, for 10 s. Whatever the daemons'
# sockets drop must be counted per channel from the numbering, apart from
# the air's losses, and reported at the stop; the ego keeps deciding
# (check_faults.py --bus-load). The ego reads through a 64 kB socket buffer
# (a small board's), so that the load makes some drops for it to count; on
# this machine the others' default buffers lose nothing at twice the load.
. "$(dirname "$0")/fault_lib.sh"
EGO_LCM_URL="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=65536"
OBU_SETS+=(--set max_helpers=2)
bring_up detect
sleep 6
"$PY" "$SRC/tools/bus_load.py" --measure 3 --duration 10 --factor 1 --out "$OUT/bus_load.json" \
  >>"$OUT/logs/bus-load.log" 2>&1 || echo "fault test: bus_load.py failed" >&2
sleep 2
finish --bus-load
