"""bus-load: adds as much LCM traffic again as the bus carries, to test a
system under a multiple of its nominal load.

It first listens to every channel for --measure seconds: messages and bytes
per second, and the size of each message. It then publishes --factor times
that rate on one channel of its own (--channel, default BUS_LOAD) for
--duration seconds, cycling through the sizes it saw, so the extra load has
the bus's own mix of small packets and large frames. Every daemon's socket
receives multicast traffic whatever its channel, and reads and discards what
it does not subscribe to: the load lands where a real one would.

--out FILE writes what was measured and published (JSON), with the wall
times the load began and ended. Run it inside tools/netns.sh, like the
daemons.
"""
import argparse
import json
import os
import sys
import time


def measure(lcm_mod, seconds):
    lc = lcm_mod.LCM()
    sizes = []

    def on_msg(channel, data):
        sizes.append(len(data))

    sub = lc.subscribe(".*", on_msg)
    t_end = time.monotonic() + seconds
    while True:
        left = t_end - time.monotonic()
        if left <= 0:
            break
        lc.handle_timeout(max(1, int(left * 1000)))
    lc.unsubscribe(sub)
    del lc   # its socket would go on filling with traffic nobody reads
    return sizes


def publish(lcm_mod, channel, sizes, rate_hz, seconds):
    """Publishes at rate_hz, message i of size sizes[i % n], paced by the
    monotonic clock (late messages go at once: the rate is kept on average)."""
    lc = lcm_mod.LCM()   # never subscribes: no receive socket
    payloads = {s: os.urandom(s) for s in set(sizes)}
    sent = errors = nbytes = 0
    wall0, t0 = time.time(), time.monotonic()
    while True:
        now = time.monotonic() - t0
        if now >= seconds:
            break
        due = int(now * rate_hz) + 1
        while sent < due:
            data = payloads[sizes[sent % len(sizes)]]
            try:
                lc.publish(channel, data)
                nbytes += len(data)
            except OSError:
                errors += 1
            sent += 1
        time.sleep(min(0.005, max(0.0, (sent / rate_hz) - (time.monotonic() - t0))))
    elapsed = time.monotonic() - t0
    return {"msgs": sent, "bytes": nbytes, "errors": errors, "s": round(elapsed, 3),
            "msgs_per_s": round(sent / elapsed, 1), "bytes_per_s": round(nbytes / elapsed, 1),
            "wall_begin": wall0, "wall_end": wall0 + elapsed}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--measure", type=float, default=3.0, help="seconds of listening first (default 3)")
    ap.add_argument("--duration", type=float, default=10.0, help="seconds of extra load (default 10)")
    ap.add_argument("--factor", type=float, default=1.0,
                    help="extra load as a multiple of what was measured (default 1: twice the nominal load)")
    ap.add_argument("--channel", default="BUS_LOAD")
    ap.add_argument("--out", help="JSON report")
    a = ap.parse_args()
    if not (a.measure > 0 and a.duration > 0 and a.factor > 0):
        ap.error("--measure, --duration and --factor must be positive")
    try:
        import lcm
    except ImportError:
        sys.exit("bus-load: the lcm Python module is missing (tools/setup.sh installs it in the venv)")
    sizes = measure(lcm, a.measure)
    if not sizes:
        sys.exit(f"bus-load: nothing heard on the bus in {a.measure} s: no load to copy")
    nominal = {"msgs": len(sizes), "bytes": sum(sizes), "s": a.measure,
               "msgs_per_s": round(len(sizes) / a.measure, 1), "bytes_per_s": round(sum(sizes) / a.measure, 1),
               "largest": max(sizes)}
    print(f"bus-load: nominal {nominal['msgs_per_s']:.0f} msg/s, {nominal['bytes_per_s'] / 1e3:.0f} kB/s "
          f"(largest {nominal['largest']} B); adding {a.factor:g}x on {a.channel} for {a.duration:g} s", flush=True)
    pub = publish(lcm, a.channel, sizes, a.factor * len(sizes) / a.measure, a.duration)
    print(f"bus-load: published {pub['msgs']} messages, {pub['bytes'] / 1e6:.1f} MB in {pub['s']:.1f} s "
          f"({pub['msgs_per_s']:.0f} msg/s, {pub['bytes_per_s'] / 1e3:.0f} kB/s), {pub['errors']} errors", flush=True)
    if a.out:
        with open(a.out, "w") as f:
            json.dump({"factor": a.factor, "channel": a.channel, "nominal": nominal, "published": pub}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
