"""Figs. 5-8 of the paper from sel-experiment's CSVs: visual range and motion
blur of each selection (fig5.png, fig6.png), goodput and energy of each
allocation versus the mean packet error rate (fig7.png, fig8.png).
usage: selection_figs.py RESULTS_DIR"""
import os
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from selection_common import out_dir_arg, read_csv  # noqa: E402

SEL_ORDER = ["exact", "ga", "random", "nearest", "farthest", "slowest"]
SEL_LABEL = {"exact": "exact", "ga": "GA (ours)", "random": "random (100 runs)", "nearest": "close-car",
             "farthest": "far-car", "slowest": "slow-car"}
ALLOC_ORDER = ["exact", "ga", "uniform", "random"]
ALLOC_STYLE = {"exact": dict(marker="o", linestyle="-"), "ga": dict(marker="x", linestyle="--"),
               "uniform": dict(marker="s", linestyle="-"), "random": dict(marker="^", linestyle="-")}


def bars(rows, column, ylabel, title, path):
    vals = defaultdict(list)
    for r in rows:
        vals[r["algo"]].append(float(r[column]))
    algos = [a for a in SEL_ORDER if a in vals]
    means = [np.mean(vals[a]) for a in algos]
    sems = [np.std(vals[a], ddof=1) / np.sqrt(len(vals[a])) if len(vals[a]) > 1 else 0 for a in algos]
    fig, ax = plt.subplots(figsize=(6, 3.6))
    ax.bar([SEL_LABEL[a] for a in algos], means, yerr=sems, capsize=3, color="tab:blue")
    ax.set_ylabel(ylabel)
    ax.set_title(f"{title} ({len(vals[algos[0]])} instances, N=10, M=3)")
    ax.tick_params(axis="x", labelrotation=20)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def lines(rows, column, scale, ylabel, title, path):
    vals = defaultdict(lambda: defaultdict(list))
    for r in rows:
        vals[r["alloc"]][float(r["beta_mean"])].append(float(r[column]) * scale)
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for a in ALLOC_ORDER:
        if a not in vals:
            continue
        xs = sorted(vals[a])
        ax.plot(xs, [np.mean(vals[a][x]) for x in xs], label=a, **ALLOC_STYLE[a])
    ax.set_xlabel("mean packet error rate E[beta]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main():
    out = out_dir_arg()
    f56 = read_csv(out, "fig56.csv")
    bars(f56, "visual_range_m", "visual range (m)", "Fig. 5: visual range", os.path.join(out, "fig5.png"))
    bars(f56, "blur_px", "motion blur f2 (pixels)", "Fig. 6: motion blur", os.path.join(out, "fig6.png"))
    f78 = read_csv(out, "fig78.csv")
    lines(f78, "goodput_bps", 1e-6, "goodput (Mbit/s)", "Fig. 7: throughput vs error (exact selection)",
          os.path.join(out, "fig7.png"))
    lines(f78, "energy_j", 1e3, "energy per period (mJ)", "Fig. 8: energy vs error (exact selection)",
          os.path.join(out, "fig8.png"))


if __name__ == "__main__":
    main()
