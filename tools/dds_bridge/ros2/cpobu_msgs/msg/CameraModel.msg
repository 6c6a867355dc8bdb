# Generated from tools/dds_bridge/idl/cpobu_msgs.idl (check_ros2_msgs.py --write);
# same fields, order and units as the LCM type.
int32 width  # image width (px)
int32 height  # image height (px)
float64 fx  # focal length x (px)
float64 fy  # focal length y (px)
float64 cx  # principal point x (px)
float64 cy  # principal point y (px)
float64[3] position  # camera centre, world frame (m)
float64[9] rotation  # camera-to-world rotation, row-major (unitless)
float64 exposure_s  # exposure time (s)
float64 pixel_m  # pixel pitch (m)
