"""End-to-end benchmark report of a live run (tools/bench/e2e.sh): latency
from a helper's frame capture to the fused output at the ego, per stage
(encode, air, reassembly, detection, fusion), the ego's decision time, and
each daemon's resident memory over the run. All stamps are the wall clock of
one host: capture_utime from the frame, the rest lcm-logger receive times."""
import argparse
import bisect
import csv
import json
import os
import sys
from collections import defaultdict

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from run_log import _types  # noqa: E402


def pct(v, q):
    if not v:
        return None
    v = sorted(v)
    return v[min(len(v) - 1, max(0, int(round(q / 100.0 * (len(v) - 1)))))]


def stats_ms(v):
    return {"n": len(v), "p50_ms": pct(v, 50), "p95_ms": pct(v, 95), "p99_ms": pct(v, 99),
            "max_ms": max(v) if v else None}


def summary(v):
    return {"n": len(v), "p50": pct(v, 50), "p95": pct(v, 95), "p99": pct(v, 99)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--ego-id", type=int, default=0)
    a = ap.parse_args()
    import lcm

    cls = {c.__name__: c for c in _types().values()}
    fp = {c._get_packed_fingerprint(): n for n, c in cls.items()}
    frag_fp = cls["frame_fragment_t"]._get_packed_fingerprint()
    first_tx, last_rx, capture = {}, {}, {}
    frame_done, det_done = {}, {}
    fused_ts, cycles, cycle_ts = [], [], []
    fused_by_trigger = {}   # (source, frame) -> first FUSED it triggered (logger time)
    ego_cams, t_first, t_last = [], None, None
    for ev in lcm.EventLog(os.path.join(a.run_dir, "run.lcmlog"), "r"):
        name = fp.get(bytes(ev.data[:8]))
        t = ev.timestamp
        t_first = t if t_first is None else t_first
        t_last = t
        if name == "ota_packet_t" and (ev.channel == "OTA_TX" or ev.channel == f"OTA_RX_{a.ego_id}"):
            p = cls["ota_packet_t"].decode(bytes(ev.data))
            inner = bytes(p.data[: p.len])
            if inner[:8] != frag_fp:
                continue
            f = cls["frame_fragment_t"].decode(inner)
            if f.dst_id != a.ego_id:
                continue
            k = (f.src_id, f.frame_id)
            capture[k] = f.capture_utime
            if ev.channel == "OTA_TX":
                first_tx.setdefault(k, t)
            else:
                last_rx[k] = t
        elif name == "helper_frame_t" and ev.channel == f"HELPER_FRAME_{a.ego_id}":
            m = cls["helper_frame_t"].decode(bytes(ev.data))
            frame_done.setdefault((m.helper_id, m.frame_id), t)
        elif name == "detections_t" and ev.channel == f"DETECTIONS_{a.ego_id}":
            m = cls["detections_t"].decode(bytes(ev.data))
            det_done.setdefault((m.source_id, m.frame_id), (t, m.capture_utime, m.forward_ms))
        elif name == "fused_objects_t" and ev.channel == f"FUSED_{a.ego_id}":
            fused_ts.append(t)
            m = cls["fused_objects_t"].decode(bytes(ev.data))
            fused_by_trigger.setdefault((m.trigger_source_id, m.trigger_frame_id), t)
        elif name == "camera_frame_t" and ev.channel == f"CAM_{a.ego_id}":
            m = cls["camera_frame_t"].decode(bytes(ev.data))
            ego_cams.append((m.frame_id, t))
        elif name == "ego_cycle_t":
            m = cls["ego_cycle_t"].decode(bytes(ev.data))
            if m.ego_id == a.ego_id:
                cycle_ts.append(t)
                if m.needed_help:
                    cycles.append(m.total_us)
    fused_ts.sort()

    def fused_after(key, td):
        """The FUSED output the frame's detection triggered (every detected
        frame triggers one), else the first one after its detection."""
        if key in fused_by_trigger:
            return fused_by_trigger[key]
        i = bisect.bisect_left(fused_ts, td)
        return fused_ts[i] if i < len(fused_ts) else None

    st = defaultdict(list)
    for k, t_done in frame_done.items():
        if k not in first_tx or k not in last_rx or k not in capture:
            continue
        st["encode"].append((first_tx[k] - capture[k]) / 1e3)
        st["air"].append((last_rx[k] - first_tx[k]) / 1e3)
        st["reassembly"].append((t_done - last_rx[k]) / 1e3)
        if k in det_done:
            td = det_done[k][0]
            st["detection"].append((td - t_done) / 1e3)
            tf = fused_after(k, td)
            if tf is not None:
                st["fusion"].append((tf - td) / 1e3)
                st["helper_capture_to_fused"].append((tf - capture[k]) / 1e3)
    for (src, fid), (td, cap, fwd) in det_done.items():
        st["forward"].append(fwd)
        if src == a.ego_id:
            tf = fused_after((src, fid), td)
            if tf is not None:
                st["ego_capture_to_fused"].append((tf - cap) / 1e3)
    span_s = (t_last - t_first) / 1e6 if t_first is not None and t_last > t_first else 0.0
    # Frames that reached cp-detect and never got detections: replaced while
    # pending (cp-detect keeps the newest per source), per source.
    dropped = defaultdict(int)
    for k in frame_done:
        dropped[str(k[0])] += k not in det_done
    for fid, _ in ego_cams:
        dropped[str(a.ego_id)] += (a.ego_id, fid) not in det_done
    report = {"stages": {name: stats_ms(v) for name, v in st.items()}}
    report["helper_to_fused_ms"] = summary(st["helper_capture_to_fused"])
    report["ego_to_fused_ms"] = summary(st["ego_capture_to_fused"])
    report["run_s"] = round(span_s, 1)
    report["detected_fps"] = round(len(det_done) / span_s, 2) if span_s else None
    report["ego_camera_hz"] = round(len(ego_cams) / span_s, 2) if span_s else None
    report["ego_cycle_hz"] = round(len(cycle_ts) / span_s, 2) if span_s else None
    report["fused_hz"] = round(len(fused_ts) / span_s, 2) if span_s else None
    report["dropped"] = dict(sorted(dropped.items()))
    report["frames_to_detector"] = len(frame_done) + len(ego_cams)
    report["decision_us"] = {"n": len(cycles), "p50": pct(cycles, 50), "p99": pct(cycles, 99),
                             "max": max(cycles) if cycles else None}
    rss_path = os.path.join(a.run_dir, "rss.csv")
    if os.path.exists(rss_path):
        series = defaultdict(list)
        for row in csv.DictReader(open(rss_path)):
            series[row["daemon"]].append((float(row["seconds"]), float(row["rss_kb"])))
        rss = {}
        for d, pts in sorted(series.items()):
            half = pts[len(pts) // 2:]
            slope = 0.0
            if len(half) >= 2:
                mx = sum(x for x, _ in half) / len(half)
                my = sum(y for _, y in half) / len(half)
                den = sum((x - mx) ** 2 for x, _ in half)
                slope = sum((x - mx) * (y - my) for x, y in half) / den * 60.0 if den else 0.0
            rss[d] = {"first_kb": pts[0][1], "last_kb": pts[-1][1], "max_kb": max(y for _, y in pts),
                      "second_half_slope_kb_per_min": round(slope, 2), "samples": len(pts)}
        report["rss"] = rss
    json.dump(report, open(os.path.join(a.run_dir, "e2e.json"), "w"), indent=1)
    print(f"end-to-end latency (ms), {a.run_dir}:")
    order = ["encode", "air", "reassembly", "detection", "fusion", "helper_capture_to_fused",
             "ego_capture_to_fused", "forward"]
    for name in order:
        s = report["stages"].get(name)
        if s and s["n"]:
            print(f"  {name:>24}: p50 {s['p50_ms']:8.1f}  p95 {s['p95_ms']:8.1f}  p99 {s['p99_ms']:8.1f}  "
                  f"max {s['max_ms']:8.1f}  (n {s['n']})")
    print(f"  over {report['run_s']} s: detected {report['detected_fps']} frames/s, FUSED {report['fused_hz']} /s, "
          f"ego camera {report['ego_camera_hz']} Hz, ego cycles {report['ego_cycle_hz']} Hz; "
          f"dropped per source {report['dropped']} of {report['frames_to_detector']} frames")
    d = report["decision_us"]
    print(f"  ego decision: p50 {d['p50']} us, p99 {d['p99']} us, max {d['max']} us over {d['n']} cycles")
    for name, r in report.get("rss", {}).items():
        print(f"  RSS {name:>12}: first {r['first_kb']:.0f} kB, last {r['last_kb']:.0f} kB, max {r['max_kb']:.0f} kB, "
              f"second-half slope {r['second_half_slope_kb_per_min']} kB/min")
    print(f"report: {os.path.join(a.run_dir, 'e2e.json')}")


if __name__ == "__main__":
    main()
