#include "world_config.h"

#include "cp_log.h"

namespace cpw {

#define F(x) offsetof(WorldConfig, x)
static const cp_cfg_entry_t kTable[] = {
    {"scenario", CP_CFG_STRING, F(scenario), 0, 0, "", "scenario JSON (format in tools/world/README.md)"},
    {"export_dir", CP_CFG_STRING, F(export_dir), 0, 0, "", "write a dataset folder as fast as possible"},
    {"replay_dir", CP_CFG_STRING, F(replay_dir), 0, 0, "", "publish a dataset folder on LCM"},
    {"frames", CP_CFG_INT, F(frames), 0, 1e7, "0", "export: frames per camera (0: the scenario's duration)"},
    {"seed", CP_CFG_INT, F(seed), -1, 9.0e18, "-1", "sensor-noise seed (-1: the scenario's)"},
    {"duration_s", CP_CFG_DOUBLE, F(duration_s), 0, 1e7, "0",
     "scenario seconds to run (0: the scenario's / dataset's)"},
    {"realtime_factor", CP_CFG_DOUBLE, F(realtime_factor), 0, 1000, "1",
     "wall speed vs scenario time, 0 = as fast as possible"},
    {"low_camera_hz", CP_CFG_DOUBLE, F(low_camera_hz), 0, 100, "0",
     "live: > 0 renders the ego's and its granted helpers' cameras (EGO_CYCLE_*) at camera_hz, phased apart, "
     "the others at this rate; 0 = the scenario's schedule for all"},
    {"sprites", CP_CFG_STRING, F(sprites), 0, 0, "", "pedestrian sprites folder (\"\": $CPOBU_HOME/world/sprites)"},
    {"lcm_url", CP_CFG_STRING, F(lcm_url), 0, 0, "", "LCM URL (\"\": LCM_DEFAULT_URL or udpm)"},
    {"log_level", CP_CFG_STRING, F(log_level), 0, 0, "info", "error, warn, info or debug"},
};
#undef F

const cp_cfg_entry_t *world_config_table(std::size_t *n)
{
    *n = sizeof kTable / sizeof kTable[0];
    return kTable;
}

std::string world_config_check(const WorldConfig &c)
{
    if (cp_log_parse_level(c.log_level) < 0)
        return std::string("log_level: expected error|warn|info|debug, got '") + c.log_level + "'";
    if (c.export_dir[0] && c.replay_dir[0])
        return "--export and --replay exclude each other";
    if (!c.replay_dir[0] && !c.scenario[0])
        return "--scenario FILE is required";
    return "";
}

} // namespace cpw
