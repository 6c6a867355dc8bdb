"""Checks the content of a selection experiment folder (tools/experiments/
selection.sh output), not just that its files exist: the CSVs have the rows
the run asked for, every solver respects what its definition promises (the
exact selection and allocation are never beaten, the joint optimum never
loses to the two-step one, the GA never exceeds the optimum and at N=10
almost always reaches it), GA beats random selection on average, goodput
falls as the error rate rises, the plots are real PNG images, and
summary.txt carries the numbers recomputed here from the CSVs.
Prints one line per check and 'N passed, M failed'.
usage: check_selection_experiment.py RESULTS_DIR INSTANCES GAP_INSTANCES"""
import csv
import os
import struct
import sys
from collections import defaultdict

EPS = 1e-9


class Checks:
    def __init__(self):
        self.passed = self.failed = 0

    def check(self, ok, what):
        print(("PASS " if ok else "FAIL ") + what, flush=True)
        if ok:
            self.passed += 1
        else:
            self.failed += 1


def rows(out, name):
    with open(os.path.join(out, name), newline="") as f:
        return list(csv.DictReader(f))


def png_size(path):
    """(width, height) of a PNG file, or None if it is not one."""
    with open(path, "rb") as f:
        head = f.read(24)
    if len(head) < 24 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


def le(a, b):
    return a <= b + EPS * (1 + abs(b))


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__.splitlines()[-1])
    out, R, G = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    c = Checks()

    f56 = rows(out, "fig56.csv")
    per = defaultdict(dict)
    for r in f56:
        per[int(r["instance"])][r["algo"]] = r
    algos = {"exact", "ga", "random", "nearest", "farthest", "slowest"}
    c.check(len(per) == R and all(set(v) == algos for v in per.values()),
            f"fig56.csv: {R} instances x {len(algos)} selections ({len(f56)} rows)")
    beaten = [i for i, v in per.items() for a in algos if not le(float(v[a]["F1"]), float(v["exact"]["F1"]))]
    c.check(not beaten, f"fig56.csv: no selection beats the exact F1 (beaten on {len(beaten)})")
    ga_eq = sum(abs(float(v["ga"]["F1"]) - float(v["exact"]["F1"])) <= EPS for v in per.values())
    c.check(ga_eq >= 0.9 * R, f"fig56.csv: GA equals the exact F1 on {ga_eq}/{R}")
    mean = {a: sum(float(v[a]["F1"]) for v in per.values()) / R for a in algos}
    c.check(mean["ga"] > mean["random"] + 0.1,
            f"fig56.csv: mean F1 GA {mean['ga']:.4f} > random {mean['random']:.4f} + 0.1")
    sizes_ok = all(0 <= float(v[a]["n_selected"]) <= 3 and float(v[a]["visual_range_m"]) >= 0
                   for v in per.values() for a in algos)
    c.check(sizes_ok, "fig56.csv: at most M = 3 helpers, visual ranges >= 0")

    f78 = rows(out, "fig78.csv")
    cell = defaultdict(dict)
    for r in f78:
        cell[(float(r["beta_mean"]), int(r["instance"]))][r["alloc"]] = r
    allocs = {"exact", "ga", "uniform", "random"}
    betas = sorted({b for b, _ in cell})
    c.check(len(betas) == 10 and len(cell) == 10 * R and all(set(v) == allocs for v in cell.values()),
            f"fig78.csv: 10 error rates x {R} instances x {len(allocs)} allocations ({len(f78)} rows)")
    beaten = [k for k, v in cell.items() for a in allocs if not le(float(v[a]["F2"]), float(v["exact"]["F2"]))]
    c.check(not beaten, f"fig78.csv: no allocation beats the exact F2 (beaten in {len(beaten)} cells)")
    share_ok = all(-EPS <= float(v[a]["delivered"]) <= 1 + 1e-6 for v in cell.values() for a in allocs)
    c.check(share_ok, "fig78.csv: delivered share of the demand within [0, 1]")
    gp = {b: sum(float(v["exact"]["goodput_bps"]) for (bb, _), v in cell.items() if bb == b) / R for b in betas}
    c.check(gp[betas[0]] > gp[betas[-1]],
            f"fig78.csv: exact goodput at E[beta] {betas[0]:.2f} {gp[betas[0]]:.0f} > at {betas[-1]:.2f} "
            f"{gp[betas[-1]]:.0f} bit/s")

    gap = rows(out, "gap_ga.csv")
    by_case = defaultdict(list)
    for r in gap:
        by_case[r["case"]].append(r)
    n64 = max(G // 10, 1)
    c.check(len(by_case["N10_M3"]) == G and len(by_case["N64_M8"]) == n64,
            f"gap_ga.csv: {G} instances at N=10, {n64} at N=64")
    over = [r for r in gap if not le(float(r["F1_ga"]), float(r["F1_exact"])) or
            not le(float(r["F2_ga"]), float(r["F2_exact"]))]
    c.check(not over, f"gap_ga.csv: the GA never exceeds the exact F1 or F2 ({len(over)} rows do)")
    eq10 = sum(abs(float(r["F1_ga"]) - float(r["F1_exact"])) <= EPS * (1 + abs(float(r["F1_exact"])))
               for r in by_case["N10_M3"])
    c.check(eq10 >= 0.98 * G, f"gap_ga.csv: GA equals the optimum on {eq10}/{G} at N=10")
    ratios = [float(r["F1_ga"]) / float(r["F1_exact"]) for r in by_case["N64_M8"] if float(r["F1_exact"]) > 0]
    c.check(ratios and sum(ratios) / len(ratios) >= 0.99,
            f"gap_ga.csv: mean GA/exact F1 at N=64 {sum(ratios) / max(len(ratios), 1):.6f} >= 0.99")

    jt = rows(out, "gap_joint.csv")
    nj = max(G // 5, 1)                       # sel-experiment runs G / 5 joint instances
    c.check(len(jt) == nj, f"gap_joint.csv: {nj} instances")
    lose = [r for r in jt if not le(float(r["F_two_step"]), float(r["F_joint"]))]
    c.check(not lose, f"gap_joint.csv: the joint optimum never below the two-step one ({len(lose)} are)")
    f1_lose = [r for r in jt if not le(float(r["F1_joint"]), float(r["F1_two_step"]))]
    c.check(not f1_lose, f"gap_joint.csv: two-step F1 (selected on F1 alone) >= joint F1 ({len(f1_lose)} not)")
    same_diff = [r for r in jt if r["same_set"] == "1" and
                 abs(float(r["F_joint"]) - float(r["F_two_step"])) > 1e-6 * (1 + abs(float(r["F_joint"])))]
    c.check(not same_diff, f"gap_joint.csv: the same helper set gives the same F ({len(same_diff)} differ)")
    slots_ok = all(50 <= int(r["slots"]) <= 399 for r in jt)
    c.check(slots_ok, "gap_joint.csv: slots within [50, 399]")

    for png in ("fig5.png", "fig6.png", "fig7.png", "fig8.png", "gap_ga.png", "gap_joint.png"):
        size = png_size(os.path.join(out, png))
        c.check(size is not None and size[0] >= 300 and size[1] >= 200, f"{png}: a PNG image of {size}")

    with open(os.path.join(out, "summary.txt")) as f:
        summary = f.read()
    want = [f"Figs. 5-6 ({R} instances", f"N10_M3: {G} instances; GA F1 equals the optimum on {eq10} ",
            f"Two-step vs joint (exact both; {nj} instances"]
    missing = [w for w in want if w not in summary]
    c.check(not missing, f"summary.txt carries the recomputed counts (missing: {missing})")
    print(f"{c.passed} passed, {c.failed} failed")
    return 0 if c.failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
