#!/usr/bin/env python3
"""Reach calibration of the need-aware selector: recall of the project's
detector vs pedestrian distance, in clear weather and in fog.

Runs the cp-world sweep points of tools/experiments/world_sweep.py (a static
camera, 5 pedestrians at one ground distance, bearings -20..20 deg, --frames
frames x --replicas replicas with different silhouettes and noise seeds,
cp-eval at IoU 0.5) on a grid of distances x fog visibilities, and writes
--out/reach.json and --out/reach.md. obu/select/calibration.c holds the
numbers of the committed run (obu/select/doc/reach.json).

usage: selection_calibrate.py --build DIR --out DIR [--frames N] [--replicas R]
                              [--points "V:d,d,..;V:d,.."]
"""
import argparse
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import world_sweep  # noqa: E402  (the sweep point: export + cp-eval)

# The points the world sweep (tools/world/doc/results_mask123.json) lacks for
# the fog rows of obu/select/calibration.c: "V:d,d;V:d,..." (0 = clear).
POINTS = "100:15.7,23.56,30;50:15.7,23.56,30;30:15.7"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--out", required=True)
    ap.add_argument("--frames", type=int, default=12)
    ap.add_argument("--replicas", type=int, default=3)
    ap.add_argument("--points", default=POINTS)
    args = ap.parse_args()
    for b in ["cp-world", "cp-eval"]:
        if not os.access(os.path.join(args.build, "bin", b), os.X_OK):
            sys.exit("selection_calibrate: %s/bin/%s missing: build first" % (args.build, b))
    os.makedirs(args.out, exist_ok=True)
    args.work = os.path.join(args.out, "work")
    os.makedirs(args.work, exist_ok=True)
    args.model, args.set, args.keep = None, [], False
    plan = [(float(v), [float(d) for d in ds.split(",")])
            for v, ds in (grp.split(":") for grp in args.points.split(";"))]
    log = open(os.path.join(args.out, "calibrate.log"), "w")
    t0 = time.time()
    rows = []
    for v, dists in plan:
        print("visibility %s:" % ("clear" if v == 0 else "%g m" % v), flush=True)
        for d in dists:
            r = world_sweep.point(args, d, v, 0, log)
            rows.append({k: r[k] for k in ["distance_m", "visibility_m", "n_gt", "tp", "fp", "n_det", "recall",
                                           "ped_height_px"]})
    res = {"points": rows,
           "settings": {"frames": args.frames, "replicas": args.replicas, "bearings_deg": world_sweep.BEARINGS,
                        "pedestrians_per_frame": len(world_sweep.BEARINGS), "speed_mps": 0,
                        "camera": "640x480, 60 deg hfov, mount 1.2 m ahead, 1.5 m high",
                        "detector": "cp-eval default model, IoU 0.5", "wall_s": round(time.time() - t0, 1)}}
    with open(os.path.join(args.out, "reach.json"), "w") as f:
        json.dump(res, f, indent=1)
    with open(os.path.join(args.out, "reach.md"), "w") as f:
        f.write("| visibility m | distance m | recall | tp / gt |\n|---|---|---|---|\n")
        for r in rows:
            f.write("| %s | %g | %.3f | %d / %d |\n" % ("clear" if r["visibility_m"] == 0 else "%g" % r["visibility_m"],
                                                     r["distance_m"], r["recall"], r["tp"], r["n_gt"]))
    print("wrote %s/reach.json, reach.md (%.0f s)" % (args.out, time.time() - t0))


if __name__ == "__main__":
    main()
