#!/usr/bin/env python3
"""PDR and error types versus distance: simulated (solid) over analytical
(dashed), from two CSVs with the header distance_m,pdr,p_hd,p_sen,p_pro,p_col
written by `cp-slsim` (docs/sidelink.md layout)."""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HEADER = ["distance_m", "pdr", "p_hd", "p_sen", "p_pro", "p_col"]


def load(path):
    with open(path, newline="") as f:
        r = csv.reader(f)
        head = next(r)
        if head != HEADER:
            sys.exit(f"plot_sidelink: {path}: header {head} is not {HEADER}")
        cols = {k: [] for k in HEADER}
        for row in r:
            for k, v in zip(HEADER, row):
                cols[k].append(float(v))
    return cols


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--ana", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    sim, ana = load(a.sim), load(a.ana)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    ax1.plot(sim["distance_m"], sim["pdr"], "b-", lw=2, label="PDR simulated (SPS)")
    ax1.plot(ana["distance_m"], ana["pdr"], "k--", lw=2, label="PDR analytical")
    ax1.set_xlabel("distance [m]")
    ax1.set_ylabel("PDR")
    ax1.set_ylim(0, 1)
    ax1.grid(True)
    ax1.legend(loc="lower left")
    colours = {"p_hd": "b", "p_sen": "m", "p_pro": "r", "p_col": "k"}
    for k, c in colours.items():
        ax2.plot(sim["distance_m"], sim[k], c + "-", lw=2, label=f"{k[2:].upper()} sim")
        ax2.plot(ana["distance_m"], ana[k], c + "--", lw=1.5, label=f"{k[2:].upper()} ana")
    ax2.set_yscale("log")
    ax2.set_ylim(1e-5, 1)
    ax2.set_xlabel("distance [m]")
    ax2.set_ylabel("error probability")
    ax2.grid(True, which="both", alpha=0.4)
    ax2.legend(loc="lower right", ncol=2, fontsize=8)
    fig.suptitle(a.title)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
