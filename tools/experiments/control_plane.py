"""The ego's control plane in live runs (tools/run_phase.sh output): how
many of its help requests reached no OBU, or all of them, how many cycles
heard no Ack, what share of the ego's packets each receiver lost to half
duplex and to collisions (the emulator's LINK_STATS), and how many helper
frames reached the ego. With --pair A B it compares runs made in pairs
(same seed, one setting changed) and gives each metric's mean paired
difference with a t-based 95 % interval over the pairs.

  control_plane.py RUN_DIR...             one line per run
  control_plane.py --pair A1 B1 A2 B2 ... runs A_i and B_i share a seed
"""
import argparse
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, os.path.join(HERE, "..", "..", "test", "obu", "faults"))
from run_log import Run  # noqa: E402
from check_faults import cycles, frames, request_fates  # noqa: E402

# two-sided 95 % t quantiles by degrees of freedom (1..30)
T95 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145,
       2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048,
       2.045, 2.042]


def metrics(run_dir, ego=0):
    run = Run(run_dir)
    fates = request_fates(run_dir, ego)
    n_obu = max((r for _, r, _, _ in fates.values()), default=0)
    cyc = [c for _, c in cycles(run) if c.needed_help]
    sent = lost_hd = lost_col = 0
    for _, _, m in run.by_type.get("link_stats_t", []):
        for ln in m.links[: m.n_links]:
            if ln.tx_id == ego:
                sent += ln.sent
                lost_hd += ln.lost_hd
                lost_col += ln.lost_col
    return {
        "run": os.path.basename(os.path.normpath(run_dir)),
        "requests": len(fates),
        "reached_none": sum(1 for _, r, _, _ in fates.values() if r == 0) / max(len(fates), 1),
        "reached_all": sum(1 for _, r, _, _ in fates.values() if r == n_obu) / max(len(fates), 1),
        "acks_lost": sum(s - d for _, _, s, d in fates.values()) / max(sum(s for _, _, s, _ in fates.values()), 1),
        "cycles_no_ack": sum(1 for c in cyc if c.n_candidates == 0) / max(len(cyc), 1),
        "ego_lost_hd": lost_hd / max(sent, 1),
        "ego_lost_col": lost_col / max(sent, 1),
        "helper_frames": len(frames(run)),
    }


KEYS = ["reached_none", "reached_all", "acks_lost", "cycles_no_ack", "ego_lost_hd", "ego_lost_col",
        "helper_frames"]


def line(m):
    return "  ".join([f"{m['run']:>14}", f"{m['requests']:>4} requests"] +
                     [f"{k} {m[k]:.3f}" if k != "helper_frames" else f"{k} {m[k]}" for k in KEYS])


def paired(a, b):
    out = {}
    for k in KEYS:
        d = [y[k] - x[k] for x, y in zip(a, b)]
        n = len(d)
        mean = sum(d) / n
        sd = math.sqrt(sum((v - mean) ** 2 for v in d) / (n - 1)) if n > 1 else float("nan")
        half = T95[min(n - 1, len(T95)) - 1] * sd / math.sqrt(n) if n > 1 else float("nan")
        out[k] = {"a": sum(x[k] for x in a) / n, "b": sum(y[k] for y in b) / n, "diff": mean,
                  "ci95": [mean - half, mean + half], "n": n}
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--pair", action="store_true", help="runs are A1 B1 A2 B2 ...")
    ap.add_argument("--json", help="write the metrics (and the paired summary) here")
    a = ap.parse_args()
    ms = [metrics(d) for d in a.runs]
    for m in ms:
        print(line(m))
    res = {"runs": ms}
    if a.pair:
        if len(ms) % 2:
            sys.exit("control_plane: --pair needs an even number of runs")
        s = paired(ms[0::2], ms[1::2])
        res["paired"] = s
        n = len(ms) // 2
        print(f"paired over {n} seed(s): mean A, mean B, B - A [95 % t interval]")
        for k, v in s.items():
            print(f"  {k:>14}  {v['a']:.3f}  {v['b']:.3f}  {v['diff']:+.3f} [{v['ci95'][0]:+.3f}, {v['ci95'][1]:+.3f}]")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=1)


if __name__ == "__main__":
    main()
