# Generated from tools/dds_bridge/idl/cpobu_msgs.idl (check_ros2_msgs.py --write);
# same fields, order and units as the LCM type.
int64 utime  # wall-clock stamp of publication (us since epoch)
int64 seq  # per-camera sequence number (count)
int32 vehicle_id  # camera owner (unitless)
int64 frame_id  # frame number (count)
int64 capture_utime  # capture time (us since epoch)
float64 sim_time_s  # scenario time of capture (s)
float64 speed_mps  # vehicle speed at capture (m/s)
CameraModel camera  # intrinsics and pose at capture
int32 jpeg_size  # length of jpeg (bytes), equals jpeg.length
uint8[] jpeg  # baseline JPEG image
