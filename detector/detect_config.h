/* Settings of cp-detect and cp-eval as one cp_config table (obu/common
 * cp_config.h): a file of "key = value" lines (--config) and --set k=v, and
 * --help prints the table. Model and detector keys are shared by both tools;
 * the rest only matter to the daemon. */
#ifndef CP_DETECT_CONFIG_H
#define CP_DETECT_CONFIG_H

#include <cstddef>
#include <string>
#include <vector>

#include "cp_config.h"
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

/* The command-line options both tools share: --config FILE (applied at
 * once, in order), --set k=v (applied by config_finish, after every file),
 * --model NAME|PATH (applied last). */
struct ConfigArgs {
    std::vector<const char *> sets;
    const char *model = nullptr;
};

/* Takes opt/val if it is one of the shared options: returns 1 (taken), 0 (not
 * a shared option), or -1 with a one-line reason in err. */
int config_option(DetectConfig &cfg, ConfigArgs &a, const char *opt, const char *val, std::string &err);

/* Applies the --set pairs and --model. Returns 0 or -1 with err set. */
int config_finish(DetectConfig &cfg, const ConfigArgs &a, std::string &err);

/* Fills DetectorParams / FusionParams from the config. */
DetectorParams detector_params(const DetectConfig &c);
FusionParams fusion_params(const DetectConfig &c);

} // namespace cpd

#endif
