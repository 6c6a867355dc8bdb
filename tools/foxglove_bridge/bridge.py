"""foxglove bridge: live cpobu LCM traffic as a Foxglove WebSocket server
(topics and schemas: lcm_foxglove.py). Runs inside tools/netns.sh next to the
daemons; tools/foxglove.sh starts it and carries its port to the host."""
import argparse
import os
import signal
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

# Only what has a picture or a plot; the OTA traffic stays off the bridge.
CHANNELS = r"(CAM|GT|HELPER_FRAME|DETECTIONS|FUSED|VEH_STATE|EGO_CYCLE|EVAL)_[0-9]+|LINK_STATS"
STATUS_EVERY_S = 10.0

stop = False


def on_signal(_sig, _frm):
    global stop
    stop = True


def main():
    ap = argparse.ArgumentParser(prog="foxglove-bridge", description=__doc__.splitlines()[0])
    ap.add_argument("--host", default="127.0.0.1")
    ap.add_argument("--port", type=int, default=8765, help="WebSocket port (0: any free one)")
    ap.add_argument("--port-file", help="write the port here once the server listens")
    ap.add_argument("--record", help="also record what is bridged into this MCAP file")
    ap.add_argument("--duration", type=float, default=0.0, help="stop after S seconds (default: on SIGINT)")
    ap.add_argument("--url", default=None, help="LCM URL (default $LCM_DEFAULT_URL)")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args()
    if not 0 <= a.port <= 65535 or a.duration < 0:
        sys.exit("foxglove-bridge: --port must be 0..65535 and --duration >= 0")
    import foxglove
    import lcm
    from lcm_foxglove import Converter

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    foxglove.set_log_level("WARN")
    ctx = foxglove.Context()
    conv = Converter(ctx)
    writer = foxglove.open_mcap(a.record, allow_overwrite=True, context=ctx) if a.record else None
    try:
        server = foxglove.start_server(name="cpobu", host=a.host, port=a.port, context=ctx)
    except Exception as e:  # port taken, bad address
        sys.exit(f"foxglove-bridge: cannot listen on {a.host}:{a.port}: {e}")
    port = server.port
    if a.port_file:
        with open(a.port_file + ".part", "w") as f:
            f.write(f"{port}\n")
        os.replace(a.port_file + ".part", a.port_file)
    print(f"foxglove-bridge: ws://{a.host}:{port} bridging LCM channels {CHANNELS}", flush=True)
    lc = lcm.LCM(a.url) if a.url else lcm.LCM()
    lc.subscribe(CHANNELS, lambda ch, data: conv.on_lcm(ch, data, time.time_ns()))
    end = time.monotonic() + a.duration if a.duration else None
    next_status = time.monotonic() + STATUS_EVERY_S
    errors = 0
    while not stop and (end is None or time.monotonic() < end):
        try:
            lc.handle_timeout(200)
        except OSError:        # a signal interrupted the wait, or the socket failed
            if stop:
                break
            errors += 1
            if errors > 100:
                sys.exit("foxglove-bridge: LCM receive keeps failing")
            time.sleep(0.05)
        if not a.quiet and time.monotonic() >= next_status:
            next_status += STATUS_EVERY_S
            print(f"foxglove-bridge: {sum(conv.converted.values())} LCM messages -> "
                  f"{sum(conv.logged.values())} on {len(conv.logged)} topics", flush=True)
    server.stop()
    if writer:
        writer.close()
    bad = sum(conv.undecodable.values())
    print(f"foxglove-bridge: stopped; {sum(conv.converted.values())} LCM messages bridged, {bad} undecodable",
          flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
