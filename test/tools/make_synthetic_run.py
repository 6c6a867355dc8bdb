"""Writes a small demo-like run folder with real LCM logs made here (no live
daemons): PHASE/run.lcmlog with ego cycles, link statistics, ego camera
frames with ground truth, helper frames with a lost stripe, and optionally
detections, fused objects and cp-detect's evaluation reports; plus a
malformed message and one of an unknown type.

The pedestrians (PEDS) test the summary's fixed denominator: 1 and 6 are in
the ego's region of interest and detected (1 by every camera, 6 by helper 5
only), 2 is in the region and seen by no camera, 3 is beyond it (150 m
ahead) and 4 off the road (y 12 m), each seen and detected by one helper.
The ego also has one false positive per frame. Cycles 0-2 grant helper 3
only, cycles 3-5 helpers 3 and 5. Used by the unit tests of demo_summary.py,
make_report.py and lcm2mcap.

usage: make_synthetic_run.py OUT_DIR [--no-detections] [--phases perfect emulated]"""
import argparse
import io
import os
import sys

sys.path.insert(0, os.path.join(os.environ["CPOBU_BUILD_DIR"], "lcmtypes", "python"))
import lcm  # noqa: E402
from cp import (camera_frame_t, detections_t, ego_cycle_t, eval_metrics_t, fused_objects_t,  # noqa: E402
                ground_truth_t, helper_frame_t, link_stats_t, vehicle_state_t)

EGO, HELPERS, W, H = 0, (3, 5), 320, 240
BOX = [100.0, 60.0, 40.0, 90.0]
# ped id: (world x, world y, the cameras that see it, its box there)
PEDS = {1: (30.0, 0.0, (EGO, 3, 5), BOX), 2: (60.0, 1.0, (), BOX), 3: (150.0, 0.0, (5,), [200.0, 40.0, 30.0, 70.0]),
        4: (20.0, 12.0, (3,), [10.0, 30.0, 30.0, 70.0]), 6: (50.0, -2.0, (5,), [250.0, 100.0, 30.0, 70.0])}


def granted(k):
    return list(HELPERS) if k >= 3 else [HELPERS[0]]
T0 = 1_700_000_000_000_000


def jpeg(shade):
    from PIL import Image
    b = io.BytesIO()
    Image.new("RGB", (W, H), (shade, shade, 120)).save(b, "JPEG")
    return b.getvalue()


def camera(m):
    m.width, m.height, m.fx, m.fy, m.cx, m.cy = W, H, 300.0, 300.0, W / 2, H / 2


def write_phase(d, detections):
    os.makedirs(d, exist_ok=True)
    log = lcm.EventLog(os.path.join(d, "run.lcmlog"), "w", overwrite=True)
    t = T0

    def put(ch, msg, dt=1000):
        nonlocal t
        t += dt
        log.write_event(t, ch, msg if isinstance(msg, bytes) else msg.encode())

    for k in range(6):                          # six ego frames, 0.5 s apart
        for v in (EGO,) + HELPERS:
            s = vehicle_state_t()
            s.utime, s.seq, s.vehicle_id, s.role, s.x, s.lane = t, k, v, 1 if v == EGO else 0, 10.0 * v, 0
            s.length_m, s.width_m = 4.5, 1.8
            put(f"VEH_STATE_{v}", s)
        c = ego_cycle_t()
        c.utime, c.seq, c.ego_id, c.deadline_us, c.total_us, c.needed_help = t, k, EGO, 10000, 150 + k, True
        c.n_candidates = 2
        c.candidate_ids[:2], c.per_est[:2] = list(HELPERS), [0.1, 0.3]
        c.n_selected = len(granted(k))
        c.selected_ids[: c.n_selected], c.slots[: c.n_selected] = granted(k), [2] * c.n_selected
        c.F1, c.F2 = 0.5, 0.4
        put(f"EGO_CYCLE_{EGO}", c)
        ls = link_stats_t()
        ls.seq, ls.period_s, ls.cbr, ls.n_links = k, 1.0, 0.2, len(HELPERS)
        for i, h in enumerate(HELPERS):
            ls.links[i].tx_id, ls.links[i].rx_id, ls.links[i].sent, ls.links[i].delivered = h, EGO, 10, 8
            ls.links[i].distance_m, ls.links[i].lost_col = 20.0 * h, 2
        put("LINK_STATS", ls)
        f = camera_frame_t()
        f.utime, f.vehicle_id, f.frame_id, f.capture_utime = t, EGO, k, t - 50_000
        camera(f.camera)
        f.jpeg = jpeg(60 + 10 * k)
        f.jpeg_size = len(f.jpeg)
        put(f"CAM_{EGO}", f)
        for v in (EGO,) + HELPERS:
            g = ground_truth_t()
            g.utime, g.vehicle_id, g.frame_id, g.n = t, v, k, len(PEDS)
            for p, (pid, (x, y, seen_by, box)) in zip(g.pedestrians, PEDS.items()):
                p.ped_id, p.world, p.distance_m = pid, [x, y, 0.0], 9.0
                if v in seen_by:
                    p.in_view, p.box, p.visible_fraction = True, box, 1.0
            put(f"GT_{v}", g)
        for i, h in enumerate(HELPERS):
            hf = helper_frame_t()
            hf.utime, hf.seq, hf.ego_id, hf.helper_id, hf.frame_id = t, k, EGO, h, k
            hf.capture_utime, hf.complete_utime = t - 200_000, t
            camera(hf.camera)
            hf.frag_count, hf.n_missing = 4, 1 if i == 0 else 0
            hf.missing = bytes([1 if i == 0 else 0] + [0] * 255)
            for j in range(4):
                hf.stripe_y[j], hf.stripe_h[j] = 60 * j, 60
            hf.missing_fraction = 0.25 if i == 0 else 0.0
            hf.jpeg = jpeg(150)
            hf.jpeg_size = len(hf.jpeg)
            put(f"HELPER_FRAME_{EGO}", hf)
        if detections:
            for src in (EGO,) + HELPERS:
                dm = detections_t()
                boxes = [b for x, y, seen_by, b in PEDS.values() if src in seen_by]
                if src == EGO:
                    boxes.append([280.0, 10.0, 20.0, 40.0])          # nobody there: a false positive
                dm.ego_id, dm.source_id, dm.frame_id, dm.capture_utime, dm.n = EGO, src, k, t - 50_000, len(boxes)
                for det, b in zip(dm.dets, boxes):
                    det.x, det.y, det.w, det.h = b[0] + 2, b[1] + 2, b[2] - 2, b[3] - 2
                    det.score, det.class_id = 0.8, 0
                put(f"DETECTIONS_{EGO}", dm)
            fo = fused_objects_t()
            fo.ego_id, fo.seq, fo.ego_frame_id, fo.n = EGO, k, k, 3
            for o, (x, y) in zip(fo.objects, ((30.3, 0.2), (150.0, 0.0), (80.0, 5.0))):   # ped 1, ped 3, nobody
                o.world_x, o.world_y, o.confidence = x, y, 0.7
            put(f"FUSED_{EGO}", fo)
            for src in (-2, -1):
                e = eval_metrics_t()
                e.ego_id, e.source_id, e.n_frames, e.n_gt, e.tp, e.n_det = EGO, src, k + 1, k + 1, k + 1, k + 1
                e.recall = e.precision = e.f1 = 1.0
                e.mean_iou = 0.8
                put(f"EVAL_{EGO}", e)
        t += 500_000
    put(f"DETECTIONS_{EGO}", b"\x00" * 12)       # too short for any type: unknown fingerprint
    put(f"EGO_CYCLE_{EGO}", ego_cycle_t().encode()[:20])   # right fingerprint, truncated
    log.close()
    with open(os.path.join(d, "exit_status.txt"), "w") as f:
        f.write("cp-world 0\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--no-detections", action="store_true")
    ap.add_argument("--phases", nargs="+", default=["perfect", "emulated"])
    a = ap.parse_args()
    for p in a.phases:
        write_phase(os.path.join(a.out, p), not a.no_detections)


if __name__ == "__main__":
    main()
