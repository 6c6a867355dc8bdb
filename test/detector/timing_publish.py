"""Publisher, listener and checker of the cp-detect timing test
(timing_detect.sh), over LCM udpm inside tools/netns.sh.

  timing_publish.py run TESTDATA SECONDS OUT.json
      the ego (1) and three helpers (4, 5, 6) send 640x480 frames at 10 Hz
      each, on staggered phases, for SECONDS; every DETECTIONS_1 and FUSED_1
      is recorded with its receive time; the summary goes to OUT.json.
  timing_publish.py check OUT.json DETECT_LOG MAX_AGE_MS DEADLINE_MS BOUND_MS
      checks the run against cp-detect's final counters: prints one line per
      check and 'N passed, M failed'; exit 0 when all pass.

The checks are accounting, exact whatever the machine's speed: every frame
the daemon received is detected, dropped or pending at the end; every FUSED
is triggered by a frame we sent, stamped with that frame's capture time;
every source's stale flag agrees with its age at the output time; every
object's age is its output time minus its capture; the daemon's count of
late outputs equals the outputs we see later than DEADLINE_MS; round robin
serves every source alike. The one speed check is a generous bound on the
helper frame to FUSED p95 (the real target lives in tools/bench/e2e.sh)."""
import io
import json
import math
import os
import re
import select
import sys
import time

EGO, HELPERS = 1, (4, 5, 6)
SOURCES = (EGO,) + HELPERS
RATE_HZ = 10.0
W, H = 640, 480


def camera(cls, x, y, yaw):
    c = cls()
    c.width, c.height = W, H
    c.fx = c.fy = (W / 2) / math.tan(math.radians(30))
    c.cx, c.cy = W / 2, H / 2
    c.position = [x, y, 1.5]
    cy, sy = math.cos(yaw), math.sin(yaw)
    # columns: camera x (right), y (down), z (forward) in the world
    right, down, fwd = (sy, -cy, 0.0), (0.0, 0.0, -1.0), (cy, sy, 0.0)
    c.rotation = [right[0], down[0], fwd[0], right[1], down[1], fwd[1], right[2], down[2], fwd[2]]
    return c


def pct(v, q):
    if not v:
        return None
    v = sorted(v)
    return v[min(len(v) - 1, max(0, int(round(q / 100.0 * (len(v) - 1)))))]


def run(testdata, seconds, out_path):
    import lcm
    from PIL import Image
    sys.path.insert(0, os.path.join(os.environ["CPOBU_BUILD_DIR"], "lcmtypes", "python"))
    from cp import camera_frame_t, camera_model_t, detections_t, fused_objects_t, helper_frame_t

    buf = io.BytesIO()
    Image.open(os.path.join(testdata, "bus.jpg")).convert("RGB").resize((W, H)).save(buf, "JPEG", quality=85)
    jpeg = buf.getvalue()
    cams = {EGO: camera(camera_model_t, 0, 0, 0.0), 4: camera(camera_model_t, 0, 0.3, 0.0),
            5: camera(camera_model_t, 1.0, -0.4, 0.0), 6: camera(camera_model_t, -1.0, 0.5, 0.0)}
    sent = {s: {} for s in SOURCES}          # source -> frame -> capture_utime
    dets = {s: 0 for s in SOURCES}
    fused = []                               # (receive wall us, message)

    def on_det(channel, data):
        m = detections_t.decode(data)
        if m.source_id in dets:
            dets[m.source_id] += 1

    def on_fused(channel, data):
        m = fused_objects_t.decode(data)
        m.input_stale = list(m.input_stale)   # lcm-gen's Python decodes boolean arrays as a map
        fused.append((int(time.time() * 1e6), m))

    lc = lcm.LCM(os.environ.get("CP_TIMING_LCM_URL", ""))
    lc.subscribe("DETECTIONS_%d" % EGO, on_det)
    lc.subscribe("FUSED_%d" % EGO, on_fused)
    period = 1.0 / RATE_HZ
    t0 = time.monotonic() + 0.2
    # Each source on its own phase within the period, as the live system
    # puts the helpers' cameras on distinct phases.
    nxt = {s: t0 + k * period / len(SOURCES) for k, s in enumerate(SOURCES)}
    frame = {s: 1 for s in SOURCES}
    end = t0 + seconds
    late_pub = 0
    while True:
        now = time.monotonic()
        if now >= end + 2.0:
            break
        for s in SOURCES:
            if now < end and now >= nxt[s]:
                if now - nxt[s] > period:
                    late_pub += 1                # the publisher itself fell behind: counted
                cap = int(time.time() * 1e6)
                fid = frame[s]
                if s == EGO:
                    m = camera_frame_t()
                    m.vehicle_id, m.frame_id, m.capture_utime, m.camera = EGO, fid, cap, cams[s]
                    m.jpeg, m.jpeg_size = jpeg, len(jpeg)
                    lc.publish("CAM_%d" % EGO, m.encode())
                else:
                    m = helper_frame_t()
                    m.ego_id, m.helper_id, m.frame_id, m.capture_utime, m.camera = EGO, s, fid, cap, cams[s]
                    m.missing, m.stripe_y, m.stripe_h = [0] * 256, [0] * 256, [0] * 256
                    m.frag_count, m.jpeg, m.jpeg_size = 1, jpeg, len(jpeg)
                    lc.publish("HELPER_FRAME_%d" % EGO, m.encode())
                sent[s][fid] = cap
                frame[s] += 1
                nxt[s] += period
        wake = min([nxt[s] for s in SOURCES] + [end + 2.0]) if now < end else end + 2.0
        r, _, _ = select.select([lc.fileno()], [], [], max(0.0, min(0.02, wake - time.monotonic())))
        if r:
            lc.handle()
    out = {"seconds": seconds, "late_publishes": late_pub,
           "sent": {str(s): {str(f): c for f, c in v.items()} for s, v in sent.items()},
           "dets": {str(s): n for s, n in dets.items()},
           "fused": [{"rx": rx, "output_utime": m.output_utime, "trigger_source_id": m.trigger_source_id,
                      "trigger_frame_id": m.trigger_frame_id, "n_frames": m.n_frames,
                      "oldest_capture_utime": m.oldest_capture_utime,
                      "inputs": [[m.input_ids[k], m.input_capture_utime[k], bool(m.input_stale[k])]
                                 for k in range(m.n_inputs)],
                      "objects": [[m.objects[i].capture_utime, m.objects[i].age_ms,
                                   list(m.objects[i].source_ids[:m.objects[i].n_sources])] for i in range(m.n)]}
                     for rx, m in fused]}
    json.dump(out, open(out_path, "w"))
    print("timing_publish: %d frames sent, %d detections, %d FUSED heard" % (
        sum(len(v) for v in sent.values()), sum(dets.values()), len(fused)))


def check(out_path, log_path, max_age_ms, deadline_ms, bound_ms):
    r = json.load(open(out_path))
    log = open(log_path).read()
    passed = failed = 0

    def ck(ok, what):
        nonlocal passed, failed
        print(("PASS " if ok else "FAIL ") + what)
        passed += bool(ok)
        failed += not ok

    fin = re.search(r"final: cam (\d+) helper (\d+) gt \d+ \| detected (\d+) \(band (\d+), whole (\d+)\) "
                    r"dropped (\d+) bad_msg (\d+) .*? outputs (\d+) \(no ego camera (\d+), stale inputs (\d+), "
                    r"late (\d+) > (\d+) ms, max age ([0-9.]+) ms\) published (\d+)", log)
    per = re.search(r"final: per source detected/dropped:((?: \d+:\d+/\d+)+)", log)
    ck(fin is not None and per is not None, "cp-detect logged its final counters")
    if not fin or not per:
        print("%d passed, %d failed" % (passed, failed))
        return 1
    cam, helper, detected, band, whole, dropped, bad, outputs, no_ego, stale_in, late, dl, max_age, published = (
        float(x) if "." in x else int(x) for x in fin.groups())
    src = {int(a): (int(b), int(c)) for a, b, c in re.findall(r" (\d+):(\d+)/(\d+)", per.group(1))}
    sent = {int(s): {int(f): c for f, c in v.items()} for s, v in r["sent"].items()}
    n_sent = {s: len(v) for s, v in sent.items()}
    fused = r["fused"]

    # Frames: what the daemon received is detected, dropped or pending (at
    # most one per source). UDP on lo can still lose a datagram when a
    # starved process does not read in time: a loss is counted and shown,
    # and the checks below allow exactly that many.
    lost_in = sum(n_sent.values()) - cam - helper
    ck(0 <= lost_in <= 0.10 * sum(n_sent.values()) and cam <= n_sent[EGO] and bad == 0,
       "cp-detect received %d of %d frames (%d lost on the bus), bad %d" % (
           cam + helper, sum(n_sent.values()), lost_in, bad))
    unaccounted = 0
    for s in SOURCES:
        d, dr = src.get(s, (0, 0))
        unaccounted += n_sent[s] - d - dr
        ck(d >= r["dets"][str(s)] >= d - 0.10 * n_sent[s] - 1,
           "source %d: %d sent, %d detected, %d dropped; %d DETECTIONS heard" % (
               s, n_sent[s], d, dr, r["dets"][str(s)]))
    ck(lost_in <= unaccounted <= lost_in + len(SOURCES),
       "every frame received is detected, dropped or pending: %d sent - detected - dropped = %d lost + %d pending" % (
           unaccounted, lost_in, unaccounted - lost_in))
    ck(detected == sum(v[0] for v in src.values()) and dropped == sum(v[1] for v in src.values())
       and band + whole == detected, "totals: detected %d (band %d + whole %d), dropped %d" % (
           detected, band, whole, dropped))
    # Outputs: one per detected frame once the ego's camera is known.
    lost_out = outputs - len(fused)
    ck(outputs + no_ego == detected and published >= outputs and 0 <= lost_out <= 0.10 * outputs + 1,
       "FUSED per detected frame: %d outputs + %d before the ego's camera = %d detected; %d heard (%d lost)" % (
           outputs, no_ego, detected, len(fused), lost_out))
    bad_trigger = bad_stale = bad_age = bad_src = 0
    n_stale = n_late = 0
    lat_helper, lat_all = [], []
    for f in fused:
        cap = sent.get(f["trigger_source_id"], {}).get(f["trigger_frame_id"])
        inputs = {i: (c, st) for i, c, st in f["inputs"]}
        if cap is None or inputs.get(f["trigger_source_id"], (None,))[0] != cap:
            bad_trigger += 1
            continue
        for i, (c, st) in inputs.items():
            n_stale += st
            bad_stale += st != (f["output_utime"] - c > max_age_ms * 1000)
        fresh = {i for i, (c, st) in inputs.items() if not st}
        for ocap, age, ids in f["objects"]:
            bad_age += abs(age - (f["output_utime"] - ocap) / 1000.0) > 0.01
            bad_src += not set(ids) <= fresh
        n_late += f["output_utime"] - cap > deadline_ms * 1000
        lat_all.append((f["rx"] - cap) / 1000.0)
        if f["trigger_source_id"] in HELPERS:
            lat_helper.append((f["rx"] - cap) / 1000.0)
    ck(bad_trigger == 0, "every FUSED names a frame we sent and its capture time (%d wrong)" % bad_trigger)
    ck(bad_stale == 0 and n_stale <= stale_in <= n_stale + lost_out * len(SOURCES),
       "stale flags agree with the age at the output time (max %d ms): %d wrong, %d flagged, daemon %d" % (
           max_age_ms, bad_stale, n_stale, stale_in))
    ck(bad_age == 0 and bad_src == 0, "object ages are output time - capture (%d wrong); objects only from fresh "
       "sources (%d wrong)" % (bad_age, bad_src))
    ck(dl == deadline_ms and n_late <= late <= n_late + lost_out,
       "late outputs (> %d ms after capture): daemon %d, counted here %d, max age %.1f ms" % (
           deadline_ms, late, n_late, max_age))
    counts = [src.get(s, (0, 0))[0] for s in SOURCES]
    mean = sum(counts) / len(counts)
    ck(min(counts) >= 0.5 * mean and min(counts) >= 2, "round robin: detected per source %s" % counts)
    p50, p95, p99 = pct(lat_helper, 50), pct(lat_helper, 95), pct(lat_helper, 99)
    ck(p95 is not None and p95 <= bound_ms,
       "helper frame to FUSED p95 %s ms <= %d ms (generous CI bound; p50 %s, p99 %s, n %d)" % (
           "%.1f" % p95 if p95 is not None else "-", bound_ms, "%.1f" % p50 if p50 is not None else "-",
           "%.1f" % p99 if p99 is not None else "-", len(lat_helper)))
    print("MEASURE detect_timing helper_to_fused_ms p50=%s p95=%s p99=%s n=%d detected=%d dropped=%d late=%d "
          "stale=%d publisher_late=%d" % (p50, p95, p99, len(lat_helper), detected, dropped, late, stale_in,
                                          r["late_publishes"]))
    print("%d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "run":
        run(sys.argv[2], float(sys.argv[3]), sys.argv[4])
        sys.exit(0)
    if len(sys.argv) == 7 and sys.argv[1] == "check":
        sys.exit(check(sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5]), int(sys.argv[6])))
    print(__doc__)
    sys.exit(2)
