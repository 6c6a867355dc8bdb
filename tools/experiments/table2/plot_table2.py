"""Plot of the Table II experiment: recall of every method with its 95 %
bootstrap interval, the hindsight bound as a line, and the paper's Table II
recall values beside ours. Usage: plot_table2.py TABLE2.json OUT.png"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PAPER = {"paper_ga": 0.40, "random": 0.27, "nearest": 0.15, "farthest": 0.24}
ORDER = ["need", "need_flat", "paper_ga", "paper_exact", "random", "nearest", "farthest", "slowest", "ego"]


def main(src, dst):
    with open(src) as f:
        t = json.load(f)
    names = [m for m in ORDER if t["methods"].get(m)]
    rec = [t["methods"][m]["recall"] for m in names]
    lo = [r - t["methods"][m]["recall_ci95"][0] for m, r in zip(names, rec)]
    hi = [t["methods"][m]["recall_ci95"][1] - r for m, r in zip(names, rec)]
    fig, ax = plt.subplots(figsize=(8, 4.2))
    xs = range(len(names))
    ax.bar(xs, rec, yerr=[lo, hi], capsize=4, color="#4a7fb5", label="cpobu, oracle rule, 95 % CI")
    px = [i + 0.3 for i, m in enumerate(names) if m in PAPER]
    pv = [PAPER[m] for m in names if m in PAPER]
    ax.scatter(px, pv, marker="D", color="#c0392b", zorder=3, label="paper, Table II")
    ax.axhline(t["bound_recall"], color="#555", ls="--", lw=1, label="hindsight best M-set")
    ax.set_xticks(list(xs))
    ax.set_xticklabels(names, rotation=20)
    ax.set_ylabel("recall (fixed denominator)")
    ax.set_title("Table II: %d paired episodes" % t["episodes"])
    ax.set_ylim(0, max([t["bound_recall"]] + rec + pv) * 1.15 + 0.01)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(dst, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
