# Generated from tools/dds_bridge/idl/cpobu_msgs.idl (check_ros2_msgs.py --write);
# same fields, order and units as the LCM type.
int32 object_id  # fused object index within the output (unitless)
float64 x  # ahead of the ego (m)
float64 y  # left of the ego (m)
float64 world_x  # world frame x (m)
float64 world_y  # world frame y (m)
float32 confidence  # merged confidence (0..1)
int8 n_sources  # valid entries in source_ids (count)
int32[8] source_ids  # merged vehicles (unitless)
bool in_ego_image  # the re-projected box lies in the ego image
float32[4] box  # x, y, w, h in the ego image (px)
int64 capture_utime  # newest merged detection's capture (us since epoch)
float32 age_ms  # output_utime - capture_utime (ms)
float32 vx  # world-frame velocity, x (m/s)
float32 vy  # world-frame velocity, y (m/s)
