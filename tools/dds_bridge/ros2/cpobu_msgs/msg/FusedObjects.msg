# Generated from tools/dds_bridge/idl/cpobu_msgs.idl (check_ros2_msgs.py --write);
# same fields, order and units as the LCM type.
int64 utime  # wall-clock stamp (us since epoch)
int64 seq  # fusion cycle number (count)
int32 ego_id  # ego (unitless)
int64 ego_frame_id  # anchoring ego frame (count)
int64 oldest_capture_utime  # oldest frame used (us since epoch)
int16 n_frames  # frames fused (count)
int16 n  # valid entries in objects (count)
FusedObject[64] objects
