/* Settings of cp-detect and cp-eval as one cp_config table (obu/common
 * cp_config.h), so both take the command line every daemon takes
 * (obu/common/cp_cli.h): --config, --set, --print-config, --help. Model and detector keys are shared by both tools;
 * the rest only matter to the daemon. */
#ifndef CP_DETECT_CONFIG_H
#define CP_DETECT_CONFIG_H

#include <cstddef>
#include <string>

#include "cp_cli.h"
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
    int fuse_compensate;
    int band;
    double band_rows;
    long long full_every;
    int fuse_granted_only;
    double fuse_gate_m;
    double ped_height_m;
    double ped_width_m;
    double eval_iou;
    double eval_min_visible;
    double eval_fused_gate_m;
    long long eval_every;
    long long stats_every_s;
    long long deadline_ms;
    int publish_objects;
    double own_max_hz;
};

const cp_cfg_entry_t *detect_config_table(std::size_t *n);

/* The command line of cp-detect and cp-eval (obu/common/cp_cli.h) over the
 * table: fills cli's table, cfg (its defaults applied; false if a default is
 * invalid) and the parts both tools set the same way; the caller adds its
 * options, callbacks and context. */
bool config_cli(DetectConfig &cfg, const char *prog, cp_cli_t &cli);

/* Log level of the config as a cp_log level, or -1 with the reason in err. */
int config_log_level(const DetectConfig &c, std::string &err);

/* Fills DetectorParams / FusionParams from the config. */
DetectorParams detector_params(const DetectConfig &c);
FusionParams fusion_params(const DetectConfig &c);

} // namespace cpd

#endif
