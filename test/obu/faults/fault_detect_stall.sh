#!/usr/bin/env bash
# Fault: cp-detect stopped (SIGSTOP) for 5 s, then resumed. FUSED must be
# fresh again within 1 s and its memory must not grow (check_faults.py --stall).
. "$(dirname "$0")/fault_lib.sh"
OBU_SETS+=(--set max_helpers=2)
bring_up detect
sleep 12
R0=$(rss_kb cp-detect)
pause cp-detect
sleep 5
resume cp-detect
sleep 6
R1=$(rss_kb cp-detect)
finish --stall cp-detect --rss0 "${R0:-0}" --rss1 "${R1:-0}"
