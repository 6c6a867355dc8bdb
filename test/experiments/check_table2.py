"""Schema and internal consistency of a cp-table2 output folder.
Usage: check_table2.py DIR EPISODES. Exits non-zero naming the first
violation."""
import json
import math
import sys

METHODS = ["paper_ga", "paper_exact", "need", "random", "nearest", "farthest", "slowest", "ego"]
KEYS = ["recall", "precision", "f1", "ap50", "iou_tp", "iou_paper", "recall_ci95"]
M = 3


def fail(msg):
    sys.exit("check_table2: " + msg)


def close(a, b, tol=1e-4):
    return abs(a - b) <= tol * max(1.0, abs(a), abs(b))


def main(d, n_eps):
    t = json.load(open(d + "/table2.json"))
    eps = [json.loads(line) for line in open(d + "/episodes.jsonl")]
    if t["episodes"] != n_eps or len(eps) != n_eps:
        fail("episodes %s / %d lines, expected %d" % (t["episodes"], len(eps), n_eps))
    for m in METHODS:
        if m not in t["methods"]:
            fail("methods lacks " + m)
    avail = [m for m in METHODS if t["methods"][m] is not None]
    for m in METHODS:
        if t["methods"][m] is None and m not in t.get("unavailable", {}):
            fail(m + " is null without a reason in 'unavailable'")
    if "need" not in avail:
        print("# need: " + t["unavailable"]["need"])
    for m in avail:
        x = t["methods"][m]
        for k in KEYS:
            if k not in x:
                fail("%s lacks %s" % (m, k))
        for k in KEYS[:-1]:
            if not (0.0 <= x[k] <= 1.0):
                fail("%s.%s = %s outside [0, 1]" % (m, k, x[k]))
        lo, hi = x["recall_ci95"]
        if not (lo <= x["recall"] + 1e-9 and x["recall"] <= hi + 1e-9):
            fail("%s recall %s outside its CI %s" % (m, x["recall"], x["recall_ci95"]))
        p, r = x["precision"], x["recall"]
        if not close(x["f1"], 2 * p * r / (p + r) if p + r > 0 else 0.0):
            fail(m + " f1 is not the harmonic mean")
        if not close(x["iou_paper"], x["iou_tp"] * x["recall"]):
            fail(m + " iou_paper != iou_tp * recall (a miss counts 0)")
    # Pooled recall from the episode lines.
    for m in avail:
        tp = sum(e["methods"][m]["tp"] for e in eps)
        den = sum(e["methods"][m]["n_roi"] for e in eps)
        if den and not close(tp / den, t["methods"][m]["recall"]):
            fail("%s pooled recall %s != episodes' %s" % (m, t["methods"][m]["recall"], tp / den))
    n_roi = sum(e["roi"] for e in eps)
    bound = sum(e["bound_tp"] for e in eps) / n_roi if n_roi else 0.0
    if not close(bound, t["bound_recall"]):
        fail("bound_recall %s != episodes' %s" % (t["bound_recall"], bound))
    for e in eps:
        ego = e["methods"]["ego"]
        if ego["max_sources"] != 1:
            fail("ego fused %d sources" % ego["max_sources"])
        for m in avail:
            x = e["methods"][m]
            if m != "random" and x["n_roi"] != e["roi"]:
                fail("episode %d: %s denominator %d != %d" % (e["index"], m, x["n_roi"], e["roi"]))
            if x["max_sources"] > M + 1:
                fail("episode %d: %s fused %d sources (M = %d)" % (e["index"], m, x["max_sources"], M))
            for s in x["sets"]:
                if len(s) > M or len(set(s)) != len(s):
                    fail("episode %d: %s chose %s" % (e["index"], m, s))
            if x["recall"] + 1e-12 < ego["recall"]:
                fail("episode %d: ego alone beats %s" % (e["index"], m))
            if m != "random" and x["tp"] > e["bound_tp"]:
                fail("episode %d: %s above the hindsight bound" % (e["index"], m))
        if len(e["methods"]["nearest"]["sets"][0]) != M:
            fail("nearest did not choose M helpers")
    for m in avail:
        if t["methods"][m]["recall"] > t["bound_recall"] + 1e-9:
            fail(m + " above bound_recall")
    rr = t["methods"]["random"]["recall"]
    for m in avail:
        g = t["gap_closed"][m]
        want = (t["methods"][m]["recall"] - rr) / (t["bound_recall"] - rr) if t["bound_recall"] > rr else 0.0
        if not close(g, want):
            fail("gap_closed[%s] = %s, expected %s" % (m, g, want))
    n_pair = t["paired_episodes"]
    for a in ["need", "paper_ga"]:
        if a not in avail:
            continue
        for b in avail:
            if b == a:
                continue
            k = "%s_vs_%s" % (a, b)
            if k not in t["paired"]:
                fail("paired lacks " + k)
            p = t["paired"][k]
            if p["wins"] + p["ties"] + p["losses"] != n_pair:
                fail(k + " wins + ties + losses != paired_episodes")
            if not (p["ci95"][0] <= p["mean"] + 1e-9 <= p["ci95"][1] + 2e-9):
                fail(k + " mean outside its CI")
            diffs = [e["methods"][a]["recall"] - e["methods"][b]["recall"] for e in eps if e["roi"] > 0]
            if not close(p["mean"], sum(diffs) / len(diffs)):
                fail(k + " mean is not the mean paired difference")
            if p["wins"] != sum(1 for x in diffs if x > 1e-9):
                fail(k + " wins miscounted")
    for k in ["table1", "ground_fusion", "channel", "detector"]:
        if k not in t:
            fail("lacks " + k)
    if not (0.0 < t["channel"]["fragment_loss"] < 1.0):
        fail("fragment loss %s" % t["channel"]["fragment_loss"])
    md = open(d + "/table2.md").read()
    for s in ["Table II", "Table I", "0.40", "0.27", "0.224"]:
        if s not in md:
            fail("table2.md lacks " + s)
    png = open(d + "/table2.png", "rb").read(8)
    if png != b"\x89PNG\r\n\x1a\n":
        fail("table2.png is not a PNG")
    if not all(math.isfinite(v) for v in [t["bound_recall"]]):
        fail("bound not finite")
    print("check_table2: %s ok (%d episodes, %d methods)" % (d, n_eps, len(avail)))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], int(sys.argv[2]))
