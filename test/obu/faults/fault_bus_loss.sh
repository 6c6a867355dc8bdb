#!/usr/bin/env bash
# Fault: the ego is stopped (SIGSTOP) for 1.5 s while two helpers stream to
# it, so its socket buffer overflows and the bus drops deliveries. The ego
# must tell that loss from the air's by cp-chemu's numbering (ota rx_seq),
# report it, and keep deciding (check_faults.py --bus-loss).
. "$(dirname "$0")/fault_lib.sh"
OBU_SETS+=(--set max_helpers=2)
bring_up
sleep 7
pause cp-obu.0
sleep 1.5
resume cp-obu.0
sleep 4
finish --bus-loss cp-obu.0
