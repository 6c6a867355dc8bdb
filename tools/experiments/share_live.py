"""Frames against object lists on the live bench (share_live.sh): each run
folder summarized as the demo summary does (tools/demo_summary.py), runs
paired by seed (folder names seed<S>-frames / seed<S>-objects), and the
paired differences objects - frames with a 95 % t interval over the seeds.

Per run: Table II recall and F1 under the oracle rule and the ground-plane
fusion (the fixed region-of-interest denominator), the helpers whose frames
or lists reached the ego and the helpers granted per cycle, the lists' air
bytes per helper per second (signature aside), helper capture to fused
output, and CPU per kind of daemon."""
import argparse
import json
import math
import os
import re
import sys
from collections import defaultdict

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from demo_summary import summarize_phase  # noqa: E402

# two-sided 95 % Student t quantiles by degrees of freedom; a df between
# two entries takes the smaller df's (wider) quantile
T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262, 10: 2.228,
       12: 2.179, 15: 2.131, 20: 2.086, 30: 2.042}


def t95(df):
    return T95[max(k for k in T95 if k <= df)]


def paired(a, b):
    """Mean of b - a over the pairs, its 95 % t interval, and wins/ties/losses of b."""
    d = [y - x for x, y in zip(a, b)]
    n = len(d)
    if n == 0:
        return None
    m = sum(d) / n
    if n < 2:
        return {"mean": m, "lo": None, "hi": None, "n": n}
    sd = math.sqrt(sum((x - m) ** 2 for x in d) / (n - 1))
    h = t95(n - 1) * sd / math.sqrt(n)
    return {"mean": m, "lo": m - h, "hi": m + h, "n": n, "wins": sum(x > 1e-12 for x in d),
            "ties": sum(abs(x) <= 1e-12 for x in d), "losses": sum(x < -1e-12 for x in d)}


def run_metrics(d, ego_id=0):
    s = summarize_phase(d, ego_id)
    t2 = s["table2"]
    served = sorted(set(s["frames"]) | set(s["lists"]))
    granted = [len(c["selected"]) for c in s["cycles"]["per_cycle"]]
    return {
        "oracle_recall": t2["oracle"]["recall"], "oracle_f1": t2["oracle"]["f1"],
        "ground_recall": t2["ground"]["recall"], "ground_f1": t2["ground"]["f1"],
        "ground_precision": t2["ground"]["precision"],
        "oracle_n_gt": t2["oracle"]["n_gt"], "ground_n_gt": t2["ground"]["n_gt"],
        "helpers_reaching_ego": len(served),
        "granted_per_cycle": sum(granted) / len(granted) if granted else 0.0,
        "helper_to_fused_ms_p50": s["helper_to_fused_ms"]["p50"],
        "helper_to_fused_ms_p95": s["helper_to_fused_ms"]["p95"],
        "helper_to_fused_n": s["helper_to_fused_ms"]["n"],
        "cpu_cores": {k: v["cores"] for k, v in s["cpu_cores"].items()},
        "lists": s["lists"], "frames": s["frames"],
        "list_bytes_per_helper_s": (sum(l["air_bytes_per_s"] or 0 for l in s["lists"].values()) / len(s["lists"])
                                    if s["lists"] else None),
        "exit_clean": all(v == "0" for v in s["exit_status"].values()),
    }


METRICS = ("oracle_recall", "ground_recall", "ground_precision", "oracle_f1", "ground_f1", "helpers_reaching_ego",
           "granted_per_cycle", "helper_to_fused_ms_p50", "helper_to_fused_ms_p95")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="run folders seed<S>-frames and seed<S>-objects")
    ap.add_argument("--json", required=True)
    ap.add_argument("--md", required=True)
    a = ap.parse_args()
    by_seed = defaultdict(dict)
    for d in a.runs:
        m = re.search(r"seed(\d+)-(frames|objects)$", os.path.basename(os.path.normpath(d)))
        if not m:
            sys.exit(f"share_live: {d}: not a seed<S>-frames|objects folder")
        by_seed[int(m.group(1))][m.group(2)] = run_metrics(d)
    seeds = sorted(s for s, v in by_seed.items() if "frames" in v and "objects" in v)
    if not seeds:
        sys.exit("share_live: no complete pair")
    out = {"seeds": seeds, "runs": {str(s): by_seed[s] for s in seeds}, "paired": {}, "mean": {}}
    for k in METRICS:
        fa = [by_seed[s]["frames"][k] for s in seeds]
        ob = [by_seed[s]["objects"][k] for s in seeds]
        if any(v is None for v in fa + ob):
            continue
        out["mean"][k] = {"frames": sum(fa) / len(fa), "objects": sum(ob) / len(ob)}
        out["paired"][k] = paired(fa, ob)
    with open(a.json, "w") as f:
        json.dump(out, f, indent=1)
    lines = [f"| metric | frames | objects | objects - frames [95 % t interval] | objects wins / ties / losses |",
             "|---|---|---|---|---|"]
    for k, p in out["paired"].items():
        mn = out["mean"][k]
        ci = f"{p['mean']:+.3f}" + (f" [{p['lo']:+.3f}, {p['hi']:+.3f}]" if p["lo"] is not None else "")
        wtl = f"{p.get('wins', '-')} / {p.get('ties', '-')} / {p.get('losses', '-')}"
        lines.append(f"| {k} | {mn['frames']:.3f} | {mn['objects']:.3f} | {ci} | {wtl} |")
    lines.append("")
    lines.append(f"{len(seeds)} paired seeds ({', '.join(map(str, seeds))}); per run:")
    lines.append("")
    lines.append("| seed | mode | oracle recall | ground recall | helpers reaching the ego | helper to fused p50 / p95 ms | CPU: ego cp-detect / helpers' cp-detect / cp-world |")
    lines.append("|---|---|---|---|---|---|---|")
    for s in seeds:
        for mode in ("frames", "objects"):
            r = by_seed[s][mode]
            c = r["cpu_cores"]
            fmt = lambda v: "-" if v is None else f"{v:.0f}"  # noqa: E731
            lines.append(f"| {s} | {mode} | {r['oracle_recall']:.3f} | {r['ground_recall']:.3f} | "
                         f"{r['helpers_reaching_ego']} | {fmt(r['helper_to_fused_ms_p50'])} / "
                         f"{fmt(r['helper_to_fused_ms_p95'])} | {c.get('cp-detect', 0):.2f} / "
                         f"{c.get('cp-detect.helpers', 0):.2f} / {c.get('cp-world', 0):.2f} |")
    with open(a.md, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
