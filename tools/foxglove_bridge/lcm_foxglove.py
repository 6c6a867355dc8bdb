"""cpobu LCM messages as Foxglove messages: one mapping shared by the live
bridge (tools/foxglove.sh) and the MCAP export (tools/lcm2mcap), so both
publish the same topics with the same schemas.

Topics (ids are vehicle ids; the ego's own camera is /camera/<ego>):
  /camera/<v>/image          foxglove.CompressedImage  CAM_<v>
  /camera/<v>/ground_truth   foxglove.ImageAnnotations GT_<v> (visible pedestrians, green)
  /camera/<ego>/detections   foxglove.ImageAnnotations DETECTIONS_<ego>, the ego's own frames (orange)
  /ego/helper/<h>/image      foxglove.CompressedImage  HELPER_FRAME_<ego>: the frame as it arrived, grey holes
  /ego/helper/<h>/lost       foxglove.ImageAnnotations HELPER_FRAME_<ego>: lost stripes outlined red
  /ego/helper/<h>/detections foxglove.ImageAnnotations DETECTIONS_<ego> on that helper's frames
  /scene/vehicles            foxglove.SceneUpdate      VEH_STATE_<v> (a box per vehicle, world frame)
  /scene/fused               foxglove.SceneUpdate      FUSED_<ego> (a cylinder per fused pedestrian)
  /ego/cycle                 cpobu.EgoCycle (JSON)     EGO_CYCLE_<ego>: candidates, estimates, choice, deadline
  /links                     cpobu.LinkStats (JSON)    LINK_STATS: per-link delivery and loss causes
  /ego/eval                  cpobu.EvalMetrics (JSON)  EVAL_<ego>: detection quality so far

Image annotations carry the frame's capture time, as the images do, so
Foxglove's Image panel draws them on the frame they belong to. Ground truth
has no capture time of its own: it is looked up by (vehicle, frame) from the
camera, helper-frame and detection messages (`CaptureTimes`).

Bulk traffic that has no picture (OTA_TX / OTA_RX_<id>, BRIDGE_STATUS) is not
converted; it is counted per channel in `skipped`.
"""
import json
import os
import sys
from collections import Counter, OrderedDict

import foxglove
from foxglove.channels import CompressedImageChannel, ImageAnnotationsChannel, SceneUpdateChannel
from foxglove.messages import (
    Color, CompressedImage, CubePrimitive, CylinderPrimitive, Duration, ImageAnnotations, Point2,
    PointsAnnotation, PointsAnnotationType, Pose, Quaternion, SceneEntity, SceneUpdate, TextAnnotation,
    TextPrimitive, Timestamp, Vector3)

WORLD_FRAME = "world"
GT_COLOR = Color(r=0.1, g=0.9, b=0.2, a=1.0)
DET_COLOR = Color(r=1.0, g=0.55, b=0.0, a=1.0)
LOST_COLOR = Color(r=0.9, g=0.1, b=0.1, a=1.0)
LOST_FILL = Color(r=0.9, g=0.1, b=0.1, a=0.25)
FUSED_COLOR = Color(r=1.0, g=0.55, b=0.0, a=0.9)
PERSON_CLASS = 0
MIN_VISIBLE = 0.0          # ground truth drawn when any part is visible
CAPTURE_CACHE = 4096       # (vehicle, frame) capture times kept for ground truth
VEHICLE_LIFETIME_NS = 1_000_000_000
FUSED_LIFETIME_NS = 1_500_000_000


def load_types():
    """The generated cp types, keyed by LCM fingerprint (tools/run_log.py)."""
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    from run_log import _types
    return _types()


def _stamp(utime_us):
    utime_us = max(0, int(utime_us))
    return Timestamp(utime_us // 1_000_000, (utime_us % 1_000_000) * 1000)


def _json_schema(name, props):
    body = {"type": "object", "title": name, "properties": props}
    return foxglove.Schema(name=name, encoding="jsonschema", data=json.dumps(body).encode())


NUM, INT, BOOL = {"type": "number"}, {"type": "integer"}, {"type": "boolean"}
EGO_CYCLE_SCHEMA = _json_schema("cpobu.EgoCycle", {
    "seq": INT, "ego_id": INT, "request_id": INT, "needed_help": BOOL,
    "deadline_us": INT, "total_us": INT, "margin_us": INT, "collect_us": INT, "estimate_us": INT,
    "solve_us": INT, "grant_us": INT, "missed": BOOL, "misses": INT, "slips": INT, "deadline_hit": BOOL,
    "evaluations": INT, "F1": NUM, "F2": NUM, "n_candidates": INT, "n_selected": INT,
    "selected_ids": {"type": "array", "items": INT},
    "candidates": {"type": "array", "items": {"type": "object", "properties": {
        "id": INT, "per_est": NUM, "selected": BOOL, "slots": INT}}}})
LINK_STATS_SCHEMA = _json_schema("cpobu.LinkStats", {
    "seq": INT, "period_s": NUM, "cbr": NUM, "n_background": INT, "rx_malformed": INT,
    "rx_unknown_sender": INT, "late_p50_us": NUM, "late_p99_us": NUM, "late_max_us": NUM,
    "links": {"type": "array", "items": {"type": "object", "properties": {
        "tx_id": INT, "rx_id": INT, "distance_m": NUM, "sent": INT, "delivered": INT, "pdr": NUM,
        "lost_hd": INT, "lost_sen": INT, "lost_pro": INT, "lost_col": INT}}}})
EVAL_SCHEMA = _json_schema("cpobu.EvalMetrics", {
    "source": {"type": "string"}, "source_id": INT, "n_frames": INT, "n_gt": INT, "n_det": INT, "tp": INT,
    "precision": NUM, "recall": NUM, "f1": NUM, "mean_iou": NUM})


class CaptureTimes:
    """Capture time per (vehicle, frame), bounded: the oldest entries go."""

    def __init__(self, cap=CAPTURE_CACHE):
        self.cap, self.d = cap, OrderedDict()

    def put(self, vehicle, frame, capture_utime):
        if capture_utime > 0:
            self.d[(int(vehicle), int(frame))] = int(capture_utime)
            if len(self.d) > self.cap:
                self.d.popitem(last=False)

    def get(self, vehicle, frame):
        return self.d.get((int(vehicle), int(frame)))


def _box(x, y, w, h, color, thickness=2.0, fill=None):
    pts = [Point2(x=x, y=y), Point2(x=x + w, y=y), Point2(x=x + w, y=y + h), Point2(x=x, y=y + h)]
    kw = {"fill_color": fill} if fill is not None else {}
    return PointsAnnotation(type=PointsAnnotationType.LineLoop, points=pts, outline_color=color,
                            thickness=thickness, **kw)


def _label(ts, x, y, text, color):
    return TextAnnotation(timestamp=ts, position=Point2(x=x, y=max(0.0, y - 4)), text=text, font_size=14,
                          text_color=color, background_color=Color(r=0, g=0, b=0, a=0.6))


def _yaw(heading):
    import math
    return Quaternion(x=0.0, y=0.0, z=math.sin(heading / 2), w=math.cos(heading / 2))


class Converter:
    """Decodes LCM messages by fingerprint and logs their Foxglove form on
    channels of `context` (created on first use). Malformed or unknown
    messages are counted, never fatal."""

    def __init__(self, context, by_fp=None, captures=None):
        self.ctx = context
        self.by_fp = by_fp if by_fp is not None else load_types()
        self.captures = captures if captures is not None else CaptureTimes()
        self.channels = {}
        self.logged = Counter()      # Foxglove topic -> messages logged
        self.skipped = Counter()     # LCM channel -> messages not converted
        self.undecodable = Counter()  # LCM channel -> messages that did not decode
        self.converted = Counter()   # LCM channel -> messages converted
        self._handlers = {
            "camera_frame_t": self._camera, "ground_truth_t": self._truth, "helper_frame_t": self._helper_frame,
            "detections_t": self._detections, "fused_objects_t": self._fused, "vehicle_state_t": self._vehicle,
            "ego_cycle_t": self._cycle, "link_stats_t": self._links, "eval_metrics_t": self._eval}

    def decode(self, data):
        cls = self.by_fp.get(bytes(data[:8]))
        if cls is None:
            return None, None
        try:
            return cls.__name__, cls.decode(bytes(data))
        except Exception:  # malformed payload: count it, keep going
            return cls.__name__, None

    def handles(self, type_name):
        return type_name in self._handlers

    def on_lcm(self, lcm_channel, data, log_time_ns):
        """One LCM message; returns the number of Foxglove messages logged."""
        name, msg = self.decode(data)
        if msg is None:
            self.undecodable[lcm_channel] += 1
            return 0
        h = self._handlers.get(name)
        if h is None:
            self.skipped[lcm_channel] += 1
            return 0
        self.converted[lcm_channel] += 1
        n = 0
        for topic, kind, payload in h(msg):
            self._channel(topic, kind).log(payload, log_time=int(log_time_ns))
            self.logged[topic] += 1
            n += 1
        return n

    def remember(self, data):
        """First pass of an offline conversion: note capture times only."""
        name, msg = self.decode(data)
        if name == "camera_frame_t" and msg is not None:
            self.captures.put(msg.vehicle_id, msg.frame_id, msg.capture_utime)
        elif name == "helper_frame_t" and msg is not None:
            self.captures.put(msg.helper_id, msg.frame_id, msg.capture_utime)
        elif name == "detections_t" and msg is not None:
            self.captures.put(msg.source_id, msg.frame_id, msg.capture_utime)

    def _channel(self, topic, kind):
        ch = self.channels.get(topic)
        if ch is None:
            if kind == "image":
                ch = CompressedImageChannel(topic, context=self.ctx)
            elif kind == "annotations":
                ch = ImageAnnotationsChannel(topic, context=self.ctx)
            elif kind == "scene":
                ch = SceneUpdateChannel(topic, context=self.ctx)
            else:
                ch = foxglove.Channel(topic, schema=kind, message_encoding="json", context=self.ctx)
            self.channels[topic] = ch
        return ch

    # --- per type: yield (topic, kind, message)
    def _camera(self, m):
        self.captures.put(m.vehicle_id, m.frame_id, m.capture_utime)
        yield (f"/camera/{m.vehicle_id}/image", "image",
               CompressedImage(timestamp=_stamp(m.capture_utime), frame_id=f"camera_{m.vehicle_id}",
                               data=bytes(m.jpeg[: max(0, m.jpeg_size)]), format="jpeg"))

    def _truth(self, m):
        ts = _stamp(self.captures.get(m.vehicle_id, m.frame_id) or m.utime)
        points, texts = [], []
        for p in m.pedestrians[: max(0, min(m.n, len(m.pedestrians)))]:
            if not p.in_view or p.box[2] <= 0 or p.box[3] <= 0 or p.visible_fraction <= MIN_VISIBLE:
                continue
            x, y, w, h = (float(v) for v in p.box)
            points.append(_box(x, y, w, h, GT_COLOR))
            texts.append(_label(ts, x, y + h + 18, f"gt {p.ped_id} {p.distance_m:.0f} m", GT_COLOR))
        yield (f"/camera/{m.vehicle_id}/ground_truth", "annotations",
               ImageAnnotations(timestamp=ts, points=points, texts=texts))

    def _helper_frame(self, m):
        self.captures.put(m.helper_id, m.frame_id, m.capture_utime)
        ts = _stamp(m.capture_utime)
        yield (f"/ego/helper/{m.helper_id}/image", "image",
               CompressedImage(timestamp=ts, frame_id=f"camera_{m.helper_id}",
                               data=bytes(m.jpeg[: max(0, m.jpeg_size)]), format="jpeg"))
        width = float(m.camera.width)
        points = []
        n = max(0, min(m.frag_count, len(m.missing)))
        for k in range(n):
            if m.missing[k]:
                points.append(_box(1.0, float(m.stripe_y[k]), width - 2.0, float(m.stripe_h[k]), LOST_COLOR,
                                   thickness=2.0, fill=LOST_FILL))
        texts = [_label(ts, 6, 22, f"helper {m.helper_id} frame {m.frame_id}: {m.n_missing}/{m.frag_count} "
                        f"stripes lost ({100 * m.missing_fraction:.0f} % of rows)", LOST_COLOR)]
        yield f"/ego/helper/{m.helper_id}/lost", "annotations", ImageAnnotations(timestamp=ts, points=points,
                                                                                 texts=texts)

    def _detections(self, m):
        self.captures.put(m.source_id, m.frame_id, m.capture_utime)
        ts = _stamp(m.capture_utime)
        points, texts = [], []
        for d in m.dets[: max(0, min(m.n, len(m.dets)))]:
            if d.class_id != PERSON_CLASS:
                continue
            points.append(_box(d.x, d.y, d.w, d.h, DET_COLOR))
            texts.append(_label(ts, d.x, d.y, f"person {d.score:.2f}", DET_COLOR))
        topic = (f"/camera/{m.source_id}/detections" if m.source_id == m.ego_id
                 else f"/ego/helper/{m.source_id}/detections")
        yield topic, "annotations", ImageAnnotations(timestamp=ts, points=points, texts=texts)

    def _vehicle(self, m):
        ts = _stamp(m.utime)
        role = {0: "helper", 1: "ego", 2: "background"}.get(m.role, "?")
        color = {"ego": Color(r=0.85, g=0.1, b=0.1, a=1), "helper": Color(r=0.2, g=0.5, b=0.95, a=1)}.get(
            role, Color(r=0.6, g=0.6, b=0.6, a=1))
        pose = Pose(position=Vector3(x=m.x, y=m.y, z=0.75), orientation=_yaw(m.heading_rad))
        ent = SceneEntity(timestamp=ts, frame_id=WORLD_FRAME, id=f"vehicle_{m.vehicle_id}",
                          lifetime=Duration(0, VEHICLE_LIFETIME_NS),
                          cubes=[CubePrimitive(pose=pose, size=Vector3(x=max(m.length_m, 0.5), y=max(m.width_m, 0.5),
                                                                       z=1.5), color=color)],
                          texts=[TextPrimitive(pose=Pose(position=Vector3(x=m.x, y=m.y, z=2.2),
                                                         orientation=Quaternion(w=1.0)),
                                               billboard=True, font_size=14, scale_invariant=True,
                                               color=Color(r=1, g=1, b=1, a=1), text=f"{role} {m.vehicle_id}")])
        yield "/scene/vehicles", "scene", SceneUpdate(entities=[ent])

    def _fused(self, m):
        ts = _stamp(m.utime)
        cyl = []
        for o in m.objects[: max(0, min(m.n, len(m.objects)))]:
            cyl.append(CylinderPrimitive(pose=Pose(position=Vector3(x=o.world_x, y=o.world_y, z=0.9),
                                                   orientation=Quaternion(w=1.0)),
                                         size=Vector3(x=0.6, y=0.6, z=1.8), bottom_scale=1.0, top_scale=1.0,
                                         color=FUSED_COLOR))
        ent = SceneEntity(timestamp=ts, frame_id=WORLD_FRAME, id=f"fused_{m.ego_id}",
                          lifetime=Duration(0, FUSED_LIFETIME_NS), cylinders=cyl)
        yield "/scene/fused", "scene", SceneUpdate(entities=[ent])

    def _cycle(self, m):
        nc = max(0, min(m.n_candidates, len(m.candidate_ids)))
        ns = max(0, min(m.n_selected, len(m.selected_ids)))
        sel = {int(h): int(s) for h, s in zip(m.selected_ids[:ns], m.slots[:ns])}
        cands = [{"id": int(i), "per_est": float(p), "selected": int(i) in sel, "slots": sel.get(int(i), 0)}
                 for i, p in zip(m.candidate_ids[:nc], m.per_est[:nc])]
        body = {"seq": m.seq, "ego_id": m.ego_id, "request_id": m.request_id, "needed_help": bool(m.needed_help),
                "deadline_us": m.deadline_us, "total_us": m.total_us, "margin_us": m.deadline_us - m.total_us,
                "collect_us": m.collect_us, "estimate_us": m.estimate_us, "solve_us": m.solve_us,
                "grant_us": m.grant_us, "missed": bool(m.missed), "misses": m.misses, "slips": m.slips,
                "deadline_hit": bool(m.deadline_hit), "evaluations": m.evaluations, "F1": m.F1, "F2": m.F2,
                "n_candidates": nc, "n_selected": ns, "selected_ids": list(sel), "candidates": cands}
        yield "/ego/cycle", EGO_CYCLE_SCHEMA, _json(body)

    def _links(self, m):
        links = []
        for l in m.links[: max(0, min(m.n_links, len(m.links)))]:
            links.append({"tx_id": l.tx_id, "rx_id": l.rx_id, "distance_m": l.distance_m, "sent": l.sent,
                          "delivered": l.delivered, "pdr": (l.delivered / l.sent) if l.sent > 0 else None,
                          "lost_hd": l.lost_hd, "lost_sen": l.lost_sen, "lost_pro": l.lost_pro,
                          "lost_col": l.lost_col})
        body = {"seq": m.seq, "period_s": m.period_s, "cbr": m.cbr, "n_background": m.n_background,
                "rx_malformed": m.rx_malformed, "rx_unknown_sender": m.rx_unknown_sender,
                "late_p50_us": m.late_p50_us, "late_p99_us": m.late_p99_us, "late_max_us": m.late_max_us,
                "links": links}
        yield "/links", LINK_STATS_SCHEMA, _json(body)

    def _eval(self, m):
        src = {-1: "fused", -2: "oracle_all"}.get(m.source_id, str(m.source_id))
        body = {"source": src, "source_id": m.source_id, "n_frames": m.n_frames, "n_gt": m.n_gt, "n_det": m.n_det,
                "tp": m.tp, "precision": m.precision, "recall": m.recall, "f1": m.f1, "mean_iou": m.mean_iou}
        yield "/ego/eval", EVAL_SCHEMA, _json(body)


def _json(body):
    """JSON text, with NaN/inf (never valid JSON) as null."""
    import math

    def clean(v):
        if isinstance(v, float) and not math.isfinite(v):
            return None
        if isinstance(v, dict):
            return {k: clean(x) for k, x in v.items()}
        if isinstance(v, list):
            return [clean(x) for x in v]
        return v
    return json.dumps(clean(body), allow_nan=False).encode()
