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
int64 output_utime  # positions compensated to (us since epoch)
int32 trigger_source_id  # vehicle whose frame produced it (unitless)
int64 trigger_frame_id  # that frame (count)
int16 n_inputs  # valid entries in input_* (count)
int32[17] input_ids  # sources with detections (unitless)
int64[17] input_capture_utime  # their newest capture (us since epoch)
bool[17] input_stale  # too old: not fused
