/* cp-world: scenario-driven multi-vehicle camera simulator.
 *   cp-world --scenario FILE [--live] [--seed S] [--duration S] [--realtime-factor F]
 *   cp-world --scenario FILE --export DIR [--frames N] [--seed S]
 *   cp-world --replay DIR [--duration S] [--realtime-factor F]
 * Thin main over the cp_world library: parse (cp_cli.h over world_config.h),
 * load, run, report. */
#include "dataset.h"
#include "live.h"
#include "scenario.h"
#include "simulation.h"
#include "sprites.h"

#include "cp_cli.h"
#include "cp_log.h"
#include "cp_signal.h"
#include "world_config.h"
#include "world_events.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

namespace {

const cp_cli_opt_t kOpts[] = {
    {"--scenario", "scenario", "FILE", "scenario JSON (format in tools/world/README.md)"},
    {"--live", nullptr, nullptr, "publish on LCM in real time (the default mode)"},
    {"--export", "export_dir", "DIR", "write a dataset folder as fast as possible"},
    {"--replay", "replay_dir", "DIR", "publish a dataset folder on LCM"},
    {"--frames", "frames", "N", "export: frames per camera (default: the scenario's duration)"},
    {"--seed", "seed", "S", "override the scenario's seed (sensor noise)"},
    {"--duration", "duration_s", "S", "scenario seconds to run (default: the scenario's / dataset's)"},
    {"--realtime-factor", "realtime_factor", "F", "wall speed vs scenario time, 0 = as fast as possible"},
    {"--sprites", "sprites", "DIR", "pedestrian sprites (default $CPOBU_HOME/world/sprites)"},
    {"--lcm", "lcm_url", "URL", "the same as --lcm-url"},
    {"--log-level", "log_level", "L", "error|warn|info|debug (default info)"},
};

int on_live(void *, const char *, const char *, char *, std::size_t) { return 0; }   /* the default mode */

int check(void *ctx, char *err, std::size_t errlen)
{
    const std::string why = cpw::world_config_check(*static_cast<cpw::WorldConfig *>(ctx));
    std::snprintf(err, errlen, "%s", why.c_str());
    return why.empty() ? 0 : -1;
}

} // namespace

int main(int argc, char **argv)
{
    std::size_t ntab;
    const cp_cfg_entry_t *tab = cpw::world_config_table(&ntab);
    cpw::WorldConfig cfg;
    if (cp_config_defaults(tab, ntab, &cfg) != 0)
        return 1;
    cp_cli_t cli = {};
    cli.prog = "cp-world";
    cli.synopsis = "--scenario FILE [--live | --export DIR] [options]\n       cp-world --replay DIR [options]";
    cli.about = "Scenario-driven multi-vehicle camera simulator (tools/world/README.md).";
    cli.table = tab;
    cli.n_table = ntab;
    cli.cfg = &cfg;
    cli.opts = kOpts;
    cli.n_opts = sizeof kOpts / sizeof kOpts[0];
    cli.on_option = on_live;
    cli.check = check;
    cli.ctx = &cfg;
    const int prc = cp_cli_parse(&cli, argc, argv);
    if (prc != CP_CLI_RUN)
        return prc;
    cp_log_init("cp-world", cp_log_parse_level(cfg.log_level));
    const std::string scenario = cfg.scenario, export_dir = cfg.export_dir, replay_dir = cfg.replay_dir,
                      url = cfg.lcm_url, sprites = cfg.sprites[0] ? cfg.sprites : cpw::default_sprite_dir();
    const long frames = static_cast<long>(cfg.frames);
    cpw::RunOptions opt;
    opt.duration_s = cfg.duration_s;
    opt.realtime_factor = cfg.realtime_factor;
    opt.low_camera_hz = cfg.low_camera_hz;
    cp_service_t svc;
    cp_service_init(&svc, cp_mono_now());
    opt.service = &svc;
    if (cp_signal_install() != 0) {
        std::fprintf(stderr, "cp-world: cannot install signal handlers\n");
        return 1;
    }
    try {
        if (!replay_dir.empty()) {
            cpw::Dataset ds = cpw::load_dataset(replay_dir);
            lcm_t *lc = lcm_create(url.empty() ? nullptr : url.c_str());
            if (!lc) {
                std::fprintf(stderr, "cp-world: cannot create LCM (%s)\n", url.empty() ? "default" : url.c_str());
                return 1;
            }
            CP_INFO(cpw::EV_REPLAY_START, "replay %s: %ld ticks at %g Hz", replay_dir.c_str(), ds.ticks, ds.rate_hz);
            cpw::RunStats st;
            (void)cp_service_ready(&svc, "replaying");
            int rc = cpw::run_replay(ds, lc, opt, &cp_stop_signal, &st);
            cp_service_stopping(&svc);
            CP_INFO(cpw::EV_REPLAY_DONE, "replay done: ticks %ld camera_ticks %ld frames %llu truths %llu states %llu slips %lld "
                         "max_late_ms %.3f errors %llu%s",
                    st.ticks, st.camera_ticks, (unsigned long long)st.pub.frames,
                    (unsigned long long)st.pub.truths, (unsigned long long)st.pub.states, (long long)st.slips,
                    (double)st.max_late_ns / 1e6, (unsigned long long)st.pub.errors, st.stopped ? " (signal)" : "");
            lcm_destroy(lc);
            return rc == 0 ? 0 : 1;
        }
        cpw::Scenario sc;
        try {
            sc = cpw::load_scenario(scenario);
        } catch (const cpw::ScenarioError &e) {
            std::fprintf(stderr, "cp-world: %s\n", e.what());
            return 2;
        }
        const unsigned long long seed = cfg.seed >= 0 ? static_cast<unsigned long long>(cfg.seed) : sc.seed;
        cpw::SpriteSet spr = cpw::load_sprites(sprites);
        CP_INFO(cpw::EV_SCENARIO, "scenario %s: %zu vehicles, %zu pedestrians, seed %llu, %zu sprites", sc.name.c_str(),
                sc.vehicles.size(), sc.pedestrians.size(), seed, spr.sprites.size());
        cpw::Simulation sim(sc, spr, seed);
        if (!export_dir.empty()) {
            if (sim.cameras().empty()) {
                std::fprintf(stderr, "cp-world: %s: vehicles: no vehicle has a camera, nothing to export\n",
                             scenario.c_str());
                return 2;
            }
            long ticks = cpw::run_export(sim, sc, export_dir, frames);
            CP_INFO(cpw::EV_EXPORTED, "exported %s: %ld ticks, %zu cameras", export_dir.c_str(), ticks, sim.cameras().size());
            return 0;
        }
        lcm_t *lc = lcm_create(url.empty() ? nullptr : url.c_str());
        if (!lc) {
            std::fprintf(stderr, "cp-world: cannot create LCM (%s)\n", url.empty() ? "default" : url.c_str());
            return 1;
        }
        cpw::RunStats st;
        (void)cp_service_ready(&svc, "live");
        int rc = cpw::run_live(sim, lc, opt, &cp_stop_signal, &st);
        cp_service_stopping(&svc);
        CP_INFO(cpw::EV_LIVE_DONE, "live done: ticks %ld camera_ticks %ld frames %llu truths %llu states %llu slips %lld "
                     "max_late_ms %.3f render_ms_mean %.1f render_ms_max %.1f errors %llu%s",
                st.ticks, st.camera_ticks, (unsigned long long)st.pub.frames, (unsigned long long)st.pub.truths,
                (unsigned long long)st.pub.states, (long long)st.slips, (double)st.max_late_ns / 1e6,
                st.camera_ticks ? st.render_ms_sum / (double)st.camera_ticks : 0.0, st.render_ms_max,
                (unsigned long long)st.pub.errors, st.stopped ? " (signal)" : "");
        lcm_destroy(lc);
        return rc == 0 ? 0 : 1;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "cp-world: %s\n", e.what());
        return 1;
    }
}
