"""Checks an MCAP export (tools/lcm2mcap) against its LCM log with the
independent `mcap` reader and a protobuf decoder built from the file's own
schemas: every converted LCM message is on its topic (counts per topic equal
the log's), log times are the log's and in order, every image decodes to the
camera's size, every ground-truth box is there, and the JSON plots carry the
log's sequence numbers. Prints one line per check; exit 1 on the first failure.

usage: check_mcap.py RUN.lcmlog RUN.mcap"""
import io
import json
import os
import sys
from collections import Counter, defaultdict

sys.path.insert(0, os.path.join(os.environ["CPOBU_BUILD_DIR"], "lcmtypes", "python"))
import cp  # noqa: E402
import lcm  # noqa: E402

SCHEMA_OF = {"image": "foxglove.CompressedImage", "lost": "foxglove.ImageAnnotations",
             "ground_truth": "foxglove.ImageAnnotations", "detections": "foxglove.ImageAnnotations",
             "/scene/vehicles": "foxglove.SceneUpdate", "/scene/fused": "foxglove.SceneUpdate",
             "/ego/cycle": "cpobu.EgoCycle", "/links": "cpobu.LinkStats", "/ego/eval": "cpobu.EvalMetrics"}


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def expected_from_log(path):
    """The topics the export must have, from the LCM log and the topic table
    in tools/foxglove_bridge/lcm_foxglove.py (written out again here)."""
    by_fp = {c._get_packed_fingerprint(): c for c in (getattr(cp, n) for n in dir(cp))
             if hasattr(c, "_get_packed_fingerprint")}
    counts, times = Counter(), defaultdict(list)
    dims, gt_boxes, seqs = {}, Counter(), defaultdict(list)
    for ev in lcm.EventLog(path, "r"):
        cls = by_fp.get(bytes(ev.data[:8]))
        try:
            m = cls.decode(bytes(ev.data)) if cls else None
        except Exception:
            m = None
        if m is None:
            continue
        n = cls.__name__
        topics = []
        if n == "camera_frame_t":
            topics = [f"/camera/{m.vehicle_id}/image"]
            dims[topics[0]] = (m.camera.width, m.camera.height)
        elif n == "ground_truth_t":
            topics = [f"/camera/{m.vehicle_id}/ground_truth"]
            gt_boxes[topics[0]] += sum(1 for p in m.pedestrians[: m.n] if p.in_view and p.box[2] > 0
                                       and p.box[3] > 0 and p.visible_fraction > 0)
        elif n == "helper_frame_t":
            topics = [f"/ego/helper/{m.helper_id}/image", f"/ego/helper/{m.helper_id}/lost"]
            dims[topics[0]] = (m.camera.width, m.camera.height)
        elif n == "detections_t":
            topics = [f"/camera/{m.source_id}/detections" if m.source_id == m.ego_id
                      else f"/ego/helper/{m.source_id}/detections"]
        elif n == "vehicle_state_t":
            topics = ["/scene/vehicles"]
        elif n == "fused_objects_t":
            topics = ["/scene/fused"]
        elif n == "ego_cycle_t":
            topics = ["/ego/cycle"]
            seqs["/ego/cycle"].append((ev.timestamp, m.seq))
        elif n == "link_stats_t":
            topics = ["/links"]
            seqs["/links"].append((ev.timestamp, m.seq))
        elif n == "eval_metrics_t":
            topics = ["/ego/eval"]
        for t in topics:
            counts[t] += 1
            times[t].append(ev.timestamp * 1000)
    # the export is in time order (stable): so are the sequence numbers expected
    seqs = {t: [q for _, q in sorted(v, key=lambda x: x[0])] for t, v in seqs.items()}
    return counts, times, dims, gt_boxes, seqs


class Protobuf:
    """Message classes from an MCAP schema record (a FileDescriptorSet)."""

    def __init__(self):
        from google.protobuf import descriptor_pb2, descriptor_pool
        self.pool, self.fds, self.classes = descriptor_pool.DescriptorPool(), descriptor_pb2, {}

    def decode(self, schema, data):
        from google.protobuf import message_factory
        if schema.name not in self.classes:
            fds = self.fds.FileDescriptorSet.FromString(schema.data)
            for f in fds.file:
                try:
                    self.pool.Add(f)
                except TypeError:  # already added by an earlier schema
                    pass
            self.classes[schema.name] = message_factory.GetMessageClass(self.pool.FindMessageTypeByName(schema.name))
        return self.classes[schema.name].FromString(data)


def main():
    from mcap.reader import make_reader
    from PIL import Image

    log_path, mcap_path = sys.argv[1], sys.argv[2]
    want, want_times, dims, gt_boxes, seqs = expected_from_log(log_path)
    if not want:
        fail(f"{log_path} has no message the export converts")
    got, got_times = Counter(), defaultdict(list)
    pb = Protobuf()
    last_t, images, boxes, json_seqs = -1, 0, Counter(), defaultdict(list)
    with open(mcap_path, "rb") as f:
        reader = make_reader(f)
        stats = reader.get_summary().statistics
        for schema, channel, msg in reader.iter_messages(log_time_order=False):
            t = channel.topic
            got[t] += 1
            got_times[t].append(msg.log_time)
            if msg.log_time < last_t:
                fail(f"time order: {t} at {msg.log_time} after {last_t}")
            last_t = msg.log_time
            kind = t.rsplit("/", 1)[-1] if t.startswith(("/camera/", "/ego/helper/")) else t
            if schema is None or schema.name != SCHEMA_OF.get(kind):
                fail(f"{t}: schema {schema.name if schema else None}, want {SCHEMA_OF.get(kind)}")
            if schema.encoding == "protobuf":
                m = pb.decode(schema, msg.data)
                if kind == "image":
                    if m.format != "jpeg":
                        fail(f"{t}: format {m.format!r}")
                    try:
                        im = Image.open(io.BytesIO(m.data))
                        im.load()
                    except Exception as e:
                        fail(f"{t}: image at {msg.log_time} does not decode: {e}")
                    if im.size != dims[t]:
                        fail(f"{t}: image {im.size}, camera {dims[t]}")
                    images += 1
                elif kind == "ground_truth":
                    boxes[t] += len(m.points)
            else:
                body = json.loads(msg.data)
                if t in seqs:
                    json_seqs[t].append(body["seq"])
    if got != want:
        diff = {t: (want.get(t, 0), got.get(t, 0)) for t in set(want) | set(got) if want.get(t) != got.get(t)}
        fail(f"messages per topic differ from the log (log, mcap): {diff}")
    print(f"counts: {len(want)} topics, {sum(want.values())} messages, equal to the log's")
    for t in want:
        if sorted(got_times[t]) != sorted(want_times[t]):
            fail(f"{t}: log times differ from the LCM log's receive times")
    print("log times: the LCM log's receive times, in order")
    if stats is None or stats.message_count != sum(want.values()):
        fail(f"statistics record: {stats.message_count if stats else None} messages")
    if images != sum(c for t, c in want.items() if t.endswith("/image")):
        fail(f"{images} images decoded")
    print(f"images: {images} decode as JPEG at the camera's size")
    if boxes != +gt_boxes:
        fail(f"ground-truth boxes per topic {dict(boxes)}, log {dict(gt_boxes)}")
    print(f"ground truth: {sum(boxes.values())} boxes, as in the log")
    if dict(json_seqs) != seqs:
        fail("JSON sequence numbers differ from the log's")
    print(f"plots: /ego/cycle {len(seqs['/ego/cycle'])} and /links {len(seqs['/links'])} messages with the log's seq")
    return 0


if __name__ == "__main__":
    sys.exit(main())
