#!/usr/bin/env bash
# Fault: the helper that is streaming is SIGKILLed mid-frame. Its partial
# frame must close within frame_idle_ms (+ 50 ms of scheduling slack on the
# loaded machine), a replacement must be decided within one cycle of the
# kill, and the first cycle that hears the Acks of two live helpers must
# select them (check_faults.py --kill-helper).
. "$(dirname "$0")/fault_lib.sh"
OBU_SETS+=(--set max_helpers=2)
bring_up
sleep 8
H=$(granted_helper)
[ -n "$H" ] || { echo "fault test: no helper was granted in 8 s"; finish --kill-helper 1; }
kill_hard "cp-obu.$H"
sleep 5
finish --kill-helper "$H"
