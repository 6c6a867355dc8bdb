"""Plot of the share comparison: recall (oracle rule and ground-plane fusion)
of frame and object-list sharing against the channel load, with 95 %
bootstrap intervals over each load's episodes. Loads without episodes are
left out. Usage: plot_share.py SHARE.json OUT.png"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MODES = [("frames", "#4a7fb5", "o"), ("objects", "#c0392b", "s"),
         ("objects_all", "#27ae60", "^"), ("mix", "#8e44ad", "D")]


def main(src, dst):
    with open(src) as f:
        t = json.load(f)
    loads = [b for b in t["by_load"] if b["episodes"] > 0]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), sharey=True)
    for ax, key, ci, title in ((axes[0], "recall", "recall_ci95", "oracle rule"),
                               (axes[1], "ground_recall", "ground_recall_ci95", "ground-plane fusion")):
        for k, (mode, colour, marker) in enumerate(MODES):
            xs = [b["density"] + (k - 1.5) * 0.004 for b in loads]
            ys = [b["modes"][mode][key] for b in loads]
            lo = [y - b["modes"][mode][ci][0] for y, b in zip(ys, loads)]
            hi = [b["modes"][mode][ci][1] - y for y, b in zip(ys, loads)]
            ax.errorbar(xs, ys, yerr=[lo, hi], color=colour, marker=marker, capsize=3, label=mode)
        ax.set_xlabel("channel load (background vehicles / m)")
        ax.set_title(title)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("recall (fixed denominator)")
    axes[0].legend(fontsize=8)
    fig.suptitle("Frames vs object lists: %d paired episodes, helpers chosen by %s"
                 % (t["episodes"], t["base_method"]), fontsize=10)
    fig.tight_layout()
    fig.savefig(dst, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
