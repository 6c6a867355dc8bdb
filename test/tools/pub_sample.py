"""Publishes N vehicle_state_t and N ota_packet_t (with an inner beacon) on
the default LCM URL; used by test_log_roundtrip.sh."""
import os
import sys
import time

sys.path.insert(0, os.path.join(os.environ["CPOBU_BUILD_DIR"], "lcmtypes", "python"))
import lcm  # noqa: E402
from cp import beacon_t, ota_packet_t, vehicle_state_t  # noqa: E402

n = int(sys.argv[1])
lc = lcm.LCM()
for i in range(n):
    s = vehicle_state_t()
    s.vehicle_id, s.seq, s.x, s.speed_mps = 7, i, 10.0 * i, 13.5
    lc.publish("VEH_STATE_7", s.encode())
    b = beacon_t()
    b.vehicle_id, b.seq, b.request_id = 7, i, -1
    inner = b.encode()
    p = ota_packet_t()
    p.src_id, p.dst_id, p.seq, p.len = 7, -1, i, len(inner)
    p.air_bytes = len(inner)
    p.data = list(inner) + [0] * (ota_packet_t.MAX_BYTES - len(inner))
    p.data = bytes(p.data)
    lc.publish("OTA_TX", p.encode())
    time.sleep(0.01)
