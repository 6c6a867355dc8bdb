"""Publisher/listener for live_objects.sh: four camera frames (a photo with
persons) for each of vehicles 2 and 3 on CAM_2 / CAM_3 over LCM udpm,
each vehicle's camera at its own position; every object list that comes
back on OBJECTS_2 / OBJECTS_3 must be that vehicle's (src_id, its camera
as the reference) and hold persons. Exits 0 when each vehicle sent four
lists with objects and none came from the other, 1 otherwise."""
import math
import os
import select
import sys
import time

import lcm

sys.path.insert(0, os.path.join(os.environ["CPOBU_BUILD_DIR"], "lcmtypes", "python"))
from cp import camera_frame_t, camera_model_t, object_list_t  # noqa: E402

W, H = 1280, 720
POS = {2: (40.0, 1.5), 3: (80.0, -2.0)}
jpeg = open(os.path.join(sys.argv[1], "zidane.jpg"), "rb").read()
timeout_s = float(sys.argv[2])


def camera(x, y):
    c = camera_model_t()
    c.width, c.height = W, H
    c.fx = c.fy = (W / 2) / math.tan(math.radians(30))
    c.cx, c.cy = W / 2, H / 2
    c.position = [x, y, 1.5]
    c.rotation = [0, 0, 1, -1, 0, 0, 0, -1, 0]   # looking along world +x
    return c


got = {2: [], 3: []}
bad = []


def on_list(channel, data):
    l = object_list_t.decode(data)
    want = int(channel.split("_")[1])
    if l.src_id != want or abs(l.ref_x - POS[want][0]) > 1e-6 or abs(l.ref_y - POS[want][1]) > 1e-6 or l.n < 1:
        bad.append((channel, l.src_id, l.ref_x, l.ref_y, l.n))
    else:
        got[want].append(l.frame_id)


lc = lcm.LCM()
lc.subscribe("OBJECTS_.*", on_list)
for k in range(4):
    for v, (x, y) in POS.items():
        f = camera_frame_t()
        f.utime = int(time.time() * 1e6)
        f.seq = k
        f.vehicle_id = v
        f.frame_id = 100 * v + k
        f.capture_utime = f.utime
        f.camera = camera(x, y)
        f.jpeg_size = len(jpeg)
        f.jpeg = jpeg
        lc.publish(f"CAM_{v}", f.encode())
    end = time.time() + 3.0   # each frame detected before the next (none replaced while pending)
    while time.time() < end and not all(len(got[v]) > k for v in POS):
        r, _, _ = select.select([lc.fileno()], [], [], 0.1)
        if r:
            lc.handle()
end = time.time() + timeout_s
while time.time() < end and not all(len(got[v]) >= 4 for v in POS):
    r, _, _ = select.select([lc.fileno()], [], [], 0.1)
    if r:
        lc.handle()
print(f"lists: vehicle 2 {sorted(got[2])}, vehicle 3 {sorted(got[3])}; wrong {bad}")
ok = not bad and all(sorted(got[v]) == [100 * v + k for k in range(4)] for v in POS)
sys.exit(0 if ok else 1)
