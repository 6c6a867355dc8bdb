/* cp-detect engine (behaviour in detect_node.h): the frame slots, the
 * sources and the detection schedule; evaluation is detect_eval.h, the
 * ground truth gt_store.h, the outgoing messages detect_msgs.h. */
#include "detect_node.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <opencv2/imgcodecs.hpp>

#include "cp_err.h"
#include "cp_lcm.h"
#include "cp_log.h"
#include "cp_time.h"
#include "camera_lcm.h"
#include "cp_channels.h"
#include "cp_decode_safe.h"
#include "cp_ground_truth_t.h"
#include "cp_object_list.h"
#include "detect_eval.h"
#include "band_place.h"
#include "detect_msgs.h"
#include "detect_lists.h"
#include "jpeg_header.h"
#include "model_resolve.h"

namespace cpd {

struct DetectNode::Slot {
    bool full = false;
    bool helper = false;
    int vehicle_id = 0;
    std::vector<std::uint8_t> jpeg;   /* CP_MAX_JPEG_BYTES, sized at init */
    int jpeg_size = 0;
    std::int64_t frame_id = 0, capture_utime = 0;
    float missing = 0;
    cp_camera_model_t cam{};
    cp_mono_ns_t arrived = 0;
};

struct DetectNode::Source {
    bool used = false;
    bool helper = false;
    bool list = false;      /* its newest detections are a received object list: points given, no camera */
    int vehicle_id = 0;
    bool have_dets = false;
    bool cam_ok = false;
    Camera cam;
    Detections dets;
    std::int64_t frame_id = 0, capture_utime = 0;
    long long served = 0;   /* serve_count_ when last detected (round robin) */
    bool eval_pending = false;   /* detected, its ground truth not yet seen */
    Counts counts;
    cp_mono_ns_t last_ns = 0;    /* its newest frame's arrival */
    GroundTracks tracks;         /* its pedestrians on the ground, for compensation */
    std::array<Eigen::Vector2d, kMaxDetections> vel{};   /* per detection in dets */
    std::array<TrackOut, kMaxDetections> trk{};          /* per detection: its ground track */
    std::array<Eigen::Vector2d, kMaxDetections> ground{};   /* list: per detection, its world point */
    std::array<double, kMaxDetections> sigma{};             /* list: per detection, its sigma */
    long long detected = 0, dropped = 0;
};

namespace {

constexpr std::size_t kEncBytes = 64 * 1024;

void cam_cb(const lcm_recv_buf_t *rb, const char *, void *user)
{
    static_cast<DetectNode *>(user)->on_camera(rb->data, static_cast<int>(rb->data_size), cp_mono_now());
}

void helper_cb(const lcm_recv_buf_t *rb, const char *, void *user)
{
    static_cast<DetectNode *>(user)->on_helper(rb->data, static_cast<int>(rb->data_size), cp_mono_now());
}

void cycle_cb(const lcm_recv_buf_t *rb, const char *, void *user)
{
    static_cast<DetectNode *>(user)->on_cycle(rb->data, static_cast<int>(rb->data_size), cp_mono_now());
}

void objects_cb(const lcm_recv_buf_t *rb, const char *, void *user)
{
    static_cast<DetectNode *>(user)->on_helper_objects(rb->data, static_cast<int>(rb->data_size), cp_mono_now());
}

void gt_cb(const lcm_recv_buf_t *rb, const char *, void *user)
{
    static_cast<DetectNode *>(user)->on_gt(rb->data, static_cast<int>(rb->data_size));
}

} // namespace

DetectNode::DetectNode() = default;
DetectNode::~DetectNode() = default;

int DetectNode::init(const DetectConfig &cfg, int ego_id, lcm_t *lc, std::string &err)
{
    cfg_ = cfg;
    ego_id_ = ego_id;
    lc_ = lc;
    ModelSpec &spec = spec_;
    int rc = resolve_model(cfg.model, cfg.models_dir, static_cast<int>(cfg.input_size), cfg.person_classes, spec, err);
    if (rc < 0)
        return rc;
    dparams_ = detector_params(cfg);
    band_mode_ = cfg.band != 0;
    if (band_mode_) {
        /* The band and whole-frame networks are sized at the bus's 640x480;
         * a frame of another size resizes them (detect_one_band). */
        band_.reset(new BandDetector());
        whole_.reset(new BandDetector());
        band_frame_ = cv::Size();
        if (spec.family != Family::DarknetYolo) {
            err = std::string("band detection needs a Darknet YOLO model, not ") + family_name(spec.family);
            return CP_ERR_ARG;
        }
        frames_per_step_ = 1;
    } else {
        rc = det_.load(spec, dparams_, err);
        if (rc < 0)
            return rc;
        /* Frames per step: as many as one forward batch holds at the bus's
         * 640x480 frame size (at least one). */
        cv::Rect tiles[kMaxTiles];
        const int nt = std::max(1, make_tiles(640, 480, det_.params().tiles, tiles));
        frames_per_step_ = std::clamp(det_.params().batch_max / nt, 1, kMaxBatchFrames);
    }
    fusion_ = fusion_params(cfg);
    track_ = TrackParams();
    track_.gate_m = cfg.fuse_gate_m;
    slots_.assign(kMaxSources, Slot());
    for (Slot &s : slots_)
        s.jpeg.resize(CP_MAX_JPEG_BYTES);
    sources_.assign(kMaxSources, Source());
    gt_.init();
    enc_.resize(kEncBytes);
    fused_.reset(new FusedList());
    out_fused_.reset(new FusedList());
    /* The ego is source 0. */
    sources_[0].used = true;
    sources_[0].vehicle_id = ego_id;
    CP_INFO(EV_MODEL, "model %s (%s) input %d, %s%s", spec.name.c_str(), family_name(spec.family), spec.input,
            spec.file_a.c_str(), spec.file_b.empty() ? "" : (" + " + spec.file_b).c_str());
    if (band_mode_) {
        rc = band_->load(spec, dparams_, BandSpec{0.0f, static_cast<float>(cfg.band_rows), 0, false}, 640, 480, err);
        if (rc == 0)
            rc = whole_->load(spec, dparams_, BandSpec{0.0f, 1.0f, 0, false}, 640, 480, err);
        if (rc < 0)
            return rc;
        band_frame_ = cv::Size(640, 480);
        CP_INFO(EV_MODEL, "band mode: band %dx%d px -> %dx%d, whole frame -> %dx%d every %lld frames", 640,
                band_->band_rect().height, band_->net_size().width, band_->net_size().height,
                whole_->net_size().width, whole_->net_size().height, cfg.full_every);
    }
    return 0;
}

int DetectNode::subscribe(std::string &err)
{
    if (!lc_) {
        err = "no LCM instance";
        return CP_ERR_STATE;
    }
    char ch[CP_CHANNEL_MAX];
    if (!lcm_subscribe(lc_, cp_channel(ch, CP_CH_CAM, ego_id_), cam_cb, this) ||
        !lcm_subscribe(lc_, cp_channel(ch, CP_CH_HELPER_FRAME, ego_id_), helper_cb, this) ||
        !lcm_subscribe(lc_, cp_channel(ch, CP_CH_HELPER_OBJECTS, ego_id_), objects_cb, this) ||
        !lcm_subscribe(lc_, CP_CH_GT ".*", gt_cb, this) ||
        !lcm_subscribe(lc_, cp_channel(ch, CP_CH_EGO_CYCLE, ego_id_), cycle_cb, this)) {
        err = "lcm_subscribe failed";
        return CP_ERR_IO;
    }
    return 0;
}

DetectNode::Source *DetectNode::source(int vehicle_id, bool create, cp_mono_ns_t now)
{
    for (Source &s : sources_)
        if (s.used && s.vehicle_id == vehicle_id)
            return &s;
    if (!create)
        return nullptr;
    /* A free helper source, else the helper silent longest once it has been
     * silent for kSourceIdleNs (its pending frame, if any, counts as
     * dropped): helpers come and go, the table must not fill for good. */
    Source *take = nullptr;
    for (Source &s : sources_)
        if (!s.used) {
            take = &s;
            break;
        }
    if (!take) {
        for (Source &s : sources_)
            if (s.helper && now - s.last_ns > kSourceIdleNs && (!take || s.last_ns < take->last_ns))
                take = &s;
        if (!take)
            return nullptr;
        Slot &slot = slots_[static_cast<std::size_t>(take - sources_.data())];
        if (slot.full)
            ++stats_.dropped;
        slot.full = false;
        ++stats_.sources_evicted;
    }
    *take = Source();
    take->used = true;
    take->helper = true;
    take->vehicle_id = vehicle_id;
    return take;
}

DetectNode::Source *DetectNode::take_source(int vehicle_id, cp_mono_ns_t now, const char *what)
{
    Source *s = source(vehicle_id, true, now);
    if (!s && stats_.sources_full++ == 0)
        CP_WARN(EV_SOURCES_FULL, "more than %d sources: %s of vehicle %d ignored", kMaxSources, what, vehicle_id);
    return s;
}

bool DetectNode::accept_frame(int vehicle_id, bool helper, const void *jpeg, int jpeg_size, std::int64_t frame_id,
                              std::int64_t capture_utime, float missing, const void *camera_model, cp_mono_ns_t now)
{
    /* The pixel count is checked before anything is decoded or copied. */
    int w = 0, h = 0;
    if (jpeg_header_size(static_cast<const std::uint8_t *>(jpeg), jpeg_size, w, h) < 0) {
        ++stats_.bad_jpeg;
        CP_WARN(EV_BAD_JPEG, "frame %lld of vehicle %d: no JPEG frame header (%d bytes); dropped",
                static_cast<long long>(frame_id), vehicle_id, jpeg_size);
        return false;
    }
    if (!jpeg_size_acceptable(static_cast<const std::uint8_t *>(jpeg), jpeg_size, w, h)) {
        ++stats_.too_large;
        CP_WARN(EV_BAD_JPEG, "frame %lld of vehicle %d: JPEG claims %dx%d, beyond %dx%d or %lld px; dropped undecoded",
                static_cast<long long>(frame_id), vehicle_id, w, h, kMaxImageSide, kMaxImageSide, kMaxImagePixels);
        return false;
    }
    Source *s = take_source(vehicle_id, now, "frames");
    if (!s)
        return false;
    s->last_ns = now;
    if (s->list) {   /* a helper back to frames: its list is not fused with a camera it lacks */
        s->list = false;
        s->have_dets = false;
    }
    Slot &slot = slots_[static_cast<std::size_t>(s - sources_.data())];
    if (slot.full) {
        ++stats_.dropped;
        ++s->dropped;
    }
    slot.full = true;
    slot.helper = helper;
    slot.vehicle_id = vehicle_id;
    std::memcpy(slot.jpeg.data(), jpeg, static_cast<std::size_t>(jpeg_size));
    slot.jpeg_size = jpeg_size;
    slot.frame_id = frame_id;
    slot.capture_utime = capture_utime;
    slot.missing = missing;
    std::memcpy(&slot.cam, camera_model, sizeof slot.cam);
    slot.arrived = now;
    return true;
}

void DetectNode::note_seq(cp_seq_track_t &t, long long &lost, const char *channel, int id, std::int64_t seq)
{
    const std::int64_t restarts = t.restarts;
    const std::int64_t gap = cp_seq_note(&t, seq);
    stats_.seq_restarts += t.restarts - restarts;
    if (gap == 0)
        return;
    lost += gap;
    if (++bus_gaps_ <= 3 || bus_gaps_ % 100 == 0)   /* a flood of warnings is a load of its own */
        CP_WARN(EV_BUS_LOSS, "%s_%d: %lld messages lost on the bus before seq %lld (%lld on the channel)", channel, id,
                static_cast<long long>(gap), static_cast<long long>(seq), static_cast<long long>(t.lost));
}

void DetectNode::on_camera(const void *buf, int len, cp_mono_ns_t now)
{
    ++stats_.cam_msgs;
    cp_camera_frame_t m;
    if (cp_camera_frame_t_decode_safe(buf, len, &m) < 0) {
        ++stats_.bad_msgs;
        CP_WARN(EV_BAD_MSG, "CAM_%d: malformed or truncated camera_frame_t (%d bytes) dropped", ego_id_, len);
        return;
    }
    note_seq(cam_seq_, stats_.cam_lost, "CAM", ego_id_, m.seq);
    /* own_max_hz: a frame sooner than its period after the last one taken is skipped. */
    const cp_mono_ns_t period =
        cfg_.own_max_hz > 0 ? static_cast<cp_mono_ns_t>(static_cast<double>(CP_NS_PER_S) / cfg_.own_max_hz) : 0;
    if (m.jpeg_size <= 0) {
        ++stats_.bad_msgs;
        CP_WARN(EV_BAD_MSG, "CAM_%d: frame %lld has no JPEG", ego_id_, static_cast<long long>(m.frame_id));
    } else if (period > 0 && own_taken_ && now - own_taken_ns_ < period) {
        ++stats_.own_skipped;
    } else if (accept_frame(ego_id_, false, m.jpeg, m.jpeg_size, m.frame_id, m.capture_utime, 0.0f, &m.camera, now)) {
        own_taken_ = true;
        own_taken_ns_ = now;
    }
    cp_camera_frame_t_decode_cleanup(&m);
}

void DetectNode::on_helper(const void *buf, int len, cp_mono_ns_t now)
{
    ++stats_.helper_msgs;
    cp_helper_frame_t m;
    if (cp_helper_frame_t_decode_safe(buf, len, &m) < 0) {
        ++stats_.bad_msgs;
        CP_WARN(EV_BAD_MSG, "HELPER_FRAME_%d: malformed or truncated helper_frame_t (%d bytes) dropped", ego_id_, len);
        return;
    }
    if (m.ego_id == ego_id_)   /* our channel's publisher: the ego's OBU */
        note_seq(helper_seq_, stats_.helper_lost, "HELPER_FRAME", ego_id_, m.seq);
    if (m.ego_id != ego_id_ || m.helper_id == ego_id_ || m.jpeg_size <= 0 || !std::isfinite(m.missing_fraction)) {
        ++stats_.bad_msgs;
        CP_WARN(EV_BAD_MSG, "HELPER_FRAME_%d: frame of helper %d for ego %d (jpeg %d bytes) rejected", ego_id_,
                m.helper_id, m.ego_id, m.jpeg_size);
    } else {
        accept_frame(m.helper_id, true, m.jpeg, m.jpeg_size, m.frame_id, m.capture_utime,
                     std::clamp(m.missing_fraction, 0.0f, 1.0f), &m.camera, now);
    }
    cp_helper_frame_t_decode_cleanup(&m);
}

void DetectNode::on_gt(const void *buf, int len)
{
    ++stats_.gt_msgs;
    cp_ground_truth_t g;
    if (cp_ground_truth_t_decode(buf, 0, len, &g) < 0 || g.n < 0 || g.n > CP_MAX_PEDESTRIANS) {
        ++stats_.bad_msgs;
        CP_WARN(EV_BAD_MSG, "GT: malformed ground_truth_t (%d bytes) dropped", len);
        return;
    }
    if (g.vehicle_id >= 0 && g.vehicle_id < CP_MAX_VEHICLES)
        note_seq(gt_seq_[static_cast<std::size_t>(g.vehicle_id)], stats_.gt_lost, "GT", g.vehicle_id, g.seq);
    if (gt_.put(g))
        ++stats_.gt_evicted;   /* the truth of the vehicle heard longest ago made room */
    /* Truth that arrives after its frame was detected. */
    Source *s = source(g.vehicle_id, false);
    if (s && s->eval_pending && s->frame_id == g.frame_id)
        evaluate_source(*s);
}

void DetectNode::on_cycle(const void *buf, int len, cp_mono_ns_t now)
{
    std::int64_t seq = 0;
    if (!grant_.on_cycle(buf, len, ego_id_, now, &seq))
        ++stats_.bad_msgs;
    else
        note_seq(cycle_seq_, stats_.cycle_lost, "EGO_CYCLE", ego_id_, seq);
}

void DetectNode::bad_list(const char *why, int src_id, int dst_id)
{
    if (++stats_.lists_bad <= 3 || stats_.lists_bad % 100 == 0)   /* a flood of warnings is a load of its own */
        CP_WARN(EV_BAD_MSG, "HELPER_OBJECTS_%d: list of vehicle %d for ego %d refused: %s (%lld refused)", ego_id_,
                src_id, dst_id, why, stats_.lists_bad);
}

/* A helper's object list: a source whose detections are the list's boxes
 * and whose points are given, fused at once (no detector run). */
void DetectNode::on_helper_objects(const void *buf, int len, cp_mono_ns_t now)
{
    ++stats_.lists_msgs;
    cp_object_list_t l;   /* fixed arrays: decoding never allocates */
    if (len <= 0 || cp_object_list_t_decode(buf, 0, len, &l) < 0) {
        bad_list("malformed or truncated object_list_t", -1, -1);
        return;
    }
    const objl_reason_t why = objl_check(&l);
    if (why != OBJL_OK) {
        bad_list(objl_reason_name(why), l.src_id, l.dst_id);
        return;
    }
    if (l.dst_id != ego_id_) {
        bad_list("for another ego", l.src_id, l.dst_id);
        return;
    }
    if (l.src_id == ego_id_ || l.src_id < 0) {
        bad_list("not from a helper", l.src_id, l.dst_id);
        return;
    }
    if (l.grant_seq < 0) {
        bad_list("under no grant", l.src_id, l.dst_id);
        return;
    }
    Source *s = source(l.src_id, false);
    if (s && s->list && s->have_dets && l.reference_utime < s->capture_utime) {
        ++stats_.lists_old;   /* out of order: its newer list stays */
        return;
    }
    if (!s && !(s = take_source(l.src_id, now, "lists")))
        return;
    s->last_ns = now;
    /* A list source never has a pending frame: one it had gives way. */
    Slot &slot = slots_[static_cast<std::size_t>(s - sources_.data())];
    if (slot.full) {
        ++stats_.dropped;
        ++s->dropped;
        slot.full = false;
    }
    if (s->eval_pending)
        ++stats_.eval_no_gt;   /* the previous frame's truth never came */
    s->eval_pending = false;
    s->list = true;
    s->cam_ok = false;
    s->tracks.reset();
    (void)list_points(l, cfg_.fuse_compensate != 0, s->dets, s->ground.data(), s->sigma.data(), s->vel.data());
    s->have_dets = true;
    s->frame_id = l.frame_id;
    s->capture_utime = l.reference_utime;
    ++s->detected;
    ++stats_.lists_used;
    if (cfg_.fuse_granted_only && !grant_.allows(s->vehicle_id, now))
        ++stats_.lists_not_granted;   /* taken, not fused */
    evaluate_source(*s);
    fuse_and_publish(*s, wall_now_(), now);
}

bool DetectNode::pending() const
{
    for (const Slot &s : slots_)
        if (s.full)
            return true;
    return false;
}

const Counts *DetectNode::eval_counts(int source_id) const
{
    if (source_id == CP_EVAL_METRICS_T_SOURCE_FUSED)
        return &fused_counts_;
    if (source_id == CP_EVAL_METRICS_T_SOURCE_ORACLE)
        return &oracle_counts_;
    for (const Source &s : sources_)
        if (s.used && s.vehicle_id == source_id)
            return &s.counts;
    return nullptr;
}

void DetectNode::publish_detections(const Source &s, const Slot &slot, const Detections &d, const StageTimes &t)
{
    if (!lc_)
        return;
    cp_detections_t m;
    const MsgHeader h{cp_wall_now(), seq_det_++, ego_id_};
    fill_detections(m, h, FrameInfo{s.vehicle_id, slot.frame_id, slot.capture_utime, slot.missing}, d, t);
    char ch[CP_CHANNEL_MAX];
    if (CP_PUBLISH(lc_, cp_channel(ch, CP_CH_DETECTIONS, ego_id_), cp_detections_t, &m, enc_.data(), enc_.size()) < 0)
        ++stats_.publish_fail;
    else
        ++stats_.published;
}

void DetectNode::evaluate_source(Source &s)
{
    if (stats_.gt_msgs == 0)
        return;
    const cp_ground_truth_t *g = gt_.find(s.vehicle_id, s.frame_id);
    if (!g) {
        s.eval_pending = true;   /* on_gt evaluates it if its truth comes later */
        return;
    }
    s.eval_pending = false;
    eval_frame(*g, s.dets, cfg_.eval_min_visible, static_cast<float>(cfg_.eval_iou), s.counts);
}

/* The inputs of a fusion at t_ref_us: the ego first (its camera is the
 * output's frame; its detections only when fresh), then every helper with
 * fresh detections and a usable camera. Fresh, by_output_age: at most
 * fuse_max_age_ms old at t_ref; otherwise captured within fuse_max_age_ms
 * of t_ref either way (the evaluation against an ego frame). Each input is
 * compensated to t_ref at its tracks' velocities; with fuse_granted_only a
 * helper outside the ego's newest grant (grant_filter.h) is left out. known,
 * when given, gets
 * every source with detections and whether it was too old. Returns the
 * inputs, 0 when there is no usable ego camera. */
int DetectNode::fusion_inputs(std::int64_t t_ref_us, bool by_output_age, std::array<FusionInput, kMaxSources> &in,
                              std::array<const Source *, kMaxSources> &used,
                              std::array<FusedInput, kMaxSources> *known, int *n_known, cp_mono_ns_t now)
{
    const Source &ego = sources_[0];
    const std::int64_t max_age_us = cfg_.fuse_max_age_ms * 1000;
    auto fresh = [&](const Source &s) {
        const std::int64_t age = t_ref_us - s.capture_utime;
        return by_output_age ? age <= max_age_us : std::llabs(age) <= max_age_us;
    };
    auto input = [&](const Source &s, bool with_dets) {
        FusionInput f{s.vehicle_id, s.list ? nullptr : &s.cam, with_dets ? &s.dets : &no_dets_};
        f.capture_utime = s.capture_utime;
        if (s.list) {   /* a received list: its points are given */
            f.ground = s.ground.data();
            f.sigma = s.sigma.data();
        }
        if (cfg_.fuse_compensate && with_dets) {
            f.dt_s = static_cast<double>(t_ref_us - s.capture_utime) * 1e-6;
            f.vel = s.vel.data();
        }
        return f;
    };
    int nk = 0;
    if (known)
        for (const Source &s : sources_)
            if (s.used && s.have_dets && nk < kMaxSources)
                (*known)[static_cast<std::size_t>(nk++)] = FusedInput{s.vehicle_id, s.capture_utime, !fresh(s)};
    if (n_known)
        *n_known = nk;
    if (!ego.cam_ok)
        return 0;
    in[0] = input(ego, ego.have_dets && fresh(ego));
    used[0] = &ego;
    int n = 1;
    for (const Source &s : sources_) {
        if (!s.used || !s.helper || !s.have_dets || !(s.cam_ok || s.list) || !fresh(s))
            continue;
        if (cfg_.fuse_granted_only && !grant_.allows(s.vehicle_id, now)) {
            if (!by_output_age)
                ++stats_.not_granted;   /* counted once per ego frame, in its evaluated fusion */
            continue;
        }
        in[static_cast<std::size_t>(n)] = input(s, true);
        used[static_cast<std::size_t>(n++)] = &s;
    }
    return n;
}

/* The published fusion after each detected frame: every source's newest
 * detections at the output time. */
void DetectNode::fuse_and_publish(const Source &trigger, std::int64_t t_out_us, cp_mono_ns_t now)
{
    std::array<FusionInput, kMaxSources> in;
    std::array<const Source *, kMaxSources> used;
    std::array<FusedInput, kMaxSources> known;
    int nk = 0;
    const int n = fusion_inputs(t_out_us, true, in, used, &known, &nk, now);
    if (n == 0) {
        ++stats_.fuse_no_ego;
        return;
    }
    if (fuse_ground(in.data(), n, fusion_, *out_fused_) < 0)
        out_fused_->n = 0;
    std::int64_t oldest = t_out_us;
    int frames = 0;
    for (int k = 0; k < n; ++k)
        if (in[static_cast<std::size_t>(k)].dets != &no_dets_) {
            oldest = std::min(oldest, in[static_cast<std::size_t>(k)].capture_utime);
            ++frames;
        }
    for (int k = 0; k < nk; ++k)
        stats_.stale_inputs += known[static_cast<std::size_t>(k)].stale;
    ++stats_.fused_outputs;
    /* Deadline accounting: the output's age against its frame's capture. */
    const double age_ms = static_cast<double>(t_out_us - trigger.capture_utime) / 1000.0;
    stats_.max_output_age_ms = std::max(stats_.max_output_age_ms, age_ms);
    if (age_ms > static_cast<double>(cfg_.deadline_ms))
        ++stats_.late_outputs;
    if (!lc_)
        return;
    const FusedOutput o{t_out_us, sources_[0].frame_id, oldest, frames, trigger.vehicle_id, trigger.frame_id,
                        known.data(), nk};
    cp_fused_objects_t m;
    fill_fused(m, MsgHeader{cp_wall_now(), seq_fused_++, ego_id_}, o, *out_fused_);
    char ch[CP_CHANNEL_MAX];
    if (CP_PUBLISH(lc_, cp_channel(ch, CP_CH_FUSED, ego_id_), cp_fused_objects_t, &m, enc_.data(), enc_.size()) < 0)
        ++stats_.publish_fail;
    else
        ++stats_.published;
}

/* The evaluated fusion of an ego frame: compensated to its capture time. */
void DetectNode::fuse_and_evaluate(Source &ego, cp_mono_ns_t now)
{
    std::array<FusionInput, kMaxSources> in;
    std::array<const Source *, kMaxSources> used;
    const int n = fusion_inputs(ego.capture_utime, false, in, used, nullptr, nullptr, now);
    if (n == 0 || fuse_ground(in.data(), n, fusion_, *fused_) < 0)
        fused_->n = 0;
    ++stats_.fused_cycles;
    /* Evaluation of both fusions when the ego frame's truth is known. */
    if (stats_.gt_msgs > 0 && n > 0) {
        const cp_ground_truth_t *eg = gt_.find(ego.vehicle_id, ego.frame_id);
        if (eg) {
            std::array<FusionFrame, kMaxSources> frames;
            for (int k = 0; k < n; ++k) {
                const Source &s = *used[static_cast<std::size_t>(k)];
                frames[static_cast<std::size_t>(k)] =
                    FusionFrame{&s.dets, k == 0 ? eg : gt_.find(s.vehicle_id, s.frame_id)};
            }
            eval_fusion(frames.data(), n, *fused_, cfg_.eval_min_visible, static_cast<float>(cfg_.eval_iou),
                        cfg_.eval_fused_gate_m, oracle_counts_, fused_counts_, &fused_n_iou_);
        } else {
            ++stats_.eval_no_gt;
        }
    }
    ++ego_frames_;
    if (stats_.gt_msgs > 0 && ego_frames_ % cfg_.eval_every == 0)
        publish_eval();
}

void DetectNode::publish_eval()
{
    if (!lc_)
        return;
    char ch[CP_CHANNEL_MAX];
    (void)cp_channel(ch, CP_CH_EVAL, ego_id_);
    auto pub = [&](int source_id, const Counts &c, double mean_iou) {
        cp_eval_metrics_t m;
        fill_eval(m, MsgHeader{cp_wall_now(), seq_eval_++, ego_id_}, source_id, c, mean_iou);
        if (CP_PUBLISH(lc_, ch, cp_eval_metrics_t, &m, enc_.data(), enc_.size()) < 0)
            ++stats_.publish_fail;
        else
            ++stats_.published;
    };
    for (const Source &s : sources_)
        if (s.used && s.counts.n_frames > 0)
            pub(s.vehicle_id, s.counts, s.counts.mean_iou());
    pub(CP_EVAL_METRICS_T_SOURCE_FUSED, fused_counts_,
        fused_n_iou_ ? fused_counts_.iou_sum / static_cast<double>(fused_n_iou_) : 0.0);
    pub(CP_EVAL_METRICS_T_SOURCE_ORACLE, oracle_counts_, oracle_counts_.mean_iou());
}

int DetectNode::step(cp_mono_ns_t now)
{
    /* Round robin over sources: the pending frame of the source served
     * longest ago goes first (the ego on ties, since the fusion is anchored
     * on it). One step takes only the frames of one forward batch, so the
     * bus is drained between forwards and each source's newest frame waits
     * at most one round. */
    std::array<int, kMaxSources> order;
    int np = 0;
    for (int i = 0; i < kMaxSources; ++i)
        if (slots_[static_cast<std::size_t>(i)].full)
            order[static_cast<std::size_t>(np++)] = i;
    if (np == 0)
        return 0;
    std::sort(order.begin(), order.begin() + np, [this](int a, int b) {
        const Source &x = sources_[static_cast<std::size_t>(a)], &y = sources_[static_cast<std::size_t>(b)];
        if (x.served != y.served)
            return x.served < y.served;
        if (x.helper != y.helper)
            return !x.helper;
        return slots_[static_cast<std::size_t>(a)].arrived < slots_[static_cast<std::size_t>(b)].arrived;
    });
    std::array<int, kMaxBatchFrames> batch;
    int nb = 0;
    for (int k = 0; k < np && nb < frames_per_step_; ++k) {
        const int i = order[static_cast<std::size_t>(k)];
        Slot &slot = slots_[static_cast<std::size_t>(i)];
        cv::Mat &img = frames_[static_cast<std::size_t>(nb)];
        /* OpenCV 4.6's imdecode(buf, flags, &dst) returns dst unchanged when
         * decoding fails, so dst is emptied first. */
        img.release();
        try {
            cv::imdecode(cv::Mat(1, slot.jpeg_size, CV_8U, slot.jpeg.data()), cv::IMREAD_COLOR, &img);
        } catch (const cv::Exception &) {
            img.release();
        }
        if (img.empty() || img.cols < 8 || img.rows < 8) {
            ++stats_.bad_jpeg;
            CP_WARN(EV_BAD_JPEG, "frame %lld of vehicle %d: JPEG (%d bytes) does not decode; dropped",
                    static_cast<long long>(slot.frame_id), slot.vehicle_id, slot.jpeg_size);
            slot.full = false;
            continue;
        }
        stats_.max_wait_ms = std::max(stats_.max_wait_ms, static_cast<double>(now - slot.arrived) / 1e6);
        batch[static_cast<std::size_t>(nb++)] = i;
    }
    if (nb == 0)
        return 0;
    std::array<Detections, kMaxBatchFrames> dets;
    std::array<StageTimes, kMaxBatchFrames> times;
    std::string err;
    const int drc = band_mode_ ? detect_one_band(batch[0], dets[0], times[0], err)
                               : det_.detect(frames_.data(), nb, dets.data(), times.data(), err);
    if (drc < 0) {
        ++stats_.detect_fail;
        CP_ERROR(EV_DETECT_FAIL, "detection failed on %d frame(s): %s", nb, err.c_str());
        for (int k = 0; k < nb; ++k)
            slots_[static_cast<std::size_t>(batch[static_cast<std::size_t>(k)])].full = false;
        return nb;
    }
    Source *ego_done = nullptr;
    for (int k = 0; k < nb; ++k) {
        const std::size_t i = static_cast<std::size_t>(batch[static_cast<std::size_t>(k)]);
        Slot &slot = slots_[i];
        Source &s = sources_[i];
        const cv::Mat &img = frames_[static_cast<std::size_t>(k)];
        if (s.eval_pending)
            ++stats_.eval_no_gt;   /* the previous frame's truth never came */
        s.eval_pending = false;
        s.list = false;
        s.dets = dets[static_cast<std::size_t>(k)];
        s.have_dets = true;
        s.served = ++serve_count_;
        s.frame_id = slot.frame_id;
        s.capture_utime = slot.capture_utime;
        s.cam = camera_from_msg(slot.cam);
        const bool ok = camera_fits(s.cam, img.cols, img.rows);
        if (!ok && s.cam_ok != ok)
            CP_WARN(EV_BAD_CAMERA, "vehicle %d: camera model invalid or not matching its %dx%d image; not fused",
                    s.vehicle_id, img.cols, img.rows);
        if (!ok)
            ++stats_.bad_camera;
        s.cam_ok = ok;
        track_source(s);
        if (!s.helper && cfg_.publish_objects)
            publish_own_list(s);
        ++s.detected;
        publish_detections(s, slot, s.dets, times[static_cast<std::size_t>(k)]);
        evaluate_source(s);
        ++stats_.frames_detected;
        if (!s.helper)
            ego_done = &s;
        slot.full = false;
        fuse_and_publish(s, wall_now_(), now);
        const double lat = static_cast<double>(cp_mono_now() - slot.arrived) / static_cast<double>(CP_NS_PER_MS);
        stats_.max_latency_ms = std::max(stats_.max_latency_ms, lat);
    }
    if (ego_done)
        fuse_and_evaluate(*ego_done, now);
    return nb;
}

/* The velocity of each of the source's new detections from its ground
 * tracks; a source without a usable camera has none. */
void DetectNode::track_source(Source &s)
{
    std::array<Eigen::Vector2d, kMaxDetections> pts;
    std::array<bool, kMaxDetections> ok{};
    const std::size_t n = std::min(s.dets.n, kMaxDetections);
    if (!s.cam_ok || s.list) {
        s.tracks.reset();
        for (std::size_t i = 0; i < n; ++i) {
            s.vel[i] = Eigen::Vector2d::Zero();
            s.trk[i] = TrackOut();
        }
        return;
    }
    for (std::size_t i = 0; i < n; ++i) {
        double range;
        ok[i] = foot_point(s.cam, s.dets[i], fusion_, pts[i], range);
    }
    s.tracks.update(pts.data(), ok.data(), n, s.capture_utime, track_, s.vel.data(), s.trk.data());
}

/* The own perception of a detected frame on OBJECTS_<id> (detect_lists.h);
 * none without a usable camera (its points would be anywhere). */
void DetectNode::publish_own_list(const Source &s)
{
    if (!lc_ || !s.cam_ok)
        return;
    cp_object_list_t m;
    const OwnListHeader h{wall_now_(), seq_objects_++, s.vehicle_id, s.frame_id, s.capture_utime};
    (void)build_own_list(s.cam, s.dets, s.trk.data(), s.vel.data(), fusion_, h, m);
    char ch[CP_CHANNEL_MAX];
    if (CP_PUBLISH(lc_, cp_channel(ch, CP_CH_OBJECTS, s.vehicle_id), cp_object_list_t, &m, enc_.data(), enc_.size()) <
        0) {
        ++stats_.publish_fail;
    } else {
        ++stats_.published;
        ++stats_.own_lists;
    }
}

/* Band mode: the whole frame on a source's first frame and every
 * full_every-th after, its camera's horizon band otherwise. The two
 * networks follow the frame size (reloaded when it changes). */
int DetectNode::detect_one_band(int slot_index, Detections &d, StageTimes &t, std::string &err)
{
    const Slot &slot = slots_[static_cast<std::size_t>(slot_index)];
    const Source &s = sources_[static_cast<std::size_t>(slot_index)];
    const cv::Mat &img = frames_[0];
    if (img.size() != band_frame_) {
        CP_INFO(EV_MODEL, "band mode: frames of %dx%d, networks resized", img.cols, img.rows);
        band_frame_ = cv::Size();
        int rc = band_->load(spec_, dparams_, BandSpec{0.0f, static_cast<float>(cfg_.band_rows), 0, false}, img.cols,
                             img.rows, err);
        if (rc == 0)
            rc = whole_->load(spec_, dparams_, BandSpec{0.0f, 1.0f, 0, false}, img.cols, img.rows, err);
        if (rc < 0)
            return rc;
        band_frame_ = img.size();
    }
    if (cfg_.full_every > 0 && s.detected % cfg_.full_every == 0) {
        ++stats_.full_frames;
        return whole_->detect(img, d, &t, err);
    }
    const Camera c = camera_from_msg(slot.cam);
    const int bh = band_->band_rect().height;
    band_->set_band_top(camera_fits(c, img.cols, img.rows) ? band_top_row(c, img.rows, bh, cfg_.ped_height_m)
                                                           : (img.rows - bh) / 2);
    ++stats_.band_frames;
    return band_->detect(img, d, &t, err);
}

int DetectNode::source_counts(int *ids, long long *detected, long long *dropped, int max) const
{
    int n = 0;
    for (const Source &s : sources_)
        if (s.used && n < max) {
            ids[n] = s.vehicle_id;
            detected[n] = s.detected;
            dropped[n] = s.dropped;
            ++n;
        }
    return n;
}

} // namespace cpd
