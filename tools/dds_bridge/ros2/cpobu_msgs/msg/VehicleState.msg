# Generated from tools/dds_bridge/idl/cpobu_msgs.idl (check_ros2_msgs.py --write);
# same fields, order and units as the LCM type.
int64 utime  # wall-clock stamp (us since epoch)
int64 seq  # per-vehicle sequence number (count)
int32 vehicle_id  # vehicle id (unitless)
int8 role  # 0 helper, 1 ego, 2 background (enum)
float64 sim_time_s  # scenario time (s)
float64 x  # along the road, world frame (m)
float64 y  # lateral, world frame (m)
float64 heading_rad  # heading, 0 = +x, counter-clockwise (rad)
float64 speed_mps  # speed (m/s)
int32 lane  # lane index, 0 = rightmost (unitless)
float64 length_m  # body length (m)
float64 width_m  # body width (m)
