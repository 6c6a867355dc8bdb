"""Consistency of a share comparison (tools/experiments/table2/share.h):
share.json against itself and against table2.json of the same run.
Usage: check_share.py DIR N_EPISODES"""
import json
import sys

MODES = ["frames", "objects", "objects_all", "mix"]
SLOT_BYTES = 1544 / 8
M, HELPERS = 3, 10


def fail(msg):
    sys.exit("check_share: " + msg)


def main(d, n_eps):
    s = json.load(open(d + "/share.json"))
    t = json.load(open(d + "/table2.json"))
    if s.get("format") != "cpobu-table2-share" or s["episodes"] != n_eps:
        fail("format or episode count")
    base = s["base_method"]
    roi = t["roi_pedestrian_frames"]
    for name in MODES:
        m = s["modes"][name]
        if m["roi_pedestrian_frames"] != roi:
            fail("%s: denominator %d, table2 %d" % (name, m["roi_pedestrian_frames"], roi))
        for k in ("recall", "ground_recall"):
            lo, hi = m[k + "_ci95"]
            if not (0 <= lo <= m[k] + 1e-9 and m[k] <= hi + 1e-9 and hi <= 1):
                fail("%s: %s %g outside its interval [%g, %g]" % (name, k, m[k], lo, hi))
        if roi and abs(m["recall"] - m["tp"] / roi) > 1e-5:
            fail("%s: recall is not tp / denominator" % name)
        if m["blocks_per_helper_s"] * SLOT_BYTES + 1e-6 < m["bytes_per_helper_s"]:
            fail("%s: more bytes than the slots hold" % name)
        if m["lists_lost"] > m["lists_sent"]:
            fail("%s: more lists lost than sent" % name)
    fr, ob, oa, mx = (s["modes"][k] for k in MODES)
    # frames is the base method's own Table II row, recomputed
    if abs(fr["recall"] - t["methods"][base]["recall"]) > 1e-5:
        fail("frames recall %g, table2 %s %g" % (fr["recall"], base, t["methods"][base]["recall"]))
    if abs(fr["ground_recall"] - t["ground_fusion"][base]["recall"]) > 1e-5:
        fail("frames ground recall differs from table2")
    if fr["lists_sent"] or ob["fragments_sent"] or oa["fragments_sent"]:
        fail("a mode sent what it does not share")
    if not (fr["helpers_served_per_cycle"] <= M and ob["helpers_served_per_cycle"] <= M):
        fail("more than M helpers served with M granted")
    if not (oa["helpers_served_per_cycle"] <= HELPERS and mx["helpers_served_per_cycle"] <= HELPERS):
        fail("more helpers served than volunteers")
    if oa["helpers_served_per_cycle"] + 1e-9 < ob["helpers_served_per_cycle"]:
        fail("granting every volunteer served fewer than granting M")
    if ob["bytes_per_helper_s"] >= fr["bytes_per_helper_s"] and fr["served_helper_cycles"]:
        fail("a list costs at least a frame")
    loads = s["by_load"]
    if sum(b["episodes"] for b in loads) != n_eps:
        fail("by_load episodes do not add up")
    for name in MODES:
        if sum(b["modes"][name]["roi_pedestrian_frames"] for b in loads) != roi:
            fail("by_load denominators do not add up")
        if sum(b["modes"][name]["tp"] for b in loads) != s["modes"][name]["tp"]:
            fail("by_load hits do not add up")
    dist = s["by_distance"]
    if len(dist) < 2 or dist[0]["min_m"] != 0 or dist[-1]["max_m"] is not None:
        fail("by_distance bands do not cover 0 m to any distance")
    for a, b in zip(dist, dist[1:]):
        if a["max_m"] != b["min_m"]:
            fail("by_distance bands not contiguous")
    for name in MODES:
        m = s["modes"][name]
        sent = sum(b["modes"][name]["sent"] for b in dist)
        lost = sum(b["modes"][name]["lost"] for b in dist)
        want = (m["fragments_sent"] + m["lists_sent"], m["fragments_lost"] + m["lists_lost"])
        if (sent, lost) != want:
            fail("by_distance %s: sent/lost %d/%d, the mode's %d/%d" % ((name, sent, lost) + want))
        for b in dist:
            x = b["modes"][name]
            lo, hi = x["recall_ci95"]
            if x["roi_pedestrian_frames"] and not lo - 1e-9 <= x["recall"] <= hi + 1e-9:
                fail("by_distance %s: recall outside its interval" % name)
            if x["tp"] > x["roi_pedestrian_frames"] or (x["sent"] and not 0 <= x["loss"] <= 1):
                fail("by_distance %s: hits beyond the denominator or a loss outside [0, 1]" % name)
    for k, p in s["paired"].items():
        lo, hi = p["ci95"]
        if not lo - 1e-9 <= p["mean"] <= hi + 1e-9:
            fail("paired %s: mean outside its interval" % k)
    print("check_share: ok (%d episodes)" % n_eps)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], int(sys.argv[2]))
