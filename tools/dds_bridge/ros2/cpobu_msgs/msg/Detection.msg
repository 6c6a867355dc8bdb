# Generated from tools/dds_bridge/idl/cpobu_msgs.idl (check_ros2_msgs.py --write);
# same fields, order and units as the LCM type.
float32 x  # left edge (px)
float32 y  # top edge (px)
float32 w  # width (px)
float32 h  # height (px)
float32 score  # detector confidence (0..1)
int16 class_id  # COCO class id, 0 = person (unitless)
