# Generated from tools/dds_bridge/idl/cpobu_msgs.idl (check_ros2_msgs.py --write);
# same fields, order and units as the LCM type.
int64 utime  # wall-clock stamp (us since epoch)
int64 seq  # grant sequence = ego cycle (count)
int32 ego_id  # granting vehicle (unitless)
int64 request_id  # help request closed (count)
int16 n_helpers  # valid entries in helper_ids and slots (count)
int32[16] helper_ids  # selected helpers (unitless)
int32[16] slots  # slots per period per helper (count)
int32 slot_bits  # bits one slot carries (bit)
int32 period_ms  # grant period (ms)
int64 valid_from_utime  # start of validity (us since epoch)
int64 valid_until_utime  # end of validity (us since epoch)
