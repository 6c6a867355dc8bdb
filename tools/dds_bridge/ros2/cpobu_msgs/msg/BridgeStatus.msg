# Generated from tools/dds_bridge/idl/cpobu_msgs.idl (check_ros2_msgs.py --write);
# same fields, order and units as the LCM type.
int64 utime  # wall-clock stamp (us since epoch)
int64 seq  # report number (count)
int32 n_routes  # configured routes (count)
int64 lcm_to_dds  # forwarded LCM -> DDS (count)
int64 dds_to_lcm  # forwarded DDS -> LCM (count)
int64 dropped  # dropped (count)
int64 conversion_errors  # failed decode or convert (count)
int64 deadline_missed  # DDS deadline misses (count)
int64 loops_suppressed  # own injections not sent back (count)
