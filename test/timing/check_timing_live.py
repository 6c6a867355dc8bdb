"""Checks one live run of test_timing_live (tools/run_phase.sh output):

- every ego cycle report's miss flag is its own total against its deadline,
  the cumulative miss counter rises by exactly the misses between two
  consecutive reports, the high-water mark is never below a reported total,
  and the ego's final log line agrees with its last report: no miss silent
  (phase "tight" sets a deadline below the decision's own time, so misses
  happen and are counted);
- the ego's decision p99 is within its deadline (also under the CPU hog:
  the decision is a few milliseconds of work against a 10 ms deadline);
- each OBU's beacon intervals (the senders' own stamps on OTA_TX, consecutive
  sequence numbers): p99 within two periods plus a margin, the jitter
  reported per OBU;
- cp-chemu's subframe slips, counted in its periodic lines and final line,
  never decrease, agree at the end, and stay below a share of the subframes.
Prints one line per check, MEASURE lines with the distributions, and
'N passed, M failed'."""
import argparse
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tools"))
from run_log import Run, _types  # noqa: E402

BOUNDS = {  # phase: (beacon jitter p99 ms, cp-chemu slips per subframe)
    "idle": (25.0, 0.05),
    "hog": (60.0, 0.20),
    "tight": (25.0, 0.05),   # idle, with a deadline below the decision's own time
}


def pct(values, q):
    v = sorted(values)
    return v[min(len(v) - 1, int(q * len(v)))] if v else float("nan")


class Checks:
    def __init__(self):
        self.passed = self.failed = 0

    def check(self, ok, what):
        print(("PASS " if ok else "FAIL ") + what)
        if ok:
            self.passed += 1
        else:
            self.failed += 1


def beacon_stamps(run_dir):
    """{sender: [(seq, utime_us)]} of the beacons every OBU put on OTA_TX."""
    import lcm

    cls = {c.__name__: c for c in _types().values()}
    ota, beacon = cls["ota_packet_t"], cls["beacon_t"]
    ota_fp, beacon_fp = ota._get_packed_fingerprint(), beacon._get_packed_fingerprint()
    out = {}
    for ev in lcm.EventLog(os.path.join(run_dir, "run.lcmlog"), "r"):
        if ev.channel != "OTA_TX" or bytes(ev.data[:8]) != ota_fp:
            continue
        p = ota.decode(bytes(ev.data))
        body = bytes(p.data[: p.len])
        if body[:8] != beacon_fp:
            continue
        b = beacon.decode(body)
        out.setdefault(p.src_id, []).append((b.seq, b.utime))
    return out


def chemu_slips(log_path):
    """(cumulative slips of each periodic line, (subframes, slips) of the stop line)."""
    periodic, final = [], None
    for line in open(log_path, errors="replace"):
        m = re.search(r"period \d+: .* slips=(\d+)", line)
        if m:
            periodic.append(int(m.group(1)))
        m = re.search(r"after (\d+) subframes: .* slips=(\d+)", line)
        if m:
            final = (int(m.group(1)), int(m.group(2)))
    return periodic, final


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir")
    ap.add_argument("--phase", choices=sorted(BOUNDS), required=True)
    ap.add_argument("--ego", type=int, default=0)
    a = ap.parse_args()
    jitter_bound, slip_bound = BOUNDS[a.phase]
    bld = os.environ.get("CPOBU_BUILD_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "build"))
    cfg = subprocess.run([os.path.join(bld, "bin", "cp-obu"), "--id", "1", "--role", "helper", "--print-config"],
                         capture_output=True, text=True).stdout
    period_ms = float(re.search(r"beacon_period_ms = (\d+)", cfg).group(1))
    c = Checks()
    print(f"phase {a.phase}: {a.run_dir}")

    run = Run(a.run_dir)
    cycles = sorted((m for m in run.msgs("ego_cycle_t") if m.ego_id == a.ego), key=lambda m: m.seq)
    c.check(len(cycles) >= 5, f"{len(cycles)} ego cycle reports")
    flag_ok = all(bool(m.missed) == (m.total_us > m.deadline_us) for m in cycles)
    c.check(flag_ok, "every cycle's miss flag is its total against its deadline")
    steps = [(p, q) for p, q in zip(cycles, cycles[1:]) if q.seq == p.seq + 1]
    counter_ok = all(q.misses - p.misses == int(bool(q.missed)) for p, q in steps)
    c.check(bool(steps) and counter_ok,
            f"the miss counter rises by exactly the flagged misses ({len(steps)} consecutive report pairs)")
    hw_ok = all(m.max_total_us >= m.total_us for m in cycles)
    c.check(hw_ok, "the decision high-water mark is never below a reported total")
    ego_log = os.path.join(a.run_dir, "logs", f"cp-obu.{a.ego}.log")
    m = None
    for line in open(ego_log, errors="replace"):
        m = re.search(r"ego: (\d+) cycles .*?, (\d+) misses, (\d+) slips", line) or m
    if cycles and m:
        c.check(int(m.group(2)) >= cycles[-1].misses and int(m.group(3)) >= cycles[-1].slips,
                f"the ego's final line ({m.group(2)} misses, {m.group(3)} slips) covers its last report "
                f"({cycles[-1].misses}, {cycles[-1].slips})")
    else:
        c.check(False, "the ego's final line with its misses and slips")
    totals = [m.total_us for m in cycles]
    deadline = cycles[0].deadline_us if cycles else 0
    p50, p99 = pct(totals, 0.50), pct(totals, 0.99)
    if a.phase == "tight":   # the accounting must see real misses, not only their absence
        n_missed = sum(bool(m.missed) for m in cycles)
        c.check(n_missed >= 1 and cycles[-1].misses >= n_missed,
                f"a {deadline} us deadline is missed and counted: {n_missed} flagged, counter {cycles[-1].misses if cycles else '-'}")
    else:
        c.check(bool(totals) and p99 <= deadline, f"ego decision p99 {p99} us within its deadline {deadline} us")
    print(f"MEASURE {a.phase} decision_us p50={p50} p99={p99} max={max(totals) if totals else 'nan'} "
          f"n={len(totals)} misses={sum(bool(m.missed) for m in cycles)} "
          f"slips={cycles[-1].slips if cycles else 'nan'}")

    # Beacon periods. A streaming helper's beacon goes out with its frame (the
    # capture sets its rhythm) and a control message (request, grant, Ack)
    # takes a beacon's place in the sender's reservation (obu/core/obu_tx.c), so the
    # jitter is measured and reported per role, and the bound holds the
    # longest gaps: no OBU is silent for more than two periods plus a margin.
    stamps = beacon_stamps(a.run_dir)
    gaps, jitter = {}, {}
    for src, seq in stamps.items():
        seq.sort()
        iv = [(u2 - u1) / 1000.0 for (s1, u1), (s2, u2) in zip(seq, seq[1:]) if s2 == s1 + 1]
        gaps[src] = iv
        jitter[src] = [abs(x - period_ms) for x in iv]
    all_gaps = [x for v in gaps.values() for x in v]
    g99 = pct(all_gaps, 0.99)
    c.check(len(stamps) >= 4 and len(all_gaps) >= 20 * len(stamps) and g99 <= 2 * period_ms + jitter_bound,
            f"beacon interval p99 {g99:.1f} ms <= two periods + {jitter_bound} ms "
            f"({len(all_gaps)} intervals of {len(stamps)} OBUs at {period_ms:.0f} ms)")
    for src in sorted(jitter):
        j = jitter[src]
        role = "ego" if src == a.ego else "helper"
        print(f"MEASURE {a.phase} beacon_jitter_ms {role} {src} p50={pct(j, 0.5):.2f} p99={pct(j, 0.99):.2f} "
              f"skipped_periods={sum(1 for x in gaps[src] if x > 1.5 * period_ms)} n={len(j)}")

    periodic, final = chemu_slips(os.path.join(a.run_dir, "logs", "cp-chemu.log"))
    mono = all(y >= x for x, y in zip(periodic, periodic[1:]))
    c.check(bool(periodic) and final is not None and mono and final[1] >= periodic[-1],
            f"cp-chemu's slips counted: {len(periodic)} periodic lines never decrease, final "
            f"{final[1] if final else '-'} >= last periodic {periodic[-1] if periodic else '-'}")
    share = final[1] / final[0] if final and final[0] else float("nan")
    c.check(final is not None and share <= slip_bound,
            f"cp-chemu slipped {final[1] if final else '-'} of {final[0] if final else '-'} subframes "
            f"({share:.4f} <= {slip_bound})")
    print(f"MEASURE {a.phase} chemu_slips={final[1] if final else 'nan'} subframes={final[0] if final else 'nan'}")
    print(f"{c.passed} passed, {c.failed} failed")
    return 0 if c.failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
