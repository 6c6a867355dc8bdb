"""lcm2mcap: convert a cpobu LCM log (run.lcmlog) into an MCAP file with the
topics and schemas of the live Foxglove bridge (lcm_foxglove.py).

Two passes over the log: the first notes each frame's capture time (ground
truth is stamped with it, so Foxglove draws it on its frame) and where each
event is, the second converts. Messages keep the log's receive time as their
MCAP log time, written in time order (lcm-logger's receive stamps can be a
fraction of a millisecond out of order; equal stamps keep the log's order).
Prints per LCM channel what became of its messages."""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def convert(log_path, mcap_path, quiet=False):
    import foxglove
    import lcm
    from lcm_foxglove import Converter

    try:
        log = lcm.EventLog(log_path, "r")
    except Exception as e:  # lcm raises IOError/ValueError on a bad file
        raise SystemExit(f"lcm2mcap: cannot read {log_path}: {e}")
    ctx = foxglove.Context()
    conv = Converter(ctx)
    where = []              # (timestamp, file offset) of each event
    while True:
        pos = log.tell()
        ev = log.read_next_event()
        if ev is None:
            break
        conv.remember(ev.data)
        where.append((ev.timestamp, pos))
    log.close()
    n_events = len(where)
    where.sort(key=lambda w: w[0])      # stable: equal stamps stay in log order
    tmp = mcap_path + ".part"
    writer = foxglove.open_mcap(tmp, allow_overwrite=True, context=ctx)
    try:
        log = lcm.EventLog(log_path, "r")
        for _, pos in where:
            log.seek(pos)
            ev = log.read_next_event()
            conv.on_lcm(ev.channel, ev.data, ev.timestamp * 1000)
        log.close()
    finally:
        writer.close()
    os.replace(tmp, mcap_path)
    if not quiet:
        print(f"lcm2mcap: {log_path}: {n_events} LCM messages -> {mcap_path}: "
              f"{sum(conv.logged.values())} messages on {len(conv.logged)} topics")
        for ch in sorted(conv.converted):
            print(f"  {ch:<22} {conv.converted[ch]:>6} converted")
        for ch in sorted(conv.skipped):
            print(f"  {ch:<22} {conv.skipped[ch]:>6} not converted (no picture or plot for it)")
        for ch in sorted(conv.undecodable):
            print(f"  {ch:<22} {conv.undecodable[ch]:>6} undecodable (unknown type or malformed)")
    return conv


def main():
    ap = argparse.ArgumentParser(prog="lcm2mcap", description=__doc__.splitlines()[0])
    ap.add_argument("log", help="LCM log file (run.lcmlog)")
    ap.add_argument("-o", "--out", help="MCAP file to write (default: the log's name with .mcap)")
    ap.add_argument("-q", "--quiet", action="store_true")
    a = ap.parse_args()
    if not os.path.isfile(a.log):
        sys.exit(f"lcm2mcap: no such log file: {a.log}")
    out = a.out or os.path.splitext(a.log)[0] + ".mcap"
    convert(a.log, out, a.quiet)
    return 0


if __name__ == "__main__":
    sys.exit(main())
