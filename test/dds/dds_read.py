#!/usr/bin/env python3
"""Independent DDS reader for the bridge test: the PyPI Cyclone DDS Python
binding (tools/setup.d/60-dds.sh) with Python types that idlc's Python
backend generated from tools/dds_bridge/idl/cpobu_msgs.idl alone. No project
code is involved in reading.

usage: dds_read.py GEN_DIR TOPIC TYPE COUNT TIMEOUT_S
  GEN_DIR  output of `idlc -l py -o GEN_DIR cpobu_msgs.idl`
  TYPE     struct name in cpobu_msgs::msg::dds_, e.g. FusedObjects_
Prints 'dds_read TOPIC TYPE received=R expected=N seqs_ok=0|1 ...' and exits
0 only if the samples with seq 0..N-1 all arrived, once each, in order, and
each is consistent (counts within capacity, jpeg_size = len(jpeg))."""
import sys
import time

def main() -> int:
    if len(sys.argv) != 6:
        print(__doc__, file=sys.stderr)
        return 2
    gen, topic_name, type_name, count, timeout = sys.argv[1:]
    count, timeout = int(count), float(timeout)
    sys.path.insert(0, gen)
    import importlib
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.topic import Topic
    from cyclonedds.sub import DataReader
    from cyclonedds.core import Qos, Policy
    from cyclonedds.util import duration
    mod = importlib.import_module("cpobu_msgs.msg.dds_")
    cls = getattr(mod, type_name)
    dp = DomainParticipant(0)
    tp = Topic(dp, topic_name, cls)
    qos = Qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.History.KeepLast(256))
    rd = DataReader(dp, tp, qos=qos)
    print(f"dds_read {topic_name} ready", flush=True)
    seqs, first, inconsistent = [], None, 0
    end = time.monotonic() + timeout
    while len(seqs) < count and time.monotonic() < end:
        for s in rd.take(N=64):
            if not isinstance(s, cls):
                continue
            seqs.append(s.seq)
            # Internal consistency the IDL promises: counts within capacity,
            # jpeg_size equal to the sequence length.
            if hasattr(s, "jpeg_size") and s.jpeg_size != len(s.jpeg):
                inconsistent += 1
            if hasattr(s, "n") and hasattr(s, "objects") and not 0 <= s.n <= len(s.objects):
                inconsistent += 1
            if first is None:
                first = s
        time.sleep(0.005)
    ok = seqs == list(range(count)) and inconsistent == 0
    desc = ""
    if first is not None:
        fields = list(first.__dataclass_fields__)
        shown = []
        for f in fields[:5] + [f for f in fields if f == "jpeg"]:
            v = getattr(first, f)
            shown.append(f"{f}=<{len(v)} bytes>" if isinstance(v, (bytes, list)) and f == "jpeg" else f"{f}={v!r}")
        desc = f" fields={len(fields)} first=({', '.join(shown)})"
    print(f"dds_read {topic_name} {type_name} received={len(seqs)} expected={count} seqs_ok={int(seqs == list(range(count)))} inconsistent={inconsistent}{desc}"
          f" {'OK' if ok else 'FAIL'}", flush=True)
    return 0 if ok else 1

if __name__ == "__main__":
    sys.exit(main())
