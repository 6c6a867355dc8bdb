#include "detect_msgs.h"

#include <algorithm>
#include <cstring>

namespace cpd {

void fill_detections(cp_detections_t &m, const MsgHeader &h, const FrameInfo &f, const Detections &d,
                     const StageTimes &t)
{
    std::memset(&m, 0, sizeof m);
    m.utime = h.utime;
    m.seq = h.seq;
    m.ego_id = h.ego_id;
    m.source_id = f.source_id;
    m.frame_id = f.frame_id;
    m.capture_utime = f.capture_utime;
    m.missing_fraction = f.missing_fraction;
    m.pre_ms = static_cast<float>(t.pre_ms);
    m.forward_ms = static_cast<float>(t.forward_ms);
    m.post_ms = static_cast<float>(t.post_ms);
    m.n = static_cast<int16_t>(std::min<std::size_t>(d.n, CP_MAX_DETECTIONS));
    for (int i = 0; i < m.n; ++i) {
        const Box &b = d[static_cast<std::size_t>(i)];
        m.dets[i].x = b.x;
        m.dets[i].y = b.y;
        m.dets[i].w = b.w;
        m.dets[i].h = b.h;
        m.dets[i].score = b.score;
        m.dets[i].class_id = 0;
    }
}

void fill_fused(cp_fused_objects_t &m, const MsgHeader &h, const FusedOutput &o, const FusedList &fused)
{
    std::memset(&m, 0, sizeof m);
    m.utime = h.utime;
    m.seq = h.seq;
    m.ego_id = h.ego_id;
    m.ego_frame_id = o.ego_frame_id;
    m.oldest_capture_utime = o.oldest_capture_utime;
    m.n_frames = static_cast<int16_t>(o.n_frames);
    m.output_utime = o.output_utime;
    m.trigger_source_id = o.trigger_source_id;
    m.trigger_frame_id = o.trigger_frame_id;
    m.n_inputs = static_cast<int16_t>(std::clamp(o.n_inputs, 0, static_cast<int>(CP_FUSED_OBJECTS_T_MAX_INPUTS)));
    for (int k = 0; k < m.n_inputs; ++k) {
        m.input_ids[k] = o.inputs[k].source_id;
        m.input_capture_utime[k] = o.inputs[k].capture_utime;
        m.input_stale[k] = o.inputs[k].stale;
    }
    m.n = static_cast<int16_t>(std::min<std::size_t>(fused.n, CP_MAX_FUSED));
    for (int i = 0; i < m.n; ++i) {
        const FusedObject &ob = fused.v[static_cast<std::size_t>(i)];
        cp_fused_object_t &f = m.objects[i];
        f.object_id = i;
        f.x = ob.ego.x();
        f.y = ob.ego.y();
        f.world_x = ob.world.x();
        f.world_y = ob.world.y();
        f.confidence = ob.confidence;
        f.n_sources = static_cast<int8_t>(ob.n_sources);
        for (int k = 0; k < ob.n_sources; ++k)
            f.source_ids[k] = ob.source_ids[static_cast<std::size_t>(k)];
        f.in_ego_image = ob.in_ego_image;
        f.box[0] = ob.box.x;
        f.box[1] = ob.box.y;
        f.box[2] = ob.box.w;
        f.box[3] = ob.box.h;
        f.capture_utime = ob.capture_utime;
        f.age_ms = static_cast<float>(static_cast<double>(o.output_utime - ob.capture_utime) / 1000.0);
        f.vx = static_cast<float>(ob.vel.x());
        f.vy = static_cast<float>(ob.vel.y());
    }
}

void fill_eval(cp_eval_metrics_t &m, const MsgHeader &h, int source_id, const Counts &c, double mean_iou)
{
    std::memset(&m, 0, sizeof m);
    m.utime = h.utime;
    m.seq = h.seq;
    m.ego_id = h.ego_id;
    m.source_id = source_id;
    m.n_frames = static_cast<int32_t>(c.n_frames);
    m.n_gt = static_cast<int32_t>(c.n_gt);
    m.n_det = static_cast<int32_t>(c.n_det);
    m.tp = static_cast<int32_t>(c.tp);
    m.precision = static_cast<float>(c.precision());
    m.recall = static_cast<float>(c.recall());
    m.f1 = static_cast<float>(c.f1());
    m.mean_iou = static_cast<float>(mean_iou);
}

} // namespace cpd
