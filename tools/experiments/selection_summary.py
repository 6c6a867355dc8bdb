"""The short text summary of a selection experiment run (summary.txt), every
number computed here from sel-experiment's CSVs.
usage: selection_summary.py RESULTS_DIR"""
import os
from collections import defaultdict

import numpy as np

from selection_common import out_dir_arg, read_csv


def main():
    out = out_dir_arg()
    lines = []
    f56 = read_csv(out, "fig56.csv")
    by = defaultdict(lambda: defaultdict(list))
    for r in f56:
        for col in ("visual_range_m", "f1_m", "blur_px", "F1"):
            by[r["algo"]][col].append(float(r[col]))
    n56 = len(by["exact"]["F1"])
    lines.append(f"Figs. 5-6 ({n56} instances, N=10, M=3; random = mean of 100 draws per instance)")
    lines.append(f"  {'selection':10s} {'visual range m':>15s} {'weighted f1 m':>14s} {'blur px':>8s} {'F1':>8s}")
    for a in ("exact", "ga", "random", "nearest", "farthest", "slowest"):
        if a in by:
            d = by[a]
            lines.append(f"  {a:10s} {np.mean(d['visual_range_m']):15.2f} {np.mean(d['f1_m']):14.2f} "
                         f"{np.mean(d['blur_px']):8.2f} {np.mean(d['F1']):8.4f}")

    f78 = read_csv(out, "fig78.csv")
    agg = defaultdict(lambda: defaultdict(lambda: defaultdict(list)))
    for r in f78:
        for col in ("goodput_bps", "delivered", "energy_j", "F2"):
            agg[float(r["beta_mean"])][r["alloc"]][col].append(float(r[col]))
    lines.append("")
    lines.append("Figs. 7-8 (exact selection; mean over instances at each E[beta])")
    lines.append(f"  {'E[beta]':>7s} {'alloc':8s} {'goodput Mbit/s':>15s} {'delivered':>10s} {'energy mJ':>10s} "
                 f"{'F2':>8s}")
    for b in sorted(agg):
        for a in ("exact", "ga", "uniform", "random"):
            d = agg[b][a]
            if d:
                lines.append(f"  {b:7.2f} {a:8s} {np.mean(d['goodput_bps']) / 1e6:15.4f} "
                             f"{np.mean(d['delivered']):10.4f} {np.mean(d['energy_j']) * 1e3:10.3f} "
                             f"{np.mean(d['F2']):8.4f}")

    gap = read_csv(out, "gap_ga.csv")
    lines.append("")
    lines.append("GA optimality gap (F1 = step-1 objective; F2 = GA allocation vs exact allocation)")
    for case in sorted({r["case"] for r in gap}):
        sub = [r for r in gap if r["case"] == case]
        e = np.array([float(r["F1_exact"]) for r in sub])
        g = np.array([float(r["F1_ga"]) for r in sub])
        eq = np.abs(e - g) <= 1e-9 * (1 + np.abs(e))
        ratio = np.where(e > 0, g / np.where(e > 0, e, 1), 1.0)
        e2 = np.array([float(r["F2_exact"]) for r in sub])
        g2 = np.array([float(r["F2_ga"]) for r in sub])
        eq2 = np.abs(e2 - g2) <= 1e-9 * (1 + np.abs(e2))
        lines.append(f"  {case}: {len(sub)} instances; GA F1 equals the optimum on {eq.sum()} "
                     f"({100 * eq.mean():.2f} %); mean F1 ratio {ratio.mean():.6f}, worst {ratio.min():.6f}; "
                     f"sum F1 GA / exact {g.sum() / e.sum():.6f}; mean evaluations "
                     f"{np.mean([float(r['ga_evaluations']) for r in sub]):.0f}")
        lines.append(f"  {case}: GA allocation F2 equals the exact F2 on {eq2.sum()} ({100 * eq2.mean():.2f} %); "
                     f"mean F2 ratio {np.mean(np.where(e2 > 0, g2 / np.where(e2 > 0, e2, 1), 1.0)):.6f}")

    jt = read_csv(out, "gap_joint.csv")
    t = np.array([float(r["F_two_step"]) for r in jt])
    j = np.array([float(r["F_joint"]) for r in jt])
    diff = j - t
    rel = np.where(np.abs(j) > 1e-12, diff / np.abs(j), 0.0)
    differ = diff > 1e-9 * (1 + np.abs(j))
    same = np.array([int(r["same_set"]) for r in jt])
    lines.append("")
    lines.append(f"Two-step vs joint (exact both; {len(jt)} instances, N=10, M=3, slots uniform in [50, 399])")
    lines.append(f"  joint F > two-step F on {differ.sum()} instances ({100 * differ.mean():.2f} %); "
                 f"different helper sets on {(same == 0).sum()}")
    lines.append(f"  gap (joint - two-step) / joint: mean {100 * rel.mean():.4f} %, max {100 * rel.max():.4f} %, "
                 f"mean where it differs {100 * (rel[differ].mean() if differ.any() else 0):.4f} %")
    lines.append(f"  min of joint - two-step over all instances: {diff.min():.3e} (never negative beyond rounding)")
    if jt and "n_joint" in jt[0]:
        nt = np.array([int(r["n_two_step"]) for r in jt])
        nj = np.array([int(r["n_joint"]) for r in jt])
        lines.append(f"  where they differ, the joint set has more helpers on {(differ & (nj > nt)).sum()}, fewer on "
                     f"{(differ & (nj < nt)).sum()}, as many on {(differ & (nj == nt)).sum()}; mean size two-step "
                     f"{nt.mean():.3f}, joint {nj.mean():.3f}")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(out, "summary.txt"), "w") as f:
        f.write(text)
    print(text, end="")


if __name__ == "__main__":
    main()
