"""Publisher/listener for the live cp-detect test (live_detect.sh): sends
CAM_<ego> frames, HELPER_FRAME_<ego> frames, GT for both vehicles and some
malformed messages over LCM udpm (inside tools/netns.sh), and counts what
cp-detect publishes. Prints 'dets N fused N eval N' and exits 0 when every
kind arrived, 1 otherwise."""
import math
import os
import select
import sys
import time

import lcm

sys.path.insert(0, os.path.join(os.environ["CPOBU_BUILD_DIR"], "lcmtypes", "python"))
from cp import (camera_frame_t, camera_model_t, detections_t, eval_metrics_t,  # noqa: E402
                fused_objects_t, ground_truth_t, gt_pedestrian_t, helper_frame_t)

EGO, HELPER = 1, 4
testdata = sys.argv[1]
jpeg = open(os.path.join(testdata, "zidane.jpg"), "rb").read()
W, H = 1280, 720


def camera(x, y):
    c = camera_model_t()
    c.width, c.height = W, H
    c.fx = c.fy = (W / 2) / math.tan(math.radians(30))
    c.cx, c.cy = W / 2, H / 2
    c.position = [x, y, 1.5]
    # camera x right = -world y, y down = -world z, z forward = +world x
    c.rotation = [0, 0, 1, -1, 0, 0, 0, -1, 0]
    return c


def gt(vehicle, frame):
    g = ground_truth_t()
    g.vehicle_id, g.frame_id = vehicle, frame
    p = gt_pedestrian_t()
    p.ped_id, p.in_view, p.visible_fraction = 7, True, 1.0
    p.box = [745, 40, 400, 680]
    p.world = [12.0, -1.0, 0.0]
    g.pedestrians = [p] + [gt_pedestrian_t() for _ in range(63)]
    g.n = 1
    return g


counts = {"dets": 0, "fused": 0, "eval": 0}


def on(kind):
    def h(channel, data):
        counts[kind] += 1
    return h


lc = lcm.LCM()
lc.subscribe("DETECTIONS_%d" % EGO, on("dets"))
lc.subscribe("FUSED_%d" % EGO, on("fused"))
lc.subscribe("EVAL_%d" % EGO, on("eval"))

# Malformed input first: cp-detect must count it and carry on.
lc.publish("CAM_%d" % EGO, b"\x00" * 10)
lc.publish("HELPER_FRAME_%d" % EGO, b"\xff" * 100)
bad = camera_frame_t()
bad.vehicle_id, bad.frame_id, bad.camera = EGO, 0, camera(0, 0)
bad.jpeg = b"not a jpeg at all" * 10
bad.jpeg_size = len(bad.jpeg)
lc.publish("CAM_%d" % EGO, bad.encode())
time.sleep(1.0)  # let cp-detect try the bad JPEG before a good frame replaces it

deadline = time.monotonic() + float(sys.argv[2]) if len(sys.argv) > 2 else time.monotonic() + 20
frame = 1
next_pub = time.monotonic()
while time.monotonic() < deadline and not (counts["dets"] >= 6 and counts["fused"] >= 3 and counts["eval"] >= 4):
    now = time.monotonic()
    if now >= next_pub:
        t_us = int(time.time() * 1e6)
        lc.publish("GT_%d" % EGO, gt(EGO, frame).encode())
        lc.publish("GT_%d" % HELPER, gt(HELPER, frame).encode())
        h = helper_frame_t()
        h.ego_id, h.helper_id, h.frame_id, h.capture_utime = EGO, HELPER, frame, t_us
        h.camera = camera(0.0, 0.3)
        h.missing = [0] * 256
        h.stripe_y = [0] * 256
        h.stripe_h = [0] * 256
        h.frag_count, h.jpeg, h.jpeg_size = 1, jpeg, len(jpeg)
        lc.publish("HELPER_FRAME_%d" % EGO, h.encode())
        c = camera_frame_t()
        c.vehicle_id, c.frame_id, c.capture_utime, c.camera = EGO, frame, t_us, camera(0, 0)
        c.jpeg, c.jpeg_size = jpeg, len(jpeg)
        lc.publish("CAM_%d" % EGO, c.encode())
        frame += 1
        next_pub += 0.5
    r, _, _ = select.select([lc.fileno()], [], [], 0.05)
    if r:
        lc.handle()
print("dets %d fused %d eval %d frames_sent %d" % (counts["dets"], counts["fused"], counts["eval"], frame - 1))
sys.exit(0 if counts["dets"] >= 6 and counts["fused"] >= 3 and counts["eval"] >= 4 else 1)
