#!/usr/bin/env bash
# Faults: restarts, one after the other, of a streaming helper, the camera
# (cp-world: frame ids and the scene start over), the sidelink emulator and
# the ego. Each must be recovered within two cycles (check_faults.py --restarts).
. "$(dirname "$0")/fault_lib.sh"
OBU_SETS+=(--set max_helpers=2)
bring_up
restart() { stop_clean "$1"; sleep 1; "$2" "${@:3}"; sleep 8; }
sleep 7
H=$(granted_helper); H=${H:-1}
restart "cp-obu.$H" start_obu "$H" helper
restart cp-world start_world
restart cp-chemu start_chemu
restart cp-obu.0 start_obu 0 ego
finish --restarts
