# Generated from tools/dds_bridge/idl/cpobu_msgs.idl (check_ros2_msgs.py --write);
# same fields, order and units as the LCM type.
int32 tx_id  # transmitter (unitless)
int32 rx_id  # receiver (unitless)
float32 distance_m  # mean distance (m)
int32 sent  # packets transmitted (count)
int32 delivered  # packets delivered (count)
int32 lost_hd  # lost to half duplex (count)
int32 lost_sen  # lost below sensing power (count)
int32 lost_pro  # lost to propagation (count)
int32 lost_col  # lost to collision (count)
