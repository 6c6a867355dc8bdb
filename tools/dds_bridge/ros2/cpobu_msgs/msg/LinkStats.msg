# Generated from tools/dds_bridge/idl/cpobu_msgs.idl (check_ros2_msgs.py --write);
# same fields, order and units as the LCM type.
int64 utime  # wall-clock stamp (us since epoch)
int64 seq  # report number (count)
float64 period_s  # period the counters cover (s)
float32 cbr  # channel busy ratio (0..1)
int32 n_background  # background vehicles (count)
int64 rx_malformed  # malformed OTA messages, cumulative (count)
int64 rx_unknown_sender  # unknown senders, cumulative (count)
float32 late_p50_us  # delivery lateness, median (us)
float32 late_p99_us  # delivery lateness, 99th percentile (us)
float32 late_max_us  # delivery lateness, maximum (us)
int16 n_links  # valid entries in links (count)
LinkStat[128] links
