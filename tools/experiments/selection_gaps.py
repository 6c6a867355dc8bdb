"""What the paper lacks, plotted: the GA's optimality gap against the exact
optimum (gap_ga.png) and the two-step vs joint gap (gap_joint.png).
usage: selection_gaps.py RESULTS_DIR"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from selection_common import out_dir_arg, read_csv  # noqa: E402


def rel_gap(opt, got):
    opt, got = np.asarray(opt), np.asarray(got)
    return np.where(np.abs(opt) > 1e-12, (opt - got) / np.abs(opt), 0.0)


def main():
    out = out_dir_arg()
    rows = read_csv(out, "gap_ga.csv")
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for case in sorted({r["case"] for r in rows}):
        sub = [r for r in rows if r["case"] == case]
        g = rel_gap([float(r["F1_exact"]) for r in sub], [float(r["F1_ga"]) for r in sub]) * 100
        xs = np.sort(g)
        ax.plot(xs, np.arange(1, len(xs) + 1) / len(xs), label=f"{case} ({len(xs)} instances)")
    ax.set_xlabel("GA optimality gap in F1 (%)")
    ax.set_ylabel("fraction of instances <= gap")
    ax.set_title("GA vs exact optimum (step 1)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "gap_ga.png"), dpi=120)
    plt.close(fig)

    rows = read_csv(out, "gap_joint.csv")
    slots = np.array([int(r["slots"]) for r in rows])
    g = rel_gap([float(r["F_joint"]) for r in rows], [float(r["F_two_step"]) for r in rows]) * 100
    fig, ax = plt.subplots(figsize=(6, 3.6))
    ax.scatter(slots, g, s=6, alpha=0.5)
    ax.set_xlabel("slots per period")
    ax.set_ylabel("joint - two-step, % of joint F")
    ax.set_title(f"Two-step vs joint optimum ({len(rows)} instances, N=10, M=3)")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "gap_joint.png"), dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
