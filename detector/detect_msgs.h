/* cp-detect's outgoing messages, built from its results (pure: the node
 * stamps, numbers and publishes them): DETECTIONS_<ego> per detected frame,
 * FUSED_<ego> per fusion output, EVAL_<ego> per source and fusion rule. */
#ifndef CP_DETECT_DETECT_MSGS_H
#define CP_DETECT_DETECT_MSGS_H

#include <cstdint>

#include "cp_detections_t.h"
#include "cp_eval_metrics_t.h"
#include "cp_fused_objects_t.h"
#include "fusion_ground.h"
#include "metrics.h"
#include "model.h"

namespace cpd {

/* Identity and time of a message. */
struct MsgHeader {
    std::int64_t utime;
    std::int64_t seq;
    int ego_id;
};

/* The frame a detections_t reports on. */
struct FrameInfo {
    int source_id;
    std::int64_t frame_id, capture_utime;
    float missing_fraction;
};

void fill_detections(cp_detections_t &m, const MsgHeader &h, const FrameInfo &f, const Detections &d,
                     const StageTimes &t);

/* A source the fusion knew at its output time. */
struct FusedInput {
    int source_id;
    std::int64_t capture_utime;   /* of its newest detected frame */
    bool stale;                   /* too old: flagged, not fused */
};

/* What one fusion output is about. */
struct FusedOutput {
    std::int64_t output_utime;          /* positions are compensated to this time */
    std::int64_t ego_frame_id;
    std::int64_t oldest_capture_utime;  /* of the frames fused */
    int n_frames;                       /* frames fused */
    int trigger_source_id;              /* the newly detected frame that produced it */
    std::int64_t trigger_frame_id;
    const FusedInput *inputs;
    int n_inputs;                       /* clipped to MAX_INPUTS */
};

void fill_fused(cp_fused_objects_t &m, const MsgHeader &h, const FusedOutput &o, const FusedList &fused);

void fill_eval(cp_eval_metrics_t &m, const MsgHeader &h, int source_id, const Counts &c, double mean_iou);

} // namespace cpd

#endif
