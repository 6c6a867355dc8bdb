/* cp-world's settings as one cp_config table (obu/common/cp_config.h), so
 * cp-world takes the command line every daemon takes (cp_cli.h): --config,
 * --set, --print-config, --lcm-url, plus its own options, each a named
 * setting. */
#ifndef CPW_WORLD_CONFIG_H
#define CPW_WORLD_CONFIG_H

#include <cstddef>
#include <string>

#include "cp_config.h"

namespace cpw {

struct WorldConfig {
    char scenario[CP_CFG_STRING_MAX];
    char export_dir[CP_CFG_STRING_MAX];
    char replay_dir[CP_CFG_STRING_MAX];
    long long frames;            /* export: frames per camera, 0 = the scenario's duration */
    long long seed;              /* -1 = the scenario's */
    double duration_s;           /* 0 = the scenario's / dataset's */
    double realtime_factor;      /* 0 = unpaced */
    double low_camera_hz;        /* live focus: cameras out of focus at this rate, 0 = off */
    char sprites[CP_CFG_STRING_MAX];  /* "" = default_sprite_dir() */
    char lcm_url[CP_CFG_STRING_MAX];
    char log_level[CP_CFG_STRING_MAX];
};

const cp_cfg_entry_t *world_config_table(std::size_t *n);

/* Cross-setting rules: returns "" or the reason the settings do not go
 * together. */
std::string world_config_check(const WorldConfig &c);

} // namespace cpw

#endif
