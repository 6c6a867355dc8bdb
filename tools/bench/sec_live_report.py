"""Security cost in two live runs of the same seeded scenario, one with the
security layer on and one with it off (tools/bench/sec.sh --live): bytes per
over-the-air packet by kind, the sub-channel slots they occupy (whole SPS
resources of S sub-channels of slot_bits bits, as cp-chemu charges them), the
packets and slots per second at the demo's load, the ego's decision time,
the rejections by cause in its cycle reports, and the frame-capture-to-fused
latency from tools/bench/e2e_report.py.
usage: sec_live_report.py ON_DIR OFF_DIR [--slot-bits 1544] [--subchannels 4]"""
import argparse
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from run_log import _types  # noqa: E402

SEC_MAGIC, SEC_TRAILERS = 0xC5, (92, 203)
CAUSES = ["unsigned", "bad_signature", "unknown_signer", "stale", "replayed"]


def pct(v, q):
    v = sorted(v)
    return v[min(len(v) - 1, max(0, int(round(q / 100.0 * (len(v) - 1)))))] if v else None


def ota_stats(run_dir, slot_bits, S):
    import lcm
    by_fp = _types()
    kinds = {}
    t0 = t1 = None
    cycles = []
    for ev in lcm.EventLog(os.path.join(run_dir, "run.lcmlog"), "r"):
        cls = by_fp.get(bytes(ev.data[:8]))
        if cls is None:
            continue
        if cls.__name__ == "ego_cycle_t":
            cycles.append(cls.decode(bytes(ev.data)))
            continue
        if cls.__name__ != "ota_packet_t" or ev.channel != "OTA_TX":
            continue
        p = cls.decode(bytes(ev.data))
        inner = bytes(p.data[: p.len])
        icls = by_fp.get(inner[:8])
        name = icls.__name__ if icls else "unknown"
        signed = len(inner) > 3 and inner[-1] == SEC_MAGIC and (inner[-3] << 8 | inner[-2]) in SEC_TRAILERS
        slots = math.ceil(p.air_bytes * 8 / slot_bits)
        slots = math.ceil(slots / S) * S
        k = kinds.setdefault(name, {"n": 0, "bytes": 0, "slots": 0, "signed": 0})
        k["n"] += 1
        k["bytes"] += p.air_bytes
        k["slots"] += slots
        k["signed"] += signed
        t0 = ev.timestamp if t0 is None else t0
        t1 = ev.timestamp
    span = (t1 - t0) / 1e6 if t0 is not None and t1 > t0 else 1.0
    return kinds, span, cycles


def e2e(run_dir):
    here = os.path.dirname(__file__)
    out = subprocess.run([sys.executable, os.path.join(here, "e2e_report.py"), run_dir], capture_output=True,
                         text=True)
    path = os.path.join(run_dir, "e2e.json")
    if os.path.exists(path):
        try:
            return json.load(open(path)), out.stdout
        except ValueError:
            pass
    return None, out.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("on")
    ap.add_argument("off")
    ap.add_argument("--slot-bits", type=int, default=1544)
    ap.add_argument("--subchannels", type=int, default=4)
    a = ap.parse_args()
    res = {}
    for label, d in (("on", a.on), ("off", a.off)):
        kinds, span, cycles = ota_stats(d, a.slot_bits, a.subchannels)
        totals = [c.total_us for c in cycles if c.needed_help]
        rej = list(cycles[-1].sec_rejected) if cycles and hasattr(cycles[-1], "sec_rejected") else [0] * 5
        acc = cycles[-1].sec_accepted if cycles else 0
        report, text = e2e(d)
        res[label] = {"kinds": kinds, "span_s": span, "decision_p50_us": pct(totals, 50),
                      "decision_p99_us": pct(totals, 99), "decision_max_us": max(totals) if totals else None,
                      "cycles": len(totals), "misses": sum(c.missed for c in cycles),
                      "sec_accepted": acc, "sec_rejected": dict(zip(CAUSES, rej)), "e2e_text": text}
        print(f"== security {label}: {d}, {span:.0f} s of OTA traffic, {len(totals)} cycles with help, "
              f"decision p50 {res[label]['decision_p50_us']} us p99 {res[label]['decision_p99_us']} us, "
              f"misses {res[label]['misses']}")
        print(f"   ego accepted {acc} signed messages and covered fragments; rejected by cause: "
              + ", ".join(f"{c} {n}" for c, n in zip(CAUSES, rej)))
        for name in sorted(kinds):
            k = kinds[name]
            print(f"   {name:18s} {k['n'] / span:7.1f} pkt/s  {k['bytes'] / k['n']:7.1f} B/pkt  "
                  f"{k['slots'] / k['n']:5.2f} slots/pkt  {k['slots'] / span:8.1f} slots/s  signed {k['signed']}/{k['n']}")
        for line in text.splitlines():
            if "capture to fused" in line or "helper capture" in line:
                print("   " + line.strip())
    on, off = res["on"]["kinds"], res["off"]["kinds"]
    print("== added by security (on - off)")
    for name in sorted(set(on) | set(off)):
        o, f = on.get(name), off.get(name)
        if o and f:
            print(f"   {name:18s} +{o['bytes'] / o['n'] - f['bytes'] / f['n']:6.1f} B/pkt  "
                  f"+{o['slots'] / o['n'] - f['slots'] / f['n']:5.2f} slots/pkt")
        elif o:
            print(f"   {name:18s} new: {o['n'] / res['on']['span_s']:.1f} pkt/s, {o['slots'] / res['on']['span_s']:.1f} slots/s")
    s_on = sum(k["slots"] for k in on.values()) / res["on"]["span_s"]
    s_off = sum(k["slots"] for k in off.values()) / res["off"]["span_s"]
    print(f"   all OBUs: {s_on:.0f} slots/s with security, {s_off:.0f} without "
          f"({100.0 * (s_on - s_off) / s_off:+.1f} %); one slot is 1 ms of one sub-channel")
    json.dump({k: {kk: vv for kk, vv in v.items() if kk != "e2e_text"} for k, v in res.items()},
              open(os.path.join(a.on, "..", "sec_live.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
