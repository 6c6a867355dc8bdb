#!/usr/bin/env python3
"""cp-world sweep: do the rendered frames behave like footage?

Exports scenarios that vary one thing at a time - pedestrian distance (5-80 m),
fog visibility (20-200 m), camera speed (0-30 m/s, motion blur by the paper's
formula) - plus the three paper presets, measures the detector on each with
cp-eval (COCO ground truth as exported), and writes results.json, results.md
and recall_curves.png into --out.

Each sweep point: a static-camera ego on a straight road, 5 pedestrians at the
same ground distance d from the camera, at bearings -20, -10, 0, 10, 20 deg;
frames at 100 Hz so a 30 m/s camera moves under 4 m over 12 frames (the
pedestrians are placed so the mean distance over the clip is d); --replicas
runs with different real silhouettes (sprite indices) and noise seeds.

usage: world_sweep.py --build DIR --out DIR [--frames N] [--replicas R]
                      [--set k=v ...] [--quick] [--skip-presets]
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import time

BEARINGS = [-20.0, -10.0, 0.0, 10.0, 20.0]
# pixel heights of a 1.7 m pedestrian at these distances (f = 554.26 px):
# 4.71 m -> 200 px, 7.25 -> 130, 10.47 -> 90, 15.7 -> 60, 23.56 -> 40
# (the heights of the pasted-silhouette table in tools/world/README.md)
DISTANCES = [4.71, 5.0, 7.25, 10.47, 15.7, 20.0, 23.56, 30.0, 40.0, 60.0, 80.0]
VISIBILITIES = [20, 30, 50, 75, 100, 150, 200]
SPEEDS = [0, 5, 10, 15, 20, 25, 30]
FOCAL = 320.0 / math.tan(math.radians(30.0))
CAM_X, LANE0 = 1.2, -1.75


def scenario(d, vis, speed, frames, replica):
    rate = 100.0
    half_travel = speed * (frames - 1) / rate / 2.0
    peds = []
    for i, b in enumerate(BEARINGS):
        t = math.radians(b)
        peds.append({"id": i,
                     "path": [[CAM_X + d * math.cos(t) + half_travel, LANE0 + d * math.sin(t)]],
                     "sprite": (i * 17 + replica * 29) % 80})
    sc = {"format": "cpobu-scenario", "version": 1,
          "name": "sweep_d%g_v%g_s%g_r%d" % (d, vis, speed, replica),
          "seed": 1000 + replica, "duration_s": max(1.0, frames / rate), "rate_hz": rate, "camera_hz": rate,
          "road": {"type": "straight", "length_m": 400, "lanes": 2, "lane_width_m": 3.5, "shoulder_m": 2.0},
          "weather": {"visibility_m": vis, "light": "day"},
          "vehicles": [{"id": 0, "role": "ego", "lane": 0, "s_m": 0, "speed_mps": speed, "camera": True}],
          "pedestrians": peds}
    return sc


def run(cmd, log):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        log.write("FAILED %s\n%s\n%s\n" % (" ".join(cmd), r.stdout, r.stderr))
        raise SystemExit("world_sweep: command failed (rc %d): %s\n%s" % (r.returncode, " ".join(cmd), r.stderr.strip()))
    return r.stdout


def evaluate(args, images, gt, log):
    cmd = [os.path.join(args.build, "bin", "cp-eval"), "--images", images, "--gt", gt]
    if args.model:
        cmd += ["--model", args.model]
    for kv in args.set:
        cmd += ["--set", kv]
    return json.loads(run(cmd, log))


def export(args, scen_path, outdir, log, frames=None):
    cmd = [os.path.join(args.build, "bin", "cp-world"), "--scenario", scen_path, "--export", outdir,
           "--log-level", "warn"]
    if frames:
        cmd += ["--frames", str(frames)]
    run(cmd, log)


def point(args, d, vis, speed, log):
    tot = {"tp": 0, "n_gt": 0, "n_det": 0, "fp": 0, "n_ignored_gt": 0}
    for r in range(args.replicas):
        sc = scenario(d, vis, speed, args.frames, r)
        tag = sc["name"]
        sp = os.path.join(args.work, tag + ".json")
        with open(sp, "w") as f:
            json.dump(sc, f)
        ds = os.path.join(args.work, tag)
        shutil.rmtree(ds, ignore_errors=True)
        export(args, sp, ds, log, frames=args.frames)
        m = evaluate(args, os.path.join(ds, "cam_0"), os.path.join(ds, "cam_0.json"), log)
        for k in tot:
            tot[k] += m[k]
        if not args.keep:
            shutil.rmtree(ds, ignore_errors=True)
    n = tot["n_gt"] - 0  # cp-eval's n_gt counts non-ignored truth
    rec = tot["tp"] / n if n else float("nan")
    prec = tot["tp"] / tot["n_det"] if tot["n_det"] else float("nan")
    res = dict(tot, distance_m=d, visibility_m=vis, speed_mps=speed, recall=rec, precision=prec,
               ped_height_px=FOCAL * 1.7 / d,
               blur_px=speed * 0.01 * FOCAL / (d * math.cos(math.radians(0.0))))
    print("  d %6.2f m  V %5s m  v %4g m/s  height %5.1f px  blur %5.1f px  recall %.3f (%d/%d)  precision %s"
          % (d, vis if vis else "clear", speed, res["ped_height_px"], res["blur_px"], rec, tot["tp"], n,
             "%.3f" % prec if prec == prec else "n/a"), flush=True)
    return res


def presets(args, log):
    out = []
    src = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenarios")
    for name in ["paper_foggy", "paper_curve", "paper_n10"]:
        ds = os.path.join(args.work, name)
        shutil.rmtree(ds, ignore_errors=True)
        export(args, os.path.join(src, name + ".json"), ds, log)
        with open(os.path.join(ds, "dataset.json")) as f:
            idx = json.load(f)
        for cam in idx["cameras"]:
            m = evaluate(args, os.path.join(ds, cam["name"]), os.path.join(ds, cam["coco"]), log)
            row = {"preset": name, "camera": cam["name"], "role": cam["role"], "frames": cam["frames"]}
            for k in ["recall", "precision", "ap50", "tp", "fp", "n_gt", "n_det", "n_ignored_gt"]:
                row[k] = m[k]
            out.append(row)
            print("  %-12s %-7s %-10s frames %3d  gt %4d  tp %4d  fp %4d  recall %.3f  precision %.3f  ap50 %.3f"
                  % (name, cam["name"], cam["role"], cam["frames"], m["n_gt"], m["tp"], m["fp"], m["recall"],
                     m["precision"], m["ap50"]), flush=True)
    return out


def plot(res, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
    for key, a, xl, sel in [
            ("distance_m", ax[0], "pedestrian distance (m)", res["distance"]),
            ("visibility_m", ax[1], "fog visibility V (m)", res["visibility"]),
            ("speed_mps", ax[2], "camera speed (m/s)", res["speed"])]:
        groups = {}
        for r in sel:
            groups.setdefault(r["group"], []).append(r)
        for g, rows in groups.items():
            rows.sort(key=lambda r: r[key])
            line, = a.plot([r[key] for r in rows], [r["recall"] for r in rows], "o-", label=g)
            if key == "visibility_m":  # the same distance without fog, from the distance sweep
                clear = [r["recall"] for r in res["distance"] if abs(r["distance_m"] - rows[0]["distance_m"]) < 1e-6]
                if clear:
                    a.axhline(clear[0], color=line.get_color(), ls="--", lw=1, label=g.split(" (")[0] + ", no fog")
        a.set_xlabel(xl)
        a.set_ylabel("recall (IoU 0.5)")
        a.set_ylim(-0.02, 1.02)
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    ax[0].set_title("clear, static camera")
    ax[1].set_title("static camera, fog")
    ax[2].set_title("clear, motion blur")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--out", required=True)
    ap.add_argument("--frames", type=int, default=12)
    ap.add_argument("--replicas", type=int, default=3)
    ap.add_argument("--set", action="append", default=[], help="cp-eval --set k=v (e.g. input_size=608)")
    ap.add_argument("--quick", action="store_true", help="fewer points (smoke run)")
    ap.add_argument("--yolo-tiny-mask123", action="store_true",
                    help="evaluate a copy of $CPOBU_HOME/models/yolov3-tiny.cfg whose second [yolo] layer uses "
                         "mask = 1,2,3 (the anchors the weights were trained with) instead of 0,1,2")
    ap.add_argument("--skip-presets", action="store_true")
    ap.add_argument("--keep", action="store_true", help="keep the exported sweep datasets")
    ap.add_argument("--replot", metavar="RESULTS_JSON", help="only redraw recall_curves.png from a results.json")
    ap.add_argument("--fog-distances", default="4.71,7.25")
    ap.add_argument("--speed-distances", default="4.71,7.25")
    args = ap.parse_args()
    if args.replot:
        with open(args.replot) as f:
            res = json.load(f)
        st = res.get("settings", {})
        model = "cp-eval default (yolov3-tiny 416)" if st.get("model", "default") == "default" \
            else "cp-eval, yolov3-tiny.cfg with mask = 1,2,3"
        if st.get("cp_eval_set"):
            model += " " + " ".join(st["cp_eval_set"])
        plot(res, os.path.join(args.out, "recall_curves.png"), "cp-world frames, %s; %d frames x %d replicas x 5 "
             "pedestrians per point" % (model, st.get("frames", 0), st.get("replicas", 0)))
        return
    for b in ["cp-world", "cp-eval"]:
        if not os.access(os.path.join(args.build, "bin", b), os.X_OK):
            sys.exit("world_sweep: %s/bin/%s missing: build first (cmake --build %s)" % (args.build, b, args.build))
    os.makedirs(args.out, exist_ok=True)
    args.work = os.path.join(args.out, "work")
    os.makedirs(args.work, exist_ok=True)
    log = open(os.path.join(args.out, "sweep.log"), "w")
    args.model = None
    if args.yolo_tiny_mask123:
        home = os.environ.get("CPOBU_HOME", os.path.expanduser("~/.cache/cpobu"))
        src = os.path.join(home, "models", "yolov3-tiny.cfg")
        mdir = os.path.join(args.work, "model")
        os.makedirs(mdir, exist_ok=True)
        with open(src) as f:
            lines = f.read().split("\n")
        masks = [i for i, l in enumerate(lines) if l.replace(" ", "") == "mask=0,1,2"]
        if len(masks) != 1:
            sys.exit("world_sweep: %s has no single 'mask = 0,1,2' line to change" % src)
        lines[masks[0]] = "mask = 1,2,3"
        with open(os.path.join(mdir, "yolov3-tiny.cfg"), "w") as f:
            f.write("\n".join(lines))
        for n in ["yolov3-tiny.weights", "coco.names"]:
            dst = os.path.join(mdir, n)
            if not os.path.exists(dst):
                os.symlink(os.path.join(home, "models", n), dst)
        args.model = os.path.join(mdir, "yolov3-tiny.cfg")
    t0 = time.time()
    dists = DISTANCES if not args.quick else [5.0, 10.47, 40.0]
    vises = VISIBILITIES if not args.quick else [20, 200]
    speeds = SPEEDS if not args.quick else [0, 30]
    fog_d = [float(x) for x in args.fog_distances.split(",")]
    spd_d = [float(x) for x in args.speed_distances.split(",")]
    res = {"distance": [], "visibility": [], "speed": [], "presets": []}
    print("distance sweep (clear, v = 0):")
    for d in dists:
        r = point(args, d, 0, 0, log)
        r["group"] = "clear"
        res["distance"].append(r)
    for d in fog_d:
        print("visibility sweep (v = 0, d = %g m):" % d)
        for v in vises:
            r = point(args, d, v, 0, log)
            r["group"] = "d = %g m (%.0f px)" % (d, FOCAL * 1.7 / d)
            res["visibility"].append(r)
    for d in spd_d:
        print("speed sweep (clear, d = %g m, exposure 10 ms):" % d)
        for s in speeds:
            r = point(args, d, 0, s, log)
            r["group"] = "d = %g m (%.0f px)" % (d, FOCAL * 1.7 / d)
            res["speed"].append(r)
    if not args.skip_presets:
        print("paper presets:")
        res["presets"] = presets(args, log)
    res["settings"] = {"frames": args.frames, "replicas": args.replicas, "cp_eval_set": args.set,
                       "model": args.model or "default",
                       "bearings_deg": BEARINGS, "wall_s": round(time.time() - t0, 1)}
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(res, f, indent=1)
    model = "cp-eval default (yolov3-tiny 416)" if not args.set else "cp-eval " + " ".join(args.set)
    if args.model:
        model += ", yolov3-tiny.cfg with mask = 1,2,3"
    plot(res, os.path.join(args.out, "recall_curves.png"),
         "cp-world frames, %s; %d frames x %d replicas x 5 pedestrians per point" % (model, args.frames, args.replicas))
    with open(os.path.join(args.out, "results.md"), "w") as f:
        f.write("| sweep | distance m | px tall | visibility m | speed m/s | blur px | gt | tp | recall | precision |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|\n")
        for k in ["distance", "visibility", "speed"]:
            for r in res[k]:
                f.write("| %s | %g | %.0f | %s | %g | %.1f | %d | %d | %.3f | %s |\n" % (
                    k, r["distance_m"], r["ped_height_px"], r["visibility_m"] or "clear", r["speed_mps"],
                    r["blur_px"], r["n_gt"], r["tp"], r["recall"],
                    "%.3f" % r["precision"] if r["precision"] == r["precision"] else "n/a"))
        if res["presets"]:
            f.write("\n| preset | camera | role | frames | gt | tp | fp | recall | precision | AP50 |\n")
            f.write("|---|---|---|---|---|---|---|---|---|---|\n")
            for r in res["presets"]:
                f.write("| %s | %s | %s | %d | %d | %d | %d | %.3f | %.3f | %.3f |\n" % (
                    r["preset"], r["camera"], r["role"], r["frames"], r["n_gt"], r["tp"], r["fp"], r["recall"],
                    r["precision"], r["ap50"]))
    print("world_sweep: wrote %s/results.json, results.md, recall_curves.png in %.0f s"
          % (args.out, time.time() - t0))


if __name__ == "__main__":
    main()
