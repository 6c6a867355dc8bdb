# Generated from tools/dds_bridge/idl/cpobu_msgs.idl (check_ros2_msgs.py --write);
# same fields, order and units as the LCM type.
int64 utime  # wall-clock stamp (us since epoch)
int64 seq  # per-detector sequence number (count)
int32 ego_id  # ego that ran the detector (unitless)
int32 source_id  # vehicle whose camera took the frame (unitless)
int64 frame_id  # that camera's frame number (count)
int64 capture_utime  # capture time (us since epoch)
float32 missing_fraction  # fraction lost on the air (0..1)
float32 pre_ms  # preprocess time (ms)
float32 forward_ms  # network forward time (ms)
float32 post_ms  # decode + NMS time (ms)
int16 n  # valid entries in dets (count)
Detection[64] dets
