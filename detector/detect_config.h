/* Settings of cp-detect and cp-eval as one cp_config table (obu/common
 * cp_config.h): a file of "key = value" lines (--config) and --set k=v, and
 * --help prints the table. Model and detector keys are shared by both tools;
 * the rest only matter to the daemon. */
#ifndef CP_DETECT_CONFIG_H
#define CP_DETECT_CONFIG_H

#include <cstddef>

#include "c_runtime.h"
#include "model.h"
#include "fusion_ground.h"

namespace cpd {

struct DetectConfig {
    char model[CP_CFG_STRING_MAX];
    char models_dir[CP_CFG_STRING_MAX];
    long long input_size;
    double score;
    double nms_iou;
    char person_classes[CP_CFG_STRING_MAX];
    long long tile_rows, tile_cols;
    double tile_overlap;
    int tile_full;
    double roi_x0, roi_y0, roi_x1, roi_y1;
    long long batch_max;
    long long threads;
    /* daemon */
    char lcm_url[CP_CFG_STRING_MAX];
    char log_level[CP_CFG_STRING_MAX];
    long long fuse_max_age_ms;
    double fuse_gate_m;
    double ped_height_m;
    double ped_width_m;
    double eval_iou;
    double eval_min_visible;
    double eval_fused_gate_m;
    long long eval_every;
    long long stats_every_s;
};

const cp_cfg_entry_t *detect_config_table(std::size_t *n);

/* Fills DetectorParams / FusionParams from the config. */
DetectorParams detector_params(const DetectConfig &c);
FusionParams fusion_params(const DetectConfig &c);

} // namespace cpd

#endif
