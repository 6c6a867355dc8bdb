"""tools/experiments/control_plane.py on a run folder written here with real
LCM messages (no daemons), every metric worked out by hand: four requests
of ego 0 (the first reaches OBUs 1 and 2, the second none, the third OBU 1,
the fourth both), three Acks of which the ego got two (an Ack to another
ego and a periodic beacon are no Acks of its), two of four cycles
without an Ack, the ego's packets lost to half duplex (1 of 20) and
collisions (5 of 20) in the link statistics, three helper frames. Then the
paired summary on hand-made numbers."""
import os
import sys
import tempfile

SRC = os.environ["CPOBU_SOURCE_DIR"]
sys.path.insert(0, os.path.join(os.environ["CPOBU_BUILD_DIR"], "lcmtypes", "python"))
sys.path.insert(0, os.path.join(SRC, "tools", "experiments"))
import lcm  # noqa: E402
from cp import beacon_t, ego_cycle_t, help_request_t, helper_frame_t, link_stat_t, link_stats_t, ota_packet_t  # noqa: E402
import control_plane  # noqa: E402

T0 = 1_700_000_000_000_000


def ota(src, dst, seq, inner):
    p = ota_packet_t()
    p.utime, p.src_id, p.dst_id, p.seq = T0, src, dst, seq
    p.air_bytes, p.rri_ms = 100, 100
    b = inner.encode()
    p.len = len(b)
    p.data = list(b) + [0] * (ota_packet_t.MAX_BYTES - len(b))
    return p.encode()


def write_run(d):
    os.makedirs(d)
    log = lcm.EventLog(os.path.join(d, "run.lcmlog"), "w", overwrite=True)
    t = [T0]

    def put(ch, data):
        t[0] += 1000
        log.write_event(t[0], ch, data)

    reach = {1: (1, 2), 2: (), 3: (1,), 4: (1, 2)}
    for rid, to in reach.items():
        r = help_request_t()
        r.request_id, r.ego_id = rid, 0
        pkt = ota(0, -1, 100 + rid, r)
        put("OTA_TX", pkt)
        for k in to:
            put(f"OTA_RX_{k}", pkt)
    # Acks: helper 1 for requests 1 and 3 (received), helper 2 for request 1 (lost)
    for src, seq, rid, got in ((1, 10, 1, True), (2, 20, 1, False), (1, 11, 3, True)):
        b = beacon_t()
        b.vehicle_id, b.request_id, b.ego_id = src, rid, 0
        pkt = ota(src, 0, seq, b)
        put("OTA_TX", pkt)
        if got:
            put("OTA_RX_0", pkt)
    b = beacon_t()   # an Ack to another ego's request 1, lost: not ours
    b.vehicle_id, b.request_id, b.ego_id = 2, 1, 7
    put("OTA_TX", ota(2, 7, 21, b))
    b = beacon_t()   # a periodic beacon, received: no Ack
    b.vehicle_id, b.request_id, b.ego_id = 1, -1, -1
    pkt = ota(1, -1, 12, b)
    put("OTA_TX", pkt)
    put("OTA_RX_0", pkt)
    for rid, n in ((1, 2), (2, 0), (3, 1), (4, 0)):
        c = ego_cycle_t()
        c.seq, c.request_id, c.ego_id, c.needed_help, c.n_candidates = rid, rid, 0, True, n
        put("EGO_CYCLE_0", c.encode())
    s = link_stats_t()
    links = []
    for tx, rx, sent, hd, col in ((0, 1, 10, 1, 2), (0, 2, 10, 0, 3), (1, 0, 10, 0, 5)):
        ln = link_stat_t()
        ln.tx_id, ln.rx_id, ln.sent, ln.lost_hd, ln.lost_col = tx, rx, sent, hd, col
        ln.delivered = sent - hd - col
        links.append(ln)
    s.n_links = len(links)
    s.links = links + [link_stat_t() for _ in range(link_stats_t.MAX_LINKS - len(links))]
    put("LINK_STATS", s.encode())
    for k in range(3):
        f = helper_frame_t()
        f.helper_id, f.frame_id = 1, k
        f.missing, f.jpeg = bytes(256), b""
        put("HELPER_FRAME_0", f.encode())
    log.close()


def near(a, b):
    return abs(a - b) < 1e-9


def main():
    d = os.path.join(tempfile.mkdtemp(), "run")
    write_run(d)
    m = control_plane.metrics(d)
    want = {"requests": 4, "reached_none": 1 / 4, "reached_all": 2 / 4, "acks_lost": 1 / 3,
            "cycles_no_ack": 2 / 4, "ego_lost_hd": 1 / 20, "ego_lost_col": 5 / 20, "helper_frames": 3}
    bad = {k: (m[k], v) for k, v in want.items() if not near(m[k], v)}
    if bad:
        sys.exit(f"FAIL metrics (got, want): {bad}")
    print("ok: every metric of the synthetic run as worked out by hand")
    # paired: differences 1 and 3, mean 2, sd sqrt(2), t(1) 12.706 -> half width 12.706
    a = [dict.fromkeys(control_plane.KEYS, 1.0), dict.fromkeys(control_plane.KEYS, 2.0)]
    b = [dict.fromkeys(control_plane.KEYS, 2.0), dict.fromkeys(control_plane.KEYS, 5.0)]
    s = control_plane.paired(a, b)["reached_none"]
    if not (near(s["a"], 1.5) and near(s["b"], 3.5) and near(s["diff"], 2.0) and
            abs(s["ci95"][0] - (2 - 12.706)) < 1e-6 and abs(s["ci95"][1] - (2 + 12.706)) < 1e-6):
        sys.exit(f"FAIL paired summary: {s}")
    print("ok: the paired mean difference and its t interval")


if __name__ == "__main__":
    main()
