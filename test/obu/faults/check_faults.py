"""Measures recovery in a fault-injection run (fault_lib.sh output): the LCM
log against the fault times in events.csv. Prints one PASS/FAIL line per
claim with the measured number, and 'N passed, M failed'; exit 1 on failure.

  --kill-helper H   helper H was SIGKILLed mid-stream: its partial frame
                    closes within frame_idle_ms + 50 ms of its last delivered
                    fragment (by the logger's clock), a replacement is
                    decided within one cycle of the kill, no cycle after the
                    kill selects fewer helpers than it heard Acks from (up to
                    M), and the first that heard M selects a full set
                    without it
  --restarts        every restart (stop, then start of the same daemon) is
                    recovered within two cycles: a full selection and helper
                    frames flowing again (a cycle whose request or an Ack
                    the sidelink lost, up to two, adds a cycle)
  --bus-loss NAME   OBU NAME was paused while deliveries kept coming: it
                    counts the bus's losses (gaps in ota rx_seq), none of
                    them before the pause, no more than were delivered
                    during it, and keeps deciding after
  --bus-load        tools/bus_load.py doubled the bus's load for 10 s:
                    the load was there (>= 0.9x the nominal again); every
                    daemon reported its per-channel bus loss at the stop,
                    with no numbering restart; an OBU's OTA_RX numbers add
                    up (seen + lost = last) and match what cp-chemu
                    delivered, and the ego's link evidence counts the
                    bus's beacons as received (at most its OTA_RX loss); the
                    ego decided every cycle of the load
  --stall NAME      NAME was paused (SIGSTOP) and resumed: FUSED output
                    catches up within 1 s of the resume; --rss0/--rss1 (kB)
                    bound its memory growth; cp-detect counts the camera
                    frames and cycle reports its stop lost on the bus
"""
import argparse
import csv
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "..", "tools"))
from run_log import Run, _types  # noqa: E402

CYCLE_S = 1.0
M = 2
FRAME_IDLE_S = 0.250
CLOSE_SLACK_S = 0.050

OBU_STOP = re.compile(r"lost on the bus \(in gaps; numbering restarts\): OTA_RX (\d+) \((\d+); (\d+)\), "
                      r"camera (\d+) \((\d+); (\d+)\), vehicle state (\d+) \((\d+); (\d+)\)")
OBU_NUMBERS = re.compile(r"OTA_RX numbers: (\d+) seen, last (\d+); link evidence: (\d+) missed beacons the bus "
                         r"lost \(counted received\), (\d+) cp-chemu never decided for us")
OBU_GAP = re.compile(r"(\d+) messages lost on the bus before OTA_RX seq (\d+)")
DETECT_STOP = re.compile(r"final: .*lost on the bus: cam (\d+) helper (\d+) gt (\d+) cycle (\d+) "
                         r"\(numbering restarts (\d+)\)")


class Checks:
    def __init__(self):
        self.passed = self.failed = 0

    def check(self, ok, what):
        print(("PASS " if ok else "FAIL ") + what, flush=True)
        self.passed += bool(ok)
        self.failed += not ok


def events(run_dir):
    out = []
    with open(os.path.join(run_dir, "events.csv")) as f:
        for row in csv.reader(f):
            if len(row) == 3:
                out.append((float(row[0]), row[1], row[2]))
    return out


def delivered_fragments(run_dir, ego=0):
    """(time s, helper, frame_id) of every fragment delivered to the ego."""
    import lcm

    cls = {c.__name__: c for c in _types().values()}
    ota, frag = cls["ota_packet_t"], cls["frame_fragment_t"]
    ota_fp, frag_fp = ota._get_packed_fingerprint(), frag._get_packed_fingerprint()
    out = []
    for ev in lcm.EventLog(os.path.join(run_dir, "run.lcmlog"), "r"):
        if ev.channel != f"OTA_RX_{ego}" or bytes(ev.data[:8]) != ota_fp:
            continue
        p = ota.decode(bytes(ev.data))
        inner = bytes(p.data[: p.len])
        if inner[:8] == frag_fp:
            f = frag.decode(inner)
            out.append((ev.timestamp / 1e6, f.src_id, f.frame_id))
    return out


def cycles(run):
    return [(t / 1e6, m) for t, ch, m in run.by_type.get("ego_cycle_t", []) if ch == "EGO_CYCLE_0"]


def frames(run):
    return [(t / 1e6, m) for t, ch, m in run.by_type.get("helper_frame_t", []) if ch == "HELPER_FRAME_0"]


def full_selection(c, without=None):
    ids = list(c.selected_ids[: c.n_selected])
    return c.n_selected == M and (without is None or without not in ids)


def check_kill(ck, run_dir, run, helper, evs):
    tk = next(t for t, e, d in evs if e == "kill" and d == f"cp-obu.{helper}")
    frags = [x for x in delivered_fragments(run_dir) if x[1] == helper]
    last = [x for x in frags if x[0] <= tk + 1.0]
    ck.check(bool(last), f"helper {helper} had fragments delivered before its kill ({len(last)})")
    if last:
        t_last, _, fid = last[-1]
        # complete_utime: when the ego closed the frame (before re-encoding and publishing it)
        closes = [m.complete_utime / 1e6 for t, m in frames(run) if m.helper_id == helper and m.frame_id == fid
                  and t >= t_last - 1e-3]
        dt = (closes[0] - t_last) if closes else None
        print(f"MEASURE kill_helper partial_close_ms={dt * 1000 if dt is not None else float('nan'):.1f}")
        # The OBU closes it frame_idle_ms after it received the last fragment
        # (+20 ms of the design); the logger's receive time is the reference
        # here, and on the loaded 2-core machine the ego may take that
        # fragment up to a re-encode (tens of ms) later: 50 ms of slack.
        ck.check(dt is not None and dt <= FRAME_IDLE_S + CLOSE_SLACK_S,
                 f"partial frame {fid} of the killed helper closed {dt * 1000 if dt is not None else float('nan'):.0f} ms "
                 f"after its last fragment reached the bus (limit {(FRAME_IDLE_S + CLOSE_SLACK_S) * 1000:.0f} ms)")
    # Cycles whose request went out after the kill (a cycle's start is its
    # report time less the collect window and the decision).
    after = [(t, c) for t, c in cycles(run) if c.needed_help and t - (c.collect_us + c.total_us) / 1e6 > tk]
    for t, c in after[:3]:
        print(f"INFO cycle {c.seq} at +{t - tk:.2f} s: candidates "
              f"{list(c.candidate_ids[: c.n_candidates])} selected {list(c.selected_ids[: c.n_selected])}")
    # Within one cycle: the first decision after the kill (by its own stamp)
    # that leaves the killed helper out and selects as many live helpers as
    # it had Acks from (up to M), at most a cycle after the kill. The ego
    # decides again from the Acks in force helper_lost_ms after it last
    # heard the helper, so a lost request cannot delay it.
    nan = float("nan")
    rep = [c.utime / 1e6 - tk for t, c in cycles(run) if c.needed_help and c.utime / 1e6 > tk and c.n_selected > 0
           and helper not in c.selected_ids[: c.n_selected] and c.n_selected >= min(M, c.n_candidates)]
    print(f"MEASURE kill_helper within_cycle_s={rep[0] if rep else nan:.3f}")
    ck.check(bool(rep) and rep[0] <= CYCLE_S, f"a replacement for helper {helper} decided "
                                             f"{rep[0] if rep else nan:.2f} s after its kill (within one cycle, "
                                             f"{CYCLE_S:.1f} s)")
    ghost = [c.seq for t, c in after if helper in c.candidate_ids[: c.n_candidates]]
    ck.check(not ghost, f"the killed helper {helper} is no candidate after its kill (cycles {ghost})")
    # Every cycle selects as many helpers as it heard Acks from (up to M): a
    # lost Ack or request is the channel's doing, a smaller selection is not.
    short = [c.seq for t, c in after if c.n_selected < min(M, c.n_candidates)]
    ck.check(bool(after) and not short, f"every cycle after the kill selects min({M}, Acks heard) helpers "
                                        f"({len(after)} cycles, short: {short})")
    # The replacement: the first cycle that heard Acks from M live helpers
    # selects all of them. The sidelink may lose a cycle's request or Acks:
    # the streaming helpers' reservations fill many subframes, and one that
    # holds the ego's beacon resource leaves that helper deaf to the ego by
    # half duplex until one side reselects (a kept run lost 8 of 11 ego
    # packets a second at both helpers so, docs/protocol.md). So up to two
    # short-heard cycles may come first.
    full = [(i, t, c) for i, (t, c) in enumerate(after) if c.n_candidates >= M]
    ok = bool(full) and full_selection(full[0][2], without=helper)
    sel = list(full[0][2].selected_ids[: full[0][2].n_selected]) if full else []
    ck.check(ok, f"first cycle after the kill with {M} Acks selected {sel}, a full set without helper {helper}")
    skipped = full[0][0] if full else len(after)
    rec = full[0][1] - tk if full else float("nan")
    limit = (1 + min(skipped, 2)) * CYCLE_S + 0.5
    ck.check(skipped <= 2 and rec <= limit,
             f"replacement decided {rec:.2f} s after the kill, {skipped} short-heard cycle(s) before it "
             f"(at most 2; limit {limit:.2f} s)")
    print(f"MEASURE kill_helper replacement_s={rec:.3f} skipped_cycles={skipped}")


def first_output(run_dir, run, daemon, after):
    """When a restarted daemon is demonstrably up: its first message after
    `after` (cp-world: a vehicle state; cp-chemu: a delivery; the ego: a
    cycle report; a helper: a packet it sent)."""
    import lcm

    if daemon == "cp-obu.0":
        ts = [t for t, c in cycles(run) if t > after]
        return ts[0] if ts else None
    want = {"cp-world": ("VEH_STATE_",), "cp-chemu": ("OTA_RX_",)}.get(daemon, ("OTA_TX",))
    cls = {c.__name__: c for c in _types().values()}
    ota = cls["ota_packet_t"]
    for ev in lcm.EventLog(os.path.join(run_dir, "run.lcmlog"), "r"):
        t = ev.timestamp / 1e6
        if t <= after or not ev.channel.startswith(want):
            continue
        if want == ("OTA_TX",):
            if ota.decode(bytes(ev.data)).src_id != int(daemon.split(".")[1]):
                continue
        return t
    return None


def request_fates(run_dir, ego=0):
    """request_id -> (time sent, OBUs it reached, Acks sent, Acks the ego
    received) of each help request of the ego, from the OTA_TX packets and
    their deliveries matched by (sender, sequence number)."""
    import lcm

    cls = {c.__name__: c for c in _types().values()}
    ota, req, bea = cls["ota_packet_t"], cls["help_request_t"], cls["beacon_t"]
    ota_fp, req_fp, bea_fp = (c._get_packed_fingerprint() for c in (ota, req, bea))
    sent, reached, acks, acked = {}, {}, {}, {}
    ack_of = {}   # (helper, seq) -> request_id
    for ev in lcm.EventLog(os.path.join(run_dir, "run.lcmlog"), "r"):
        if not ev.channel.startswith("OTA_") or bytes(ev.data[:8]) != ota_fp:
            continue
        p = ota.decode(bytes(ev.data))
        inner, key = bytes(p.data[: p.len]), (p.src_id, p.seq)
        if p.src_id == ego and inner[:8] == req_fp:
            rid = req.decode(inner).request_id
            if ev.channel == "OTA_TX":
                sent[rid] = ev.timestamp / 1e6
                ack_of[key] = ("request", rid)
            elif ev.channel != f"OTA_RX_{ego}":
                reached[rid] = reached.get(rid, 0) + 1
        elif p.src_id != ego and inner[:8] == bea_fp:
            if ev.channel == "OTA_TX":
                b = bea.decode(inner)
                if b.ego_id == ego and b.request_id >= 0:
                    ack_of[key] = ("ack", b.request_id)
                    acks[b.request_id] = acks.get(b.request_id, 0) + 1
            elif ev.channel == f"OTA_RX_{ego}" and ack_of.get(key, ("",))[0] == "ack":
                rid = ack_of[key][1]
                acked[rid] = acked.get(rid, 0) + 1
    return {rid: (t, reached.get(rid, 0), acks.get(rid, 0), acked.get(rid, 0)) for rid, t in sent.items()}


def check_restarts(ck, run_dir, run, evs):
    cyc, frs = cycles(run), frames(run)
    # requests the sidelink delivered to no OBU, or lost an Ack of
    channel_lost = {rid for rid, (_, reached, acks, got) in request_fates(run_dir).items()
                    if reached == 0 or got < acks}
    starts = {}
    for t, e, d in evs:
        if e == "stop":
            starts[d] = ("stopped", t)
        elif e == "start" and d in starts and starts[d][0] == "stopped":
            t_stop = starts[d][1]
            starts[d] = ("restarted", t)
            up = first_output(run_dir, run, d, t)
            # Recovery: a full selection decided after the daemon is up
            # again, then a helper frame from one of the selected helpers.
            rec = t_rec = None
            for tc, c in cyc:
                # (an ego is up at its first cycle report, which may recover)
                if up is None or tc < up or not full_selection(c):
                    continue
                sel = set(c.selected_ids[: c.n_selected])
                nxt = [tf for tf, f in frs if tf > tc and f.helper_id in sel]
                if nxt:
                    rec, t_rec = nxt[0] - up, tc
                    break
            # A cycle whose request the sidelink delivered to no OBU, or one
            # of whose Acks it lost (half duplex with a streaming helper's
            # reservation, collisions; docs/protocol.md), is the channel's
            # doing whatever the daemons do: up to two such cycles are
            # allowed on top, as in the kill check.
            lost = [c.request_id for tc, c in cyc
                    if up is not None and up <= tc < (t_rec or float("inf")) and c.request_id in channel_lost]
            n_lost = len(set(lost))   # a decision taken again shares its request
            limit = (2 + min(n_lost, 2)) * CYCLE_S + 1.0
            nan = float("nan")
            ck.check(rec is not None and rec <= limit and n_lost <= 2,
                     f"restart of {d} (down {t - t_stop:.1f} s, up {up - t if up else nan:.1f} s after its start): "
                     f"full selection and helper frames {rec if rec is not None else nan:.2f} s after it was up, "
                     f"{n_lost} cycle(s) before it whose request or an Ack the sidelink lost {lost} (at most 2; "
                     f"limit two cycles, one per such cycle and 1 s: {limit:.1f} s)")
            print(f"MEASURE restart {d} startup_s={up - t if up else nan:.3f} "
                  f"recovery_s={rec if rec is not None else nan:.3f} channel_lost_cycles={n_lost}")


def check_stall_bus_loss(ck, run_dir, tp, tr):
    """cp-detect, stopped, lost what its inputs published meanwhile (its
    socket buffer full): it counts that from their numbering, never more
    than was published during the stop (plus half a second's worth queued
    around it), and no restart."""
    log = open(os.path.join(run_dir, "logs", "cp-detect.log"), errors="replace").read()
    m = DETECT_STOP.findall(log)
    ck.check(bool(m), "cp-detect reported its bus loss at the stop")
    if not m:
        return
    cam, helper, gt, cycle, restarts = (int(x) for x in m[-1])
    print(f"MEASURE stall_bus_loss cam={cam} helper={helper} gt={gt} cycle={cycle} restarts={restarts}")
    for what, lost, ch in (("camera frames", cam, "CAM_0"), ("cycle reports", cycle, "EGO_CYCLE_0")):
        t = channel_times(run_dir, ch)
        sent = sum(1 for x in t if tp <= x <= tr)
        rate = len(t) / max(max(t) - min(t), 1.0) if t else 0.0
        ck.check(0 < lost <= sent + 0.5 * rate,
                 f"cp-detect counted {lost} {what} lost on the bus, of {sent} published during the stop")
    ck.check(restarts == 0, f"cp-detect counted no numbering restart ({restarts})")


def check_stall(ck, run, name, evs, rss0, rss1):
    tp = next(t for t, e, d in evs if e == "pause" and d == name)
    tr = next(t for t, e, d in evs if e == "resume" and d == name)
    fused = [(t / 1e6, m) for t, ch, m in run.by_type.get("fused_objects_t", []) if ch == "FUSED_0"]
    # By the publisher's own stamp (a logger that lags under load logs an
    # output sent just before the stop after it). Both events are stamped
    # just before their signal (fault_lib.sh), so (tp + 0.1 s, tr) is wholly
    # inside the stop.
    during = [t for t, m in fused if tp + 0.1 < m.utime / 1e6 < tr]
    ck.check(not during, f"no FUSED output while {name} was stopped ({len(during)})")
    # Caught up: a FUSED anchored on an ego frame captured after the resume,
    # within 1 s beyond the cadence FUSED had before the stall (on a loaded
    # machine the detector's own cadence is seconds; the stall must not add
    # more than 1 s to it).
    before = [t for t, m in fused if t < tp]
    gaps = sorted(b - a for a, b in zip(before, before[1:]))
    cadence = gaps[len(gaps) // 2] if gaps else 0.0
    fresh = [t for t, m in fused if t > tr and m.oldest_capture_utime / 1e6 > tr - 0.2]
    dt = fresh[0] - tr if fresh else float("nan")
    ck.check(bool(fresh) and dt <= 1.0 + cadence,
             f"FUSED fresh again {dt:.2f} s after the resume (limit 1.0 s + the {cadence:.2f} s cadence before)")
    # After the resume no output fuses a source whose newest frame is from
    # before the pause: such a source is listed and flagged stale.
    unflagged = [(m.seq, m.input_ids[k]) for t, m in fused if t > tr
                 for k, stale in enumerate(list(m.input_stale)[: m.n_inputs])   # LCM's Python decodes a boolean array lazily
                 if m.input_capture_utime[k] / 1e6 < tp and not stale]
    ck.check(not unflagged, f"sources older than the stall flagged stale in every FUSED after the resume "
             f"({len(unflagged)} not flagged" + (f", first: FUSED {unflagged[0][0]} source {unflagged[0][1]})" if unflagged else ")"))
    flagged = sum(1 for t, m in fused if t > tr for st in list(m.input_stale)[: m.n_inputs] if st)
    stale = [(t, t - m.oldest_capture_utime / 1e6) for t, m in fused if tr < t < (fresh[0] if fresh else 1e30)]
    print(f"MEASURE stall {name} catch_up_s={dt:.3f} stale_outputs={len(stale)} stale_inputs_flagged={flagged}"
          + (f" worst_age_s={max(a for _, a in stale):.2f}" if stale else ""))
    if rss0 and rss1:
        ck.check(rss1 - rss0 <= 20 * 1024, f"{name} resident memory {rss0} -> {rss1} kB (growth <= 20 MB)")


def rx_seq_times(run_dir, rx_id):
    """rx_seq -> when the logger received that delivery on OTA_RX_<rx_id>."""
    import lcm

    ota = {c.__name__: c for c in _types().values()}["ota_packet_t"]
    out = {}
    for ev in lcm.EventLog(os.path.join(run_dir, "run.lcmlog"), "r"):
        if ev.channel == f"OTA_RX_{rx_id}":
            out[ota.decode(bytes(ev.data)).rx_seq] = ev.timestamp / 1e6
    return out


def channel_times(run_dir, channel):
    """When the logger received each message on one channel (s)."""
    import lcm

    return [ev.timestamp / 1e6 for ev in lcm.EventLog(os.path.join(run_dir, "run.lcmlog"), "r")
            if ev.channel == channel]


def check_bus_loss(ck, run_dir, run, name, evs):
    tp = next(t for t, e, d in evs if e == "pause" and d == name)
    tr = next(t for t, e, d in evs if e == "resume" and d == name)
    log = open(os.path.join(run_dir, "logs", f"{name}.log"), errors="replace").read()
    stop = OBU_STOP.search(log)
    ck.check(stop is not None, f"{name} reported its bus loss at the stop")
    if stop is None:
        return
    lost, gaps, restarts, cam_lost, _, cam_restarts, st_lost, _, st_restarts = (int(x) for x in stop.groups())
    rx_id = int(name.split(".")[1])
    when = rx_seq_times(run_dir, rx_id)
    in_pause = sum(1 for t in when.values() if tp <= t <= tr)
    print(f"MEASURE bus_loss {name} lost={lost} gaps={gaps} delivered_during_pause={in_pause}")
    # Its socket buffer overflowed while it was stopped: some of what cp-chemu
    # delivered then is lost, never more than was delivered (plus what was
    # queued in the 0.5 s around), and a gap is never a restart.
    span = max(when.values()) - min(when.values()) if when else 1.0
    bound = in_pause + 0.5 * len(when) / max(span, 1.0)
    ck.check(0 < lost <= bound, f"{lost} deliveries counted lost on the bus, of {in_pause} delivered during "
                                f"the {tr - tp:.1f} s stop (at most {bound:.0f})")
    ck.check(restarts == 0, f"no numbering restart counted ({restarts})")
    # The simulator's vehicle state to this OBU shares its socket: what it
    # lost is counted, never more than was published meanwhile. (An ego does
    # not take its camera, cp-detect does; a helper's camera gaps are
    # checked in test_obu_faults.)
    ck.check(cam_lost == 0 and cam_restarts == 0, f"the ego counted no camera loss ({cam_lost}, {cam_restarts})")
    t = channel_times(run_dir, f"VEH_STATE_{rx_id}")
    sent = sum(1 for x in t if tp <= x <= tr)
    rate = len(t) / max(max(t) - min(t), 1.0) if t else 0.0
    print(f"MEASURE bus_loss {name} VEH_STATE_{rx_id} lost={st_lost} published_during_pause={sent}")
    ck.check(bool(t) and st_lost <= sent + 0.5 * rate,
             f"vehicle state: {st_lost} counted lost on the bus, of {sent} published during the stop")
    ck.check(st_restarts == 0, f"vehicle state: no numbering restart counted ({st_restarts})")
    # What the air lost (there is plenty) is never taken for bus loss: a
    # warned gap either ends at a delivery the logger saw at or after the
    # stop, or, before it, skipped only numbers cp-chemu did deliver (the
    # logger saw them: the ego's own socket lost them on this loaded
    # machine, as one CI run showed: 1 delivery 3.1 s before the stop).
    warned = [(int(n), int(s)) for n, s in OBU_GAP.findall(log)]
    early = [(n, s) for n, s in warned if s in when and when[s] < tp]
    unexplained = [(n, s) for n, s in early if not all(s - k in when for k in range(1, n + 1))]
    ck.check(bool(warned) and not unexplained and len(early) <= 3,
             f"{len(warned)} bus-loss warnings; {len(early)} before the stop (at most 3), each skipping only "
             f"deliveries cp-chemu made ({early}; not delivered: {unexplained})")
    after = [t for t, c in cycles(run) if t > tr]
    ck.check(bool(after) and after[0] - tr <= CYCLE_S + 1.0,
             f"the ego reported a cycle {after[0] - tr if after else float('nan'):.2f} s after its resume "
             f"(<= {CYCLE_S + 1.0:.1f} s)")


def check_bus_load(ck, run_dir, run, evs):
    import json

    try:
        rep = json.load(open(os.path.join(run_dir, "bus_load.json")))
    except (OSError, ValueError) as e:
        ck.check(False, f"bus_load.py wrote its report ({e})")
        return
    nom, pub = rep["nominal"], rep["published"]
    ck.check(nom["bytes_per_s"] > 100e3, f"the bed's nominal load {nom['bytes_per_s'] / 1e3:.0f} kB/s, "
                                         f"{nom['msgs_per_s']:.0f} msg/s (> 100 kB/s: it was running)")
    ck.check(pub["s"] >= 9.0 and pub["bytes_per_s"] >= 0.9 * nom["bytes_per_s"]
             and pub["msgs_per_s"] >= 0.9 * nom["msgs_per_s"] and pub["errors"] == 0,
             f"as much again published: {pub['bytes_per_s'] / 1e3:.0f} kB/s, {pub['msgs_per_s']:.0f} msg/s for "
             f"{pub['s']:.1f} s, {pub['errors']} errors (>= 0.9x nominal for >= 9 s)")
    t0, t1 = pub["wall_begin"], pub["wall_end"]
    total = {}
    for k in range(4):
        name = f"cp-obu.{k}"
        log = open(os.path.join(run_dir, "logs", f"{name}.log"), errors="replace").read()
        stop, num = OBU_STOP.search(log), OBU_NUMBERS.search(log)
        ck.check(stop is not None and num is not None, f"{name} reported its bus loss and OTA_RX numbers at the stop")
        if stop is None or num is None:
            continue
        lost, gaps, restarts, cam_lost, _, cam_restarts, st_lost, _, st_restarts = (int(x) for x in stop.groups())
        seen, last, bus_beacons, unobserved = (int(x) for x in num.groups())
        total[name] = (lost, cam_lost, st_lost)
        ck.check(restarts == 0 and cam_restarts == 0 and st_restarts == 0,
                 f"{name}: no numbering restart (OTA_RX {restarts}, camera {cam_restarts}, state {st_restarts})")
        # cp-chemu numbers from 1 when the OBU appears: every number up to
        # the last one it got was either seen or counted lost.
        ck.check(seen + lost == last, f"{name}: OTA_RX {seen} seen + {lost} counted lost = last number {last}")
        when = rx_seq_times(run_dir, k)
        t_stop = next((t for t, e, d in evs if e == "shutdown" and d == name), None)
        # what cp-chemu delivered to it by its stop (the logger's view; it
        # may lose a few of its own under the load, never invent one)
        by_stop = max((s for s, t in when.items() if t_stop is None or t <= t_stop), default=0)
        ck.check(by_stop - 50 <= last <= max(when, default=0),
                 f"{name}: last number {last} against {by_stop} cp-chemu delivered by its stop (the logger's view)")
        warned = sum(int(n) for n, _ in OBU_GAP.findall(log))
        ck.check(warned <= lost, f"{name}: {warned} lost in the gaps it warned of (rate-limited), "
                                 f"at most the {lost} it counted")
        ck.check(bus_beacons <= lost, f"{name}: {bus_beacons} missed beacons counted received by the radio, "
                                      f"of {lost} deliveries the bus lost")
        print(f"MEASURE bus_load {name} ota_rx_lost={lost} gaps={gaps} cam_lost={cam_lost} state_lost={st_lost} "
              f"bus_beacons_counted_received={bus_beacons} unobserved={unobserved}")
    chemu = open(os.path.join(run_dir, "logs", "cp-chemu.log"), errors="replace").read()
    m = re.search(r"OTA_TX lost on the bus (\d+) \(in (\d+) gaps\), sequence restarts (\d+)", chemu)
    ck.check(m is not None and int(m.group(3)) == 0,
             f"cp-chemu reported its OTA_TX bus loss at the stop, no restart ({m.group(0) if m else 'none'})")
    det = open(os.path.join(run_dir, "logs", "cp-detect.log"), errors="replace").read()
    d = DETECT_STOP.findall(det)
    ck.check(bool(d) and int(d[-1][4]) == 0, f"cp-detect reported its bus loss at the stop, no restart "
                                             f"({d[-1] if d else 'none'})")
    if m and d:
        print(f"MEASURE bus_load cp-chemu ota_tx_lost={m.group(1)} gaps={m.group(2)}; cp-detect cam={d[-1][0]} "
              f"helper={d[-1][1]} gt={d[-1][2]} cycle={d[-1][3]}; obus (ota_rx, camera, state)={total}")
    # The ego's cycle reports by their own stamps: one per cycle through the
    # load (its cycle is 1 s; one may straddle each end).
    stamps = [c.utime / 1e6 for _, c in cycles(run)]
    during = [s for s in stamps if t0 <= s <= t1]
    ck.check(len(during) >= int(t1 - t0) - 1,
             f"the ego decided {len(during)} cycles in the {t1 - t0:.1f} s of double load (>= {int(t1 - t0) - 1})")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir")
    ap.add_argument("--kill-helper", type=int)
    ap.add_argument("--restarts", action="store_true")
    ap.add_argument("--stall")
    ap.add_argument("--bus-loss")
    ap.add_argument("--bus-load", action="store_true")
    ap.add_argument("--rss0", type=int, default=0)
    ap.add_argument("--rss1", type=int, default=0)
    a = ap.parse_args()
    run = Run(a.run_dir)
    evs = events(a.run_dir)
    ck = Checks()
    cyc = cycles(run)
    ck.check(len(cyc) >= 5, f"{len(cyc)} ego cycles logged")
    if a.kill_helper is not None:
        check_kill(ck, a.run_dir, run, a.kill_helper, evs)
    if a.restarts:
        check_restarts(ck, a.run_dir, run, evs)
    if a.stall:
        check_stall(ck, run, a.stall, evs, a.rss0, a.rss1)
        if a.stall == "cp-detect":
            tp = next(t for t, e, d in evs if e == "pause" and d == a.stall)
            tr = next(t for t, e, d in evs if e == "resume" and d == a.stall)
            check_stall_bus_loss(ck, a.run_dir, tp, tr)
    if a.bus_loss:
        check_bus_loss(ck, a.run_dir, run, a.bus_loss, evs)
    if a.bus_load:
        check_bus_load(ck, a.run_dir, run, evs)
    print(f"{ck.passed} passed, {ck.failed} failed")
    return 1 if ck.failed else 0


if __name__ == "__main__":
    sys.exit(main())
