"""Counts cp-world's live traffic on LCM (udpm) for test_world_live.sh: CAM_*,
GT_*, VEH_STATE_*; checks JPEG markers, GT/CAM frame pairing, camera models
and roles. Prints one summary line; exit 0 when every check held."""
import os
import sys
import time

import lcm

sys.path.insert(0, os.path.join(os.environ["CPOBU_BUILD_DIR"], "lcmtypes", "python"))
from cp import camera_frame_t, ground_truth_t, vehicle_state_t  # noqa: E402

ready, seconds = sys.argv[1], float(sys.argv[2])
cams, gts, states, roles, errors = {}, {}, {}, {}, []


def on_cam(ch, data):
    m = camera_frame_t.decode(data)
    if m.jpeg[:2] != b"\xff\xd8" or m.jpeg[-2:] != b"\xff\xd9":
        errors.append("%s frame %d: not a JPEG" % (ch, m.frame_id))
    if m.camera.width != 160 or abs(m.camera.fx - 80 / 0.5773502691896257) > 1e-6:
        errors.append("%s: camera model %d x, fx %g" % (ch, m.camera.width, m.camera.fx))
    cams.setdefault(m.vehicle_id, []).append(m.frame_id)


def on_gt(ch, data):
    m = ground_truth_t.decode(data)
    gts.setdefault(m.vehicle_id, []).append(m.frame_id)
    if m.n != 1:
        errors.append("%s: %d pedestrians" % (ch, m.n))


def on_state(ch, data):
    m = vehicle_state_t.decode(data)
    states[m.vehicle_id] = states.get(m.vehicle_id, 0) + 1
    roles[m.vehicle_id] = m.role


lc = lcm.LCM()
lc.subscribe("CAM_.*", on_cam)
lc.subscribe("GT_.*", on_gt)
lc.subscribe("VEH_STATE_.*", on_state)
open(ready, "w").close()
end = time.time() + seconds
while time.time() < end:
    lc.handle_timeout(100)
for vid in cams:
    if cams[vid] != gts.get(vid):
        errors.append("vehicle %d: CAM frames %s vs GT %s" % (vid, cams[vid][:5], gts.get(vid, [])[:5]))
print("listen: cams %s gts %s states %s roles %s errors %d" % (
    {k: len(v) for k, v in sorted(cams.items())}, {k: len(v) for k, v in sorted(gts.items())},
    dict(sorted(states.items())), dict(sorted(roles.items())), len(errors)))
for e in errors[:5]:
    print("listen: " + e)
sys.exit(1 if errors else 0)
