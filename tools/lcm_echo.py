"""lcm-echo: text-mode decoder of cpobu LCM traffic, live or from a log file.

One line per message: receive time, channel, type, key fields. Types are
recognised by their fingerprint (the first 8 bytes), so the channel name does
not have to follow the project's naming. Undecodable messages are counted and
printed as such, never fatal.
"""
import argparse
import importlib
import inspect
import os
import re
import sys
import time

KEY_FIELDS = {
    "vehicle_state_t": ["vehicle_id", "seq", "role", "x", "y", "speed_mps", "lane"],
    "camera_frame_t": ["vehicle_id", "frame_id", "jpeg_size"],
    "beacon_t": ["vehicle_id", "seq", "request_id", "ego_id", "volunteer", "x", "speed_mps", "visual_range_m", "cbr"],
    "help_request_t": ["ego_id", "request_id", "x", "visibility_m", "max_helpers"],
    "grant_t": ["ego_id", "seq", "request_id", "n_helpers", "helper_ids", "slots"],
    "frame_fragment_t": ["src_id", "dst_id", "frame_id", "frag_index", "frag_count", "payload_len"],
    "ota_packet_t": ["src_id", "dst_id", "seq", "air_bytes", "len", "inner"],
    "helper_frame_t": ["helper_id", "frame_id", "frag_count", "n_missing", "missing_fraction", "jpeg_size"],
    "detections_t": ["source_id", "frame_id", "n", "forward_ms"],
    "fused_objects_t": ["ego_id", "seq", "n_frames", "n"],
    "ground_truth_t": ["vehicle_id", "frame_id", "n", "visibility_m"],
    "link_stats_t": ["seq", "cbr", "n_links", "late_p99_us"],
    "ego_cycle_t": ["seq", "n_candidates", "n_selected", "selected_ids", "total_us", "missed", "misses",
                    "sec_accepted", "sec_rejected"],
    "frame_manifest_t": ["src_id", "dst_id", "frame_id", "frag_count", "first_index", "n_hashes"],
    "object_list_t": ["src_id", "dst_id", "seq", "grant_seq", "frame_id", "reference_utime", "n"],
    "eval_metrics_t": ["source_id", "n_frames", "n_gt", "recall", "precision"],
    "bridge_status_t": ["lcm_to_dds", "dds_to_lcm", "dropped", "conversion_errors"],
}

# Security trailer after a signed inner message (docs/security.md): its last
# byte is this magic, the two before it the trailer's length; the byte that
# starts the trailer says whether it carries the certificate's digest (1) or
# the whole certificate (2).
SEC_MAGIC, SEC_TRAILER = 0xC5, {92: "digest", 203: "cert"}


def sec_trailer(data):
    """'digest' or 'cert' when data ends in a well-formed security trailer, else None."""
    if len(data) < 3 or data[-1] != SEC_MAGIC:
        return None
    n = data[-3] << 8 | data[-2]
    kind = SEC_TRAILER.get(n)
    return kind if kind and n <= len(data) and data[-n] == (1 if kind == "digest" else 2) else None


# Arrays with a count field: show only the valid entries.
COUNTED = {"helper_ids": "n_helpers", "slots": "n_helpers", "selected_ids": "n_selected"}


def load_types(types_dir):
    sys.path.insert(0, types_dir)
    try:
        pkg = importlib.import_module("cp")
    except ImportError as e:
        sys.exit(f"lcm-echo: cannot import the cp types from {types_dir} ({e}); build first")
    by_fp = {}
    for name in dir(pkg):
        obj = getattr(pkg, name)
        # lcm-gen's __init__ re-exports each class; older layouts export modules
        for cls in [obj] if inspect.isclass(obj) else [c for _, c in inspect.getmembers(obj, inspect.isclass)]:
            if hasattr(cls, "_get_packed_fingerprint"):
                by_fp[cls._get_packed_fingerprint()] = cls
    if not by_fp:
        sys.exit(f"lcm-echo: no LCM types found in {types_dir}/cp")
    return by_fp


def fmt_value(v):
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, (bytes, bytearray)):
        return f"<{len(v)} bytes>"
    if isinstance(v, (list, tuple)):
        if len(v) > 8:
            return "[" + ",".join(fmt_value(x) for x in v[:8]) + f",...({len(v)})]"
        return "[" + ",".join(fmt_value(x) for x in v) + "]"
    if hasattr(v, "__slots__"):
        return "{" + " ".join(f"{s}={fmt_value(getattr(v, s))}" for s in v.__slots__) + "}"
    return str(v)


class Echo:
    def __init__(self, by_fp, full, out):
        self.by_fp, self.full, self.out = by_fp, full, out
        self.count = 0
        self.undecodable = 0

    def describe(self, data):
        cls = self.by_fp.get(bytes(data[:8]))
        if cls is None:
            return None, None
        try:
            return cls, cls.decode(bytes(data))
        except Exception:  # malformed payload: report, do not die
            return cls, None

    def fields(self, cls, msg):
        names = list(msg.__slots__) if self.full else KEY_FIELDS.get(cls.__name__, list(msg.__slots__)[:6])
        parts = []
        for n in names:
            if n == "inner":
                inner = bytes(msg.data[: msg.len])
                icls, imsg = self.describe(inner)
                parts.append(f"inner={icls.__name__ if icls else '?'}" + ("" if imsg or not icls else "(malformed)"))
                signed = sec_trailer(inner)
                parts.append(f"signed={signed}" if signed else "signed=no")
                continue
            v = getattr(msg, n)
            if n in COUNTED and hasattr(msg, COUNTED[n]):
                v = v[: getattr(msg, COUNTED[n])]
            if n in ("jpeg", "payload", "data"):
                v = f"<{len(v)} bytes>"
            parts.append(f"{n}={fmt_value(v)}")
        return " ".join(parts)

    def handle(self, t_us, channel, data):
        self.count += 1
        cls, msg = self.describe(data)
        stamp = time.strftime("%H:%M:%S", time.localtime(t_us / 1e6)) + f".{int(t_us % 1000000):06d}"
        if msg is None:
            self.undecodable += 1
            what = f"<{'malformed ' + cls.__name__ if cls else 'unknown type'}, {len(data)} bytes>"
            print(f"{stamp} {channel} {what}", file=self.out, flush=True)
            return
        print(f"{stamp} {channel} {cls.__name__} {self.fields(cls, msg)}", file=self.out, flush=True)


def main():
    ap = argparse.ArgumentParser(prog="lcm-echo", description=__doc__.splitlines()[0])
    ap.add_argument("log", nargs="?", help="LCM log file to read (default: live traffic)")
    ap.add_argument("-c", "--channel", default=".*", help="channel regex (full match, as LCM does)")
    ap.add_argument("-n", "--count", type=int, default=0, help="stop after N messages")
    ap.add_argument("-t", "--timeout", type=float, default=0.0, help="live: stop after S seconds")
    ap.add_argument("-u", "--url", default=None, help="LCM URL for live traffic (default $LCM_DEFAULT_URL)")
    ap.add_argument("--full", action="store_true", help="print every field, not just the key ones")
    ap.add_argument("--types", default=None, help="directory holding the generated Python package cp")
    a = ap.parse_args()
    try:
        rx = re.compile(a.channel)
    except re.error as e:
        sys.exit(f"lcm-echo: bad channel regex '{a.channel}': {e}")
    if a.count < 0 or a.timeout < 0:
        sys.exit("lcm-echo: --count and --timeout must be >= 0")
    types_dir = a.types or os.path.join(os.environ.get("CPOBU_BUILD_DIR", "build"), "lcmtypes", "python")
    echo = Echo(load_types(types_dir), a.full, sys.stdout)
    import lcm

    if a.log:
        if not os.path.isfile(a.log):
            sys.exit(f"lcm-echo: no such log file: {a.log}")
        try:
            log = lcm.EventLog(a.log, "r")
        except Exception as e:
            sys.exit(f"lcm-echo: cannot read {a.log}: {e}")
        for ev in log:
            if rx.fullmatch(ev.channel):
                echo.handle(ev.timestamp, ev.channel, ev.data)
                if a.count and echo.count >= a.count:
                    break
    else:
        lc = lcm.LCM(a.url) if a.url else lcm.LCM()
        lc.subscribe(a.channel, lambda ch, data: echo.handle(time.time() * 1e6, ch, data))
        end = time.monotonic() + a.timeout if a.timeout else None
        try:
            while not (a.count and echo.count >= a.count):
                left = 0.2 if end is None else min(0.2, end - time.monotonic())
                if left <= 0:
                    break
                lc.handle_timeout(int(left * 1000) + 1)
        except KeyboardInterrupt:
            pass
    print(f"# {echo.count} messages, {echo.undecodable} undecodable", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
