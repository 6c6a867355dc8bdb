"""Checks a live run folder (tools/run_phase.sh output) against the claims of
the live scenario test: every daemon stopped cleanly; every ego cycle is
within its deadline or counted as a miss, and misses stay under a bound;
the daemon's decisions equal cp-select's on the instances it logged; the
helper frames carry exactly the holes the emulator made; fused recall beats
the ego alone. Prints one line per check and 'N passed, M failed'."""
import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tools"))
from run_log import Run  # noqa: E402

SOURCE_FUSED = -1


class Checks:
    def __init__(self):
        self.passed = self.failed = 0

    def check(self, ok, what):
        print(("PASS " if ok else "FAIL ") + what, flush=True)
        if ok:
            self.passed += 1
        else:
            self.failed += 1


def ota_fragments(run_dir, ego):
    """Fragment packets the helpers sent to the ego (OTA_TX) and the ones the
    emulator delivered (OTA_RX_<ego>), keyed (helper, frame_id)."""
    import lcm
    from run_log import _types

    by_fp = _types()
    cls = {c.__name__: c for c in by_fp.values()}
    ota_fp = cls["ota_packet_t"]._get_packed_fingerprint()
    frag = cls["frame_fragment_t"]
    frag_fp = frag._get_packed_fingerprint()
    sent, delivered = {}, {}
    for ev in lcm.EventLog(os.path.join(run_dir, "run.lcmlog"), "r"):
        if ev.channel not in ("OTA_TX", f"OTA_RX_{ego}") or bytes(ev.data[:8]) != ota_fp:
            continue
        p = cls["ota_packet_t"].decode(bytes(ev.data))
        inner = bytes(p.data[: p.len])
        if inner[:8] != frag_fp:
            continue
        f = frag.decode(inner)
        if f.dst_id != ego:
            continue
        d = sent if ev.channel == "OTA_TX" else delivered
        d.setdefault((f.src_id, f.frame_id), set()).add(f.frag_index)
    return sent, delivered


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir")
    ap.add_argument("--ego-id", type=int, default=0)
    ap.add_argument("--max-misses", type=int, default=2)
    ap.add_argument("--cp-select", required=True)
    a = ap.parse_args()
    c = Checks()
    run = Run(a.run_dir)

    bad = {k: v for k, v in run.exit_status.items() if v != "0"}
    c.check(len(run.exit_status) >= 5 and not bad,
            f"{len(run.exit_status)} daemons stopped cleanly" + (f" (not: {bad})" if bad else ""))

    cycles = [m for m in run.msgs("ego_cycle_t") if m.ego_id == a.ego_id]
    helped = [m for m in cycles if m.needed_help]
    c.check(len(helped) >= 5, f"{len(helped)} ego cycles asked for help")
    consistent = all(bool(m.missed) == (m.total_us > m.deadline_us) for m in helped)
    misses = max((m.misses for m in cycles), default=0)
    worst = max((m.total_us for m in helped), default=0)
    c.check(consistent, "every cycle within its deadline or flagged as a miss")
    c.check(misses <= a.max_misses, f"deadline misses {misses} <= {a.max_misses} (worst decision {worst} us)")

    agree = compared = 0
    for cyc, (inst, dec) in sorted(run.instances.items()):
        if dec["deadline_hit"]:
            continue                              # the solver stopped early: not comparable
        out = subprocess.run([a.cp_select, "--instance", inst, "--algo", dec["algo"], "--alloc", dec["alloc"],
                              "--seed", str(dec["seed"]), "--pop", str(dec["pop"]), "--generations",
                              str(dec["generations"]), "--stall", str(dec["stall_generations"])],
                             capture_output=True, text=True)
        if out.returncode != 0:
            print(f"  cp-select failed on {inst}: {out.stderr.strip()}")
            compared += 1
            continue
        r = json.loads(out.stdout)
        slots = [g["slots"] for g in sorted(r["grants"], key=lambda g: g["id"])]
        compared += 1
        if r["selected"] == dec["solver"]["selected"] and slots == dec["solver"]["slots"]:
            agree += 1
        else:
            print(f"  cycle {cyc}: daemon {dec['solver']['selected']} {dec['solver']['slots']} vs "
                  f"cp-select {r['selected']} {slots}")
    c.check(compared >= 5 and agree == compared,
            f"daemon decisions equal cp-select's on {agree}/{compared} logged instances")
    taken_ok = all(list(m.selected_ids[: m.n_selected]) == run.instances[m.seq][1]["taken"]["selected"]
                   for m in helped if m.seq in run.instances)
    c.check(taken_ok, "the cycle reports carry the logged decisions")

    sent, delivered = ota_fragments(a.run_dir, a.ego_id)
    frames = [f for f in run.msgs("helper_frame_t") if f.ego_id == a.ego_id]
    n_frag = sum(len(v) for v in sent.values())
    n_deliv = sum(len(v) for v in delivered.values())
    exact = extra = late = 0
    for f in frames:
        got = {k for k in range(f.frag_count) if not f.missing[k]}
        air = delivered.get((f.helper_id, f.frame_id), set())
        exact += got == air
        late += len(air - got)      # delivered after the frame had closed
        extra += len(got - air)     # reached the ego but not the log (lcm-logger lost it)
    c.check(len(frames) >= 5, f"{len(frames)} helper frames reassembled")
    c.check(exact >= 0.8 * len(frames) and late <= 0.05 * n_deliv and extra <= 0.01 * n_deliv,
            f"holes match the emulator's deliveries: {exact}/{len(frames)} frames exact; fragments sent {n_frag}, "
            f"delivered {n_deliv}, late {late}, unlogged {extra}")
    # the emulator's own report on those links agrees with what reached the ego
    stats = {}
    for m in run.msgs("link_stats_t"):
        for l in m.links[: m.n_links]:
            if l.rx_id == a.ego_id:
                s = stats.setdefault(l.tx_id, [0, 0])
                s[0] += l.sent
                s[1] += l.delivered
    helpers = sorted({h for h, _ in sent})
    for h in helpers:
        fs = sum(len(v) for (s, _), v in sent.items() if s == h)
        fd = sum(len(v) for (s, _), v in delivered.items() if s == h)
        if fs < 300 or h not in stats or stats[h][0] == 0:
            continue        # a brief grant is too few (and too bursty) fragments to compare
        link_loss = 1 - stats[h][1] / stats[h][0]
        frag_loss = 1 - fd / fs
        c.check(abs(frag_loss - link_loss) <= 0.10,
                f"helper {h}: fragment loss {frag_loss:.3f} vs emulator link loss {link_loss:.3f} ({fs} fragments)")

    ev = {}
    for m in run.msgs("eval_metrics_t"):
        if m.ego_id == a.ego_id:
            ev[m.source_id] = m
    ego, fused = ev.get(a.ego_id), ev.get(SOURCE_FUSED)
    c.check(ego is not None and fused is not None and fused.recall > ego.recall,
            "fused recall %s beats the ego alone %s" % (
                f"{fused.recall:.3f} ({fused.n_gt} gt)" if fused else "-",
                f"{ego.recall:.3f} ({ego.n_gt} gt)" if ego else "-"))
    print(f"{c.passed} passed, {c.failed} failed")
    return 0 if c.failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
