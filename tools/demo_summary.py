"""Summary of a tools/demo.sh run: one folder per phase (run_phase.sh
output), written as summary.json plus plots, printed as text.

Per phase: the helpers chosen per cycle and why, per-link delivery, frames
received whole and partial, deadline statistics, and detection metrics for
the ego alone, each helper, the ego with each helper (the paper's oracle
rule, Table I) and the ego with the helpers it had granted (Table II, the
oracle rule and the ground-plane fusion); across phases the paper's Tables I
and II side by side (perfect vs emulated channel; our selection vs random,
nearest and farthest).

Every number of Tables I and II has the same fixed denominator as the
offline experiment (tools/experiments/table2/README.md): at each evaluated
ego frame, the pedestrians of the ego's region of interest, whose foot point
is on the road or its shoulders (|y| <= ROI_HALF_WIDTH_M, a straight road
along world x centred on y = 0) and 0..ROI_AHEAD_M ahead of the ego camera,
whether any camera sees them or not. It does not depend on which sources were
fused, so methods compare on the same pedestrian-frames. Each table says how
many episodes (a live phase is one scene), ego frames, pedestrians and
pedestrian-frames stand behind it."""
import argparse
import json
import math
import os
import sys
from bisect import bisect_right
from collections import Counter, defaultdict

sys.path.insert(0, os.path.dirname(__file__))
from run_log import Run  # noqa: E402

SOURCE_FUSED, SOURCE_ORACLE = -1, -2
IOU_THR = 0.5
MIN_VISIBLE = 0.3
AGE_FRAMES = 5       # helper frames up to 5 camera periods (2.5 s at 2 Hz) older are fused
ROI_AHEAD_M = 100.0        # the region of interest: 0..100 m ahead of the ego camera,
ROI_HALF_WIDTH_M = 7.25    # the demo road's three 3.5 m lanes and 2 m shoulders either side
EGO_CAMERA_MOUNT_M = 1.2   # cp-world's camera ahead of the vehicle centre
FUSED_GATE_M = 1.5         # a fused object within this of a foot point found that pedestrian
LIST_FIXED_BYTES, LIST_OBJECT_BYTES = 114, 40   # an object list's air encoding (docs/object_lists.md)


def pct(values, q):
    if not values:
        return None
    v = sorted(values)
    k = min(len(v) - 1, max(0, int(math.ceil(q / 100.0 * len(v))) - 1))
    return v[k]


def iou(a, b):
    ax2, ay2, bx2, by2 = a[0] + a[2], a[1] + a[3], b[0] + b[2], b[1] + b[3]
    iw = max(0.0, min(ax2, bx2) - max(a[0], b[0]))
    ih = max(0.0, min(ay2, by2) - max(a[1], b[1]))
    inter = iw * ih
    union = a[2] * a[3] + b[2] * b[3] - inter
    return inter / union if union > 0 else 0.0


def match(dets, gts):
    """Greedy one-to-one matching by score at IoU >= IOU_THR: {ped_id: iou}."""
    out, used = {}, set()
    for d in sorted(dets, key=lambda d: -d[4]):
        best, best_j = 0.0, None
        for j, (pid, box) in enumerate(gts):
            if j in used:
                continue
            v = iou(d[:4], box)
            if v > best:
                best, best_j = v, j
        if best_j is not None and best >= IOU_THR:
            used.add(best_j)
            out[gts[best_j][0]] = best
    return out


class Oracle:
    """The paper's rule for a set of sources: per pedestrian (union by ped_id
    of each source's visible ground truth) the best matched IoU."""

    def __init__(self):
        self.n_gt = self.tp = self.tp_all = self.n_det = self.frames = 0
        self.iou_sum = 0.0
        self.peds = set()
        self.per_frame = []  # [n_gt, tp, n_det, iou_sum, tp_all] per add(): the report's bootstrap

    def add(self, per_source, roi=None):
        """per_source: list of (dets, gts); roi: the frame's fixed denominator
        (ped ids), or None for the union of the sources' visible truth."""
        peds, best, fp = set(), {}, 0
        for dets, gts in per_source:
            peds.update(p for p, _ in gts)
            m = match(dets, gts)
            fp += len(dets) - len(m)
            for p, v in m.items():
                best[p] = max(best.get(p, 0.0), v)
        denom = peds if roi is None else roi
        found = {p: v for p, v in best.items() if p in denom}
        self.n_gt += len(denom)
        self.tp += len(found)
        self.tp_all += len(best)
        self.n_det += len(best) + fp
        self.iou_sum += sum(found.values())
        self.peds.update(denom)
        self.frames += 1
        self.per_frame.append([len(denom), len(found), len(best) + fp, round(sum(found.values()), 4), len(best)])

    def metrics(self):
        """Precision counts a detection of any real pedestrian (in the region or not)."""
        p = self.tp_all / self.n_det if self.n_det else 0.0
        r = self.tp / self.n_gt if self.n_gt else 0.0
        f1 = 2 * p * r / (p + r) if p + r else 0.0
        return {"precision": p, "recall": r, "f1": f1,
                "mean_iou": self.iou_sum / self.tp if self.tp else 0.0,
                "n_gt": self.n_gt, "n_det": self.n_det, "tp": self.tp,
                "episodes": 1 if self.frames else 0, "frames": self.frames, "pedestrians": len(self.peds)}


def region_of_interest(run, ego_id):
    """{ego frame id: (ROI ped ids, {ped id: (x, y)} of every pedestrian)}: the
    ego's truth of that frame against the ego's newest state logged before it."""
    states = [(t, m) for t, _, m in run.by_type.get("vehicle_state_t", []) if m.vehicle_id == ego_id]
    ts = [t for t, _ in states]
    out = {}
    for t, _, g in run.by_type.get("ground_truth_t", []):
        if g.vehicle_id != ego_id:
            continue
        i = bisect_right(ts, t) - 1
        if i < 0:
            continue
        s = states[i][1]
        cam_x = s.x + EGO_CAMERA_MOUNT_M * math.cos(s.heading_rad)
        pos = {p.ped_id: (p.world[0], p.world[1]) for p in g.pedestrians[: g.n]}
        roi = {pid for pid, (x, y) in pos.items()
               if 0.0 <= x - cam_x <= ROI_AHEAD_M and abs(y) <= ROI_HALF_WIDTH_M}
        out[g.frame_id] = (roi, pos)
    return out


def grants_over_time(run, ego_id):
    """(log times, granted helper lists) of the ego's cycle reports, in log order."""
    ts, sets = [], []
    for t, _, c in run.by_type.get("ego_cycle_t", []):
        if c.ego_id == ego_id:
            ts.append(t)
            sets.append(list(c.selected_ids[: c.n_selected]))
    return ts, sets


def ground_fusion(run, ego_id, roi):
    """cp-detect's FUSED objects against the ROI pedestrians' foot points
    (greedy one-to-one, nearest first, within FUSED_GATE_M)."""
    acc = {"n_gt": 0, "tp": 0, "tp_all": 0, "n_det": 0, "frames": 0, "peds": set(), "per_frame": []}
    for m in run.msgs("fused_objects_t"):
        if m.ego_id != ego_id or m.ego_frame_id not in roi:
            continue
        region, pos = roi[m.ego_frame_id]
        pairs = sorted((math.hypot(o.world_x - x, o.world_y - y), k, pid)
                       for k, o in enumerate(m.objects[: m.n]) for pid, (x, y) in pos.items())
        used_o, hit = set(), set()
        for d, k, pid in pairs:
            if d > FUSED_GATE_M:
                break
            if k not in used_o and pid not in hit:
                used_o.add(k)
                hit.add(pid)
        tp = len(hit & region)
        acc["n_gt"] += len(region)
        acc["tp"] += tp
        acc["tp_all"] += len(hit)
        acc["n_det"] += m.n
        acc["frames"] += 1
        acc["peds"].update(region)
        acc["per_frame"].append([len(region), tp, m.n, 0.0, len(hit)])
    p = acc["tp_all"] / acc["n_det"] if acc["n_det"] else 0.0
    r = acc["tp"] / acc["n_gt"] if acc["n_gt"] else 0.0
    return {"precision": p, "recall": r, "f1": 2 * p * r / (p + r) if p + r else 0.0,
            "n_gt": acc["n_gt"], "tp": acc["tp"], "n_det": acc["n_det"],
            "episodes": 1 if acc["frames"] else 0, "frames": acc["frames"], "pedestrians": len(acc["peds"])}, \
        acc["per_frame"]


def summarize_phase(run_dir, ego_id):
    run = Run(run_dir)
    s = {"dir": run_dir, "exit_status": run.exit_status, "undecodable": run.undecodable,
         "failure": read_failure(run_dir)}
    # --- cycles and decisions
    cycles = [c for c in run.msgs("ego_cycle_t") if c.ego_id == ego_id]
    helped = [c for c in cycles if c.needed_help]
    times = [c.total_us for c in helped]
    chosen = Counter()
    per_cycle = []
    for c in helped:
        sel = list(c.selected_ids[: c.n_selected])
        chosen.update(sel)
        why = {}
        inst = run.instances.get(c.seq)
        if inst:
            vs = {v["id"]: v for v in json.load(open(inst[0]))["vehicles"]}
            for h in sel:
                v = vs.get(h, {})
                why[h] = {"x_m": round(v.get("x", float("nan")), 1), "lane": v.get("lane"),
                          "visual_range_m": v.get("visibility_m"), "per": round(v.get("beta", float("nan")), 3),
                          "speed_mps": v.get("speed_mps")}
        per_cycle.append({"cycle": c.seq, "candidates": c.n_candidates, "selected": sel,
                          "slots": list(c.slots[: c.n_selected]), "F1": c.F1, "F2": c.F2,
                          "total_us": c.total_us, "missed": bool(c.missed), "why": why})
    last = cycles[-1] if cycles else None
    s["cycles"] = {
        "n": len(cycles), "helped": len(helped),
        "misses": int(last.misses) if last else 0, "slips": int(last.slips) if last else 0,
        "deadline_us": int(last.deadline_us) if last else None,
        "solver_budget_hits": sum(1 for c in helped if c.deadline_hit),
        "decision_us_p50": pct(times, 50), "decision_us_p99": pct(times, 99),
        "decision_us_max": max(times) if times else None,
        "chosen_count": dict(sorted(chosen.items())), "per_cycle": per_cycle}
    # --- links (cp-chemu's counters, summed over the run)
    links = defaultdict(lambda: Counter())
    dist = defaultdict(list)
    cbr, late99 = [], []
    for m in run.msgs("link_stats_t"):
        cbr.append(m.cbr)
        late99.append(m.late_p99_us)
        for l in m.links[: m.n_links]:
            k = (l.tx_id, l.rx_id)
            links[k].update(sent=l.sent, delivered=l.delivered, hd=l.lost_hd, sen=l.lost_sen,
                            pro=l.lost_pro, col=l.lost_col)
            dist[k].append(l.distance_m)
    s["links_to_ego"] = {
        str(tx): {"sent": c["sent"], "delivered": c["delivered"],
                  "pdr": c["delivered"] / c["sent"] if c["sent"] else None,
                  "lost": {t: c[t] for t in ("hd", "sen", "pro", "col")},
                  "distance_m": sum(dist[(tx, rx)]) / len(dist[(tx, rx)]) if dist[(tx, rx)] else None}
        for (tx, rx), c in sorted(links.items()) if rx == ego_id}
    s["channel"] = {"cbr_mean": sum(cbr) / len(cbr) if cbr else None,
                    "late_p99_us_max": max(late99) if late99 else None, "reports": len(cbr)}
    # --- frames that crossed the air
    frames = defaultdict(lambda: Counter())
    for f in run.msgs("helper_frame_t"):
        if f.ego_id != ego_id:
            continue
        c = frames[f.helper_id]
        c["frames"] += 1
        c["whole" if f.n_missing == 0 else "partial"] += 1
        c["fragments"] += f.frag_count
        c["missing"] += f.n_missing
    s["frames"] = {str(h): dict(c, fragment_loss=c["missing"] / c["fragments"] if c["fragments"] else None)
                   for h, c in sorted(frames.items())}
    # --- object lists that crossed the air (helpers sharing objects): what
    # the ego passed on to cp-detect, its air bytes (without the signature),
    # and the time from the helper's capture to the ego's bus
    lists, list_lat, list_t = defaultdict(lambda: Counter()), defaultdict(list), defaultdict(list)
    list_dets, list_time, list_capture = {}, {}, {}
    for t, ch, l in run.by_type.get("object_list_t", []):
        if ch != f"HELPER_OBJECTS_{ego_id}" or l.dst_id != ego_id:
            continue
        c = lists[l.src_id]
        c["lists"] += 1
        c["objects"] += l.n
        c["air_bytes"] += LIST_FIXED_BYTES + LIST_OBJECT_BYTES * l.n
        c["empty"] += l.n == 0
        list_lat[l.src_id].append((t - l.reference_utime) / 1000.0)
        list_t[l.src_id].append(t)
        list_dets[(l.src_id, l.frame_id)] = [(float(o.box[0]), float(o.box[1]), float(o.box[2]), float(o.box[3]),
                                             o.score) for o in l.objects[: l.n] if o.class_id == 0]
        list_time[(l.src_id, l.frame_id)] = t
        list_capture[(l.src_id, l.frame_id)] = l.reference_utime
    s["lists"] = {}
    for h, c in sorted(lists.items()):
        span_s = (max(list_t[h]) - min(list_t[h])) / 1e6 if len(list_t[h]) > 1 else 0.0
        s["lists"][str(h)] = dict(c, air_bytes_per_s=c["air_bytes"] / span_s if span_s > 0 else None,
                                  lists_per_s=(c["lists"] - 1) / span_s if span_s > 0 else None,
                                  capture_to_ego_ms_p50=pct(list_lat[h], 50), capture_to_ego_ms_p95=pct(list_lat[h], 95))
    # helper capture to fused output: every FUSED a helper's frame or list triggered
    captures = dict(list_capture)
    for f in run.msgs("helper_frame_t"):
        if f.ego_id == ego_id:
            captures[(f.helper_id, f.frame_id)] = f.capture_utime
    h2f = [(m.output_utime - captures[(m.trigger_source_id, m.trigger_frame_id)]) / 1000.0
           for m in run.msgs("fused_objects_t")
           if m.ego_id == ego_id and m.trigger_source_id != ego_id and (m.trigger_source_id, m.trigger_frame_id) in captures]
    s["helper_to_fused_ms"] = {"p50": pct(h2f, 50), "p95": pct(h2f, 95), "n": len(h2f)}
    # --- detection metrics published by cp-detect (accumulated; last wins)
    ev, ev_steps, ev_last = {}, defaultdict(list), {}
    for m in run.msgs("eval_metrics_t"):
        if m.ego_id == ego_id:
            ev[m.source_id] = {"recall": m.recall, "precision": m.precision, "f1": m.f1,
                               "mean_iou": m.mean_iou, "n_gt": m.n_gt, "n_det": m.n_det, "frames": m.n_frames}
            # the counters are cumulative: one report's increment is one step
            # of evaluated frames ([frames, n_gt, tp, n_det, iou_sum])
            now = (m.n_frames, m.n_gt, m.tp, m.n_det, m.mean_iou * m.tp)
            was = ev_last.get(m.source_id, (0, 0, 0, 0, 0.0))
            if now[0] > was[0]:
                ev_steps[m.source_id].append([now[0] - was[0], now[1] - was[1], now[2] - was[2], now[3] - was[3],
                                              round(now[4] - was[4], 4)])
            ev_last[m.source_id] = now
    def src_name(k):
        return "fused" if k == SOURCE_FUSED else "oracle_all" if k == SOURCE_ORACLE else str(k)
    s["eval"] = {src_name(k): v for k, v in sorted(ev.items())}
    s["eval_steps"] = {src_name(k): v for k, v in sorted(ev_steps.items())}
    # --- the paper's rule per source and per ego+helper pair (Table I)
    gt = {}
    for g in run.msgs("ground_truth_t"):
        gt[(g.vehicle_id, g.frame_id)] = [
            (p.ped_id, list(p.box)) for p in g.pedestrians[: g.n]
            if p.in_view and p.box[2] > 0 and p.box[3] > 0 and p.visible_fraction >= MIN_VISIBLE]
    dets = dict(list_dets)   # a helper's list: its own detector's boxes in its own frame
    for d in run.msgs("detections_t"):
        if d.ego_id == ego_id:
            dets[(d.source_id, d.frame_id)] = [
                (x.x, x.y, x.w, x.h, x.score) for x in d.dets[: d.n] if x.class_id == 0]
    helpers = sorted({int(h) for h in s["frames"]} | {int(h) for h in s["lists"]})
    roi = region_of_interest(run, ego_id)
    ego_frames = sorted(f for (v, f) in dets if v == ego_id and (ego_id, f) in gt and f in roi)
    det_time = {(d.source_id, d.frame_id): t for t, _, d in run.by_type.get("detections_t", []) if d.ego_id == ego_id}
    det_time.update(list_time)
    g_ts, g_sets = grants_over_time(run, ego_id)
    table = {}
    alone = {ego_id: Oracle()}
    alone.update({h: Oracle() for h in helpers})
    pairs = {h: Oracle() for h in helpers}
    granted = Oracle()
    # As cp-detect fuses: each ego frame with the newest frame of the helper
    # that was detected and is at most AGE_FRAMES older; a helper frame that
    # never arrived leaves its pedestrians unfound. Every row's denominator
    # is the frame's region of interest.
    detected = defaultdict(list)
    for (v, fid) in dets:
        detected[v].append(fid)
    for v in detected:
        detected[v].sort()

    def source(h, f):
        cand = [x for x in detected.get(h, []) if f - AGE_FRAMES <= x <= f]
        if cand:
            return (dets[(h, cand[-1])], gt.get((h, cand[-1]), []))
        return ([], gt.get((h, f), []))

    for f in ego_frames:
        region = roi[f][0]
        e = (dets[(ego_id, f)], gt[(ego_id, f)])
        alone[ego_id].add([e], region)
        for h in helpers:
            src = source(h, f)
            alone[h].add([src], region)
            pairs[h].add([e, src], region)
        # Table II: the ego with the helpers of the grant in force when cp-detect saw the ego frame
        i = bisect_right(g_ts, det_time.get((ego_id, f), -1)) - 1
        granted.add([e] + [source(h, f) for h in (g_sets[i] if i >= 0 else [])], region)
    table["ego"] = alone[ego_id].metrics()
    per_frame = {"ego": alone[ego_id].per_frame}
    for h in helpers:
        table[f"H{h}"] = alone[h].metrics()
        table[f"ego+H{h}"] = pairs[h].metrics()
        per_frame[f"H{h}"] = alone[h].per_frame
        per_frame[f"ego+H{h}"] = pairs[h].per_frame
    s["table1"] = table
    s["table1_per_frame"] = per_frame
    ground, ground_rows = ground_fusion(run, ego_id, roi)
    s["table2"] = {"oracle": granted.metrics(), "ground": ground}
    s["table2_per_frame"] = {"oracle": granted.per_frame, "ground": ground_rows}
    s["roi"] = {"ahead_m": ROI_AHEAD_M, "half_width_m": ROI_HALF_WIDTH_M, "ego_frames": len(roi),
                "pedestrian_frames": sum(len(r) for r, _ in roi.values()),
                "pedestrians": len(set().union(*[r for r, _ in roi.values()])) if roi else 0}
    s["ego_frames_evaluated"] = len(ego_frames)
    s["cpu_cores"] = cpu_cores(run_dir)
    return s


def cpu_cores(run_dir):
    """Mean cores per kind of daemon over the run (run_phase.sh's cpu.csv):
    cp-obu.3 counts as cp-obu, the helpers' cp-detect.<id> as cp-detect.helpers."""
    path = os.path.join(run_dir, "cpu.csv")
    if not os.path.exists(path):
        return {}
    out, n = Counter(), Counter()
    for line in open(path).read().splitlines()[1:]:
        parts = line.split(",")
        if len(parts) != 3 or float(parts[2]) <= 0:
            continue
        name = parts[0]
        kind = "cp-detect.helpers" if name.startswith("cp-detect.") else name.split(".")[0]
        out[kind] += float(parts[1]) / float(parts[2])
        n[kind] += 1
    return {k: {"cores": round(v, 3), "processes": n[k]} for k, v in sorted(out.items())}


def read_failure(run_dir):
    """run_phase.sh's failure.txt: a daemon that died, when and why."""
    out = []
    path = os.path.join(run_dir, "failure.txt")
    if os.path.exists(path):
        for line in open(path):
            p = line.split()
            if len(p) == 4:
                rc = int(p[2]) if p[2].lstrip("-").isdigit() else None
                why = (f"killed by signal {signal_name(rc - 128)}" if rc is not None and rc > 128
                       else f"exited with {p[2]}")
                out.append({"when": p[0], "daemon": p[1], "status": p[2], "t_s": p[3], "why": why})
    return out


def signal_name(n):
    import signal
    try:
        return signal.Signals(n).name
    except ValueError:
        return str(n)


NO_FRAMES = "no frames evaluated"


def sample_size(m):
    """What stands behind a number: episodes, ego frames, pedestrians, pedestrian-frames."""
    return (f"{m['episodes']} episode, {m['frames']} ego frames, {m['pedestrians']} pedestrians, "
            f"{m['n_gt']} pedestrian-frames in the region")


def fmt(v, nd=3):
    return "-" if v is None else (f"{v:.{nd}f}" if isinstance(v, float) else str(v))


def print_phase(name, s, out):
    c = s["cycles"]
    print(f"\n== {name}  ({s['dir']})", file=out)
    bad = {k: v for k, v in s["exit_status"].items() if v != "0"}
    print(f"daemons: {len(s['exit_status'])} stopped, {'all cleanly' if not bad else 'NOT clean: ' + str(bad)}", file=out)
    for f in s.get("failure", []):
        print(f"PHASE INCOMPLETE: {f['daemon']} {f['why']} during {f['when']} at t = {f['t_s']} s "
              f"(its log: {os.path.join(s['dir'], 'logs', f['daemon'] + '.log')})", file=out)
    print(f"cycles: {c['n']} ({c['helped']} asked for help); decision p50/p99/max "
          f"{fmt(c['decision_us_p50'])}/{fmt(c['decision_us_p99'])}/{fmt(c['decision_us_max'])} us "
          f"vs deadline {fmt(c['deadline_us'])} us; misses {c['misses']}, slips {c['slips']}, "
          f"solver budget hit {c['solver_budget_hits']}", file=out)
    print(f"helpers chosen (times): {c['chosen_count']}", file=out)
    for pc in c["per_cycle"][:3] + (c["per_cycle"][-1:] if len(c["per_cycle"]) > 3 else []):
        why = "; ".join(f"{h}: x {w['x_m']} m lane {w['lane']} range {fmt(w['visual_range_m'], 0)} m "
                        f"PER {w['per']}" for h, w in pc["why"].items())
        print(f"  cycle {pc['cycle']}: {pc['candidates']} candidates -> {pc['selected']} slots {pc['slots']} "
              f"F1 {pc['F1']:.4f}  [{why}]", file=out)
    print("links helper -> ego (cp-chemu):", file=out)
    for tx, l in s["links_to_ego"].items():
        print(f"  {tx:>3} -> ego: {l['delivered']}/{l['sent']} delivered (PDR {fmt(l['pdr'])}) at "
              f"{fmt(l['distance_m'], 0)} m, lost HD/SEN/PRO/COL {l['lost']['hd']}/{l['lost']['sen']}/"
              f"{l['lost']['pro']}/{l['lost']['col']}", file=out)
    ch = s["channel"]
    print(f"channel: mean CBR {fmt(ch['cbr_mean'])}, worst delivery lateness p99 {fmt(ch['late_p99_us_max'], 0)} us", file=out)
    if s["frames"] or not s.get("lists"):
        print("helper frames at the ego:", file=out)
    for h, f in s["frames"].items():
        print(f"  helper {h}: {f['frames']} frames ({f.get('whole', 0)} whole, {f.get('partial', 0)} partial), "
              f"fragment loss {fmt(f['fragment_loss'])}", file=out)
    if s.get("lists"):
        print("helper object lists at the ego:", file=out)
    for h, l in s.get("lists", {}).items():
        print(f"  helper {h}: {l['lists']} lists ({l['empty']} without objects, {fmt(l['lists_per_s'], 1)}/s), "
              f"{l['objects']} objects, {fmt(l['air_bytes_per_s'], 0)} B/s on the air (signature aside); "
              f"capture to the ego p50/p95 {fmt(l['capture_to_ego_ms_p50'], 0)}/{fmt(l['capture_to_ego_ms_p95'], 0)} ms",
              file=out)
    if s.get("cpu_cores"):
        print("CPU (mean cores over the run): " + ", ".join(
            f"{k} {v['cores']:.2f}" + (f" ({v['processes']})" if v["processes"] > 1 else "")
            for k, v in s["cpu_cores"].items()), file=out)
    hf = s.get("helper_to_fused_ms", {})
    if hf.get("n"):
        print(f"helper capture to fused output: p50 {fmt(hf['p50'], 0)} ms, p95 {fmt(hf['p95'], 0)} ms "
              f"({hf['n']} outputs)", file=out)
    if not s["ego_frames_evaluated"]:
        print("detection: no ego frame was evaluated in this phase (no detections of an ego frame that has "
              "ground truth): no detection metrics", file=out)
        return
    print(f"detection (paper's oracle rule; denominator: {sample_size(s['table1']['ego'])}): "
          "source: IoU / recall / F1", file=out)
    for k, m in s["table1"].items():
        print(f"  {k:>10}: {m['mean_iou']:.2f} / {m['recall']:.3f} / {m['f1']:.3f}  (found {m['tp']} of {m['n_gt']}, "
              f"det {m['n_det']})", file=out)
    t2 = s["table2"]
    for k, label in (("oracle", "ego + granted, oracle rule"), ("ground", "ego + granted, ground-plane fusion")):
        m = t2[k]
        print(f"  {label}: recall {m['recall']:.3f} precision {m['precision']:.3f} F1 {m['f1']:.3f} "
              f"(found {m['tp']} of {m['n_gt']}; {sample_size(m)})", file=out)
    for k, m in s["eval"].items():
        print(f"  cp-detect's own {k:>10} (denominator: the fused sources' truth): IoU {m['mean_iou']:.2f} "
              f"recall {m['recall']:.3f} F1 {m['f1']:.3f} (gt {m['n_gt']}, det {m['n_det']}, frames {m['frames']})",
              file=out)


def plots(summary, out_dir):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return []
    made = []
    phases = summary["phases"]
    # recall of ego alone, best pair, fused per phase
    fig, ax = plt.subplots(figsize=(8, 4))
    names = list(phases)
    ego_r = [phases[n]["table1"].get("ego", {}).get("recall", 0) for n in names]
    fus_r = [phases[n]["table2"]["ground"]["recall"] for n in names]
    orc_r = [phases[n]["table2"]["oracle"]["recall"] for n in names]
    x = range(len(names))
    ax.bar([i - 0.27 for i in x], ego_r, 0.27, label="ego alone")
    ax.bar(list(x), orc_r, 0.27, label="ego + granted (oracle rule)")
    ax.bar([i + 0.27 for i in x], fus_r, 0.27, label="ground-plane fusion")
    ax.set_xticks(list(x))
    ax.set_xticklabels(names, rotation=15)
    ax.set_ylabel("recall at IoU 0.5")
    ax.set_ylim(0, 1)
    ax.legend()
    ax.set_title(f"Pedestrian recall per phase (measured live; region 0-{ROI_AHEAD_M:.0f} m ahead)")
    fig.tight_layout()
    p = os.path.join(out_dir, "recall_per_phase.png")
    fig.savefig(p, dpi=110)
    plt.close(fig)
    made.append(p)
    # per-link PDR vs distance, every phase with an emulated channel
    fig, ax = plt.subplots(figsize=(6, 4))
    for n, s in phases.items():
        pts = [(l["distance_m"], l["pdr"]) for l in s["links_to_ego"].values() if l["pdr"] is not None and l["distance_m"] is not None]
        if pts:
            ax.scatter([d for d, _ in pts], [q for _, q in pts], label=n, s=18)
    ax.set_xlabel("helper-ego distance (m)")
    ax.set_ylabel("PDR helper -> ego")
    ax.set_ylim(0, 1.05)
    ax.legend(fontsize=7)
    ax.set_title("Delivery per link (cp-chemu counters)")
    fig.tight_layout()
    p = os.path.join(out_dir, "link_pdr.png")
    fig.savefig(p, dpi=110)
    plt.close(fig)
    made.append(p)
    return made


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir", help="demo run folder (one sub-folder per phase)")
    ap.add_argument("--ego-id", type=int, default=0)
    ap.add_argument("--phases", nargs="+", required=True, help="phase folder names, in order")
    a = ap.parse_args()
    summary = {"ego_id": a.ego_id, "phases": {}}
    for name in a.phases:
        d = os.path.join(a.run_dir, name)
        if not os.path.exists(os.path.join(d, "run.lcmlog")):
            sys.exit(f"demo_summary: {d}/run.lcmlog missing")
        summary["phases"][name] = summarize_phase(d, a.ego_id)
    out = sys.stdout
    for name, s in summary["phases"].items():
        print_phase(name, s, out)
    ph = summary["phases"]
    print(f"\nTables I and II: the paper's rule with a fixed denominator, the pedestrians 0-{ROI_AHEAD_M:.0f} m "
          f"ahead of the ego camera on the road or its shoulders (|y| <= {ROI_HALF_WIDTH_M} m), seen or not", file=out)
    if "perfect" in ph:
        p = ph["perfect"]
        print("\nTable I (perfect channel, paper's oracle rule): IoU / recall / F1", file=out)
        if not p["ego_frames_evaluated"]:
            print(f"  {NO_FRAMES} in the perfect-channel phase", file=out)
        else:
            print(f"  ({sample_size(p['table1']['ego'])})", file=out)
            for k, m in p["table1"].items():
                print(f"  {k:>10}: {m['mean_iou']:.2f} / {m['recall']:.3f} / {m['f1']:.3f}", file=out)
    cols = [n for n in ("emulated", "paper", "random", "nearest", "farthest", "objects") if n in ph]
    if cols:
        print("\nTable II (emulated channel): ego + granted helpers, oracle rule (ground-plane fusion)", file=out)
        print("            " + "".join(f"{c:>22}" for c in cols), file=out)
        for key in ("mean_iou", "recall", "f1"):
            row = ""
            for c in cols:
                o, g = ph[c]["table2"]["oracle"], ph[c]["table2"]["ground"]
                if not o["frames"]:
                    row += f"{NO_FRAMES:>22}"
                    continue
                row += f"{fmt(o.get(key)):>13} ({fmt(g.get(key)) if g['frames'] else '-'})"
            print(f"  {key:>9} " + row, file=out)
        for c in cols:
            o, g = ph[c]["table2"]["oracle"], ph[c]["table2"]["ground"]
            print(f"  {c}: oracle rule over {sample_size(o)}; ground-plane fusion over {sample_size(g)}", file=out)
    summary["plots"] = plots(summary, a.run_dir)
    with open(os.path.join(a.run_dir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1, default=str)
    print(f"\nsummary: {os.path.join(a.run_dir, 'summary.json')}; plots: {', '.join(summary['plots'])}", file=out)


if __name__ == "__main__":
    main()
