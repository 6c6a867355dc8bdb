/* The cp-detect / cp-eval config table. */
#include "detect_config.h"

#include "cp_log.h"

#include <cstddef>
#include <cstdio>
#include <cstring>

namespace cpd {

namespace {

#define F(field) offsetof(DetectConfig, field)
const cp_cfg_entry_t kTable[] = {
    {"model", CP_CFG_STRING, F(model), 0, 0, "yolov3-tiny",
     "model name (yolov3-tiny, yolov8-fall) or path (.cfg/.weights, .onnx, .pb + .pbtxt)"},
    {"models_dir", CP_CFG_STRING, F(models_dir), 0, 0, "", "models cache (empty: $CPOBU_HOME/models)"},
    {"input_size", CP_CFG_INT, F(input_size), 0, 2048, "0", "network input side in px (0: the model's default)"},
    {"score", CP_CFG_DOUBLE, F(score), 0.0, 1.0, "0.25", "score threshold of published detections"},
    {"nms_iou", CP_CFG_DOUBLE, F(nms_iou), 0.05, 1.0, "0.45", "IoU above which NMS suppresses a box"},
    {"person_classes", CP_CFG_STRING, F(person_classes), 0, 0, "", "model class ids meaning person, e.g. 0,1 (empty: model default)"},
    {"tile_rows", CP_CFG_INT, F(tile_rows), 1, 4, "1", "tile grid rows over the ROI"},
    {"tile_cols", CP_CFG_INT, F(tile_cols), 1, 4, "1", "tile grid columns over the ROI"},
    {"tile_overlap", CP_CFG_DOUBLE, F(tile_overlap), 0.0, 0.9, "0.2", "fraction of a tile shared with its neighbour"},
    {"tile_full", CP_CFG_BOOL, F(tile_full), 0, 1, "1", "also run the whole frame when tiling"},
    {"roi_x0", CP_CFG_DOUBLE, F(roi_x0), 0.0, 1.0, "0", "tiled region, left (fraction of width)"},
    {"roi_y0", CP_CFG_DOUBLE, F(roi_y0), 0.0, 1.0, "0", "tiled region, top (fraction of height)"},
    {"roi_x1", CP_CFG_DOUBLE, F(roi_x1), 0.0, 1.0, "1", "tiled region, right (fraction of width)"},
    {"roi_y1", CP_CFG_DOUBLE, F(roi_y1), 0.0, 1.0, "1", "tiled region, bottom (fraction of height)"},
    {"batch_max", CP_CFG_INT, F(batch_max), 1, 16, "1", "network inputs per forward (frames x tiles)"},
    {"threads", CP_CFG_INT, F(threads), 1, 2, "2", "OpenCV threads (cv::setNumThreads)"},
    {"lcm_url", CP_CFG_STRING, F(lcm_url), 0, 0, "", "LCM provider URL (empty: LCM default / $LCM_DEFAULT_URL)"},
    {"log_level", CP_CFG_STRING, F(log_level), 0, 0, "info", "error, warn, info or debug"},
    {"fuse_max_age_ms", CP_CFG_INT, F(fuse_max_age_ms), 0, 10000, "500",
     "a source whose newest frame is older than this at the output time is flagged stale and not fused"},
    {"fuse_compensate", CP_CFG_BOOL, F(fuse_compensate), 0, 1, "1",
     "move each detection to the output time at its track's constant velocity"},
    {"band", CP_CFG_BOOL, F(band), 0, 1, "0",
     "detect on each camera's horizon band (Darknet YOLO), with a full-frame pass every full_every frames"},
    {"band_rows", CP_CFG_DOUBLE, F(band_rows), 0.1, 1.0, "0.5", "band height as a fraction of the frame height"},
    {"full_every", CP_CFG_INT, F(full_every), 0, 1000, "5",
     "band mode: every Nth frame of a source goes through the full frame instead (0: never)"},
    {"fuse_granted_only", CP_CFG_BOOL, F(fuse_granted_only), 0, 1, "1",
     "fuse only the helpers of the ego's newest grant (EGO_CYCLE_<ego>); off: every helper heard"},
    {"fuse_gate_m", CP_CFG_DOUBLE, F(fuse_gate_m), 0.1, 20.0, "1.5", "association gate on the ground (m)"},
    {"ped_height_m", CP_CFG_DOUBLE, F(ped_height_m), 0.5, 3.0, "1.7", "pedestrian height for re-projection (m)"},
    {"ped_width_m", CP_CFG_DOUBLE, F(ped_width_m), 0.1, 2.0, "0.5", "pedestrian width for re-projection (m)"},
    {"eval_iou", CP_CFG_DOUBLE, F(eval_iou), 0.1, 0.95, "0.5", "IoU of a true positive"},
    {"eval_min_visible", CP_CFG_DOUBLE, F(eval_min_visible), 0.0, 1.0, "0.3",
     "ground truth less visible than this is ignored (neither hit nor miss)"},
    {"eval_fused_gate_m", CP_CFG_DOUBLE, F(eval_fused_gate_m), 0.1, 20.0, "1.0",
     "a fused object within this ground distance of a pedestrian is a hit (m)"},
    {"eval_every", CP_CFG_INT, F(eval_every), 1, 100000, "10", "publish EVAL every N ego frames"},
    {"stats_every_s", CP_CFG_INT, F(stats_every_s), 0, 3600, "10", "log counters every N s (0: never)"},
    {"deadline_ms", CP_CFG_INT, F(deadline_ms), 1, 10000, "150",
     "an output later than this after its frame's capture is counted late (deadline accounting)"},
    {"publish_objects", CP_CFG_BOOL, F(publish_objects), 0, 1, "0",
     "publish the vehicle's own perception of each detected frame as an object list on OBJECTS_<id>"},
    {"own_max_hz", CP_CFG_DOUBLE, F(own_max_hz), 0.0, 100.0, "0",
     "take the vehicle's own frames at most this often, skipping (and counting) the rest (0: every frame)"},
};
#undef F

} // namespace

const cp_cfg_entry_t *detect_config_table(std::size_t *n)
{
    *n = sizeof kTable / sizeof kTable[0];
    return kTable;
}

bool config_cli(DetectConfig &cfg, const char *prog, cp_cli_t &cli)
{
    std::size_t n;
    const cp_cfg_entry_t *tab = detect_config_table(&n);
    cli = cp_cli_t{};
    cli.prog = prog;
    cli.table = tab;
    cli.n_table = n;
    cli.cfg = &cfg;
    return cp_config_defaults(tab, n, &cfg) >= 0;
}

int config_log_level(const DetectConfig &c, std::string &err)
{
    const int level = cp_log_parse_level(c.log_level);
    if (level < 0)
        err = std::string("log_level '") + c.log_level + "' is not error, warn, info or debug";
    return level;
}

DetectorParams detector_params(const DetectConfig &c)
{
    DetectorParams p;
    p.score_thr = static_cast<float>(c.score);
    p.nms_iou = static_cast<float>(c.nms_iou);
    p.batch_max = static_cast<int>(c.batch_max);
    p.threads = static_cast<int>(c.threads);
    p.tiles.rows = static_cast<int>(c.tile_rows);
    p.tiles.cols = static_cast<int>(c.tile_cols);
    p.tiles.overlap = static_cast<float>(c.tile_overlap);
    p.tiles.full = c.tile_full != 0;
    p.tiles.roi_x0 = static_cast<float>(c.roi_x0);
    p.tiles.roi_y0 = static_cast<float>(c.roi_y0);
    p.tiles.roi_x1 = static_cast<float>(c.roi_x1);
    p.tiles.roi_y1 = static_cast<float>(c.roi_y1);
    return p;
}

FusionParams fusion_params(const DetectConfig &c)
{
    FusionParams p;
    p.gate_m = c.fuse_gate_m;
    p.ped_height_m = c.ped_height_m;
    p.ped_width_m = c.ped_width_m;
    return p;
}

} // namespace cpd
