/* cp-world: scenario-driven multi-vehicle camera simulator (issue 6).
 *   cp-world --scenario FILE [--live] [--seed S] [--duration S] [--realtime-factor F]
 *   cp-world --scenario FILE --export DIR [--frames N] [--seed S]
 *   cp-world --replay DIR [--duration S] [--realtime-factor F]
 * Thin main over the cp_world library: parse, load, run, report. */
#include "dataset.h"
#include "live.h"
#include "scenario.h"
#include "simulation.h"
#include "sprites.h"

#include "cp_log.h"
#include "cp_signal.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

namespace {

void usage(std::FILE *f)
{
    std::fprintf(f,
                 "usage: cp-world --scenario FILE [--live] [--seed S] [--duration S] [--realtime-factor F]\n"
                 "       cp-world --scenario FILE --export DIR [--frames N] [--seed S]\n"
                 "       cp-world --replay DIR [--duration S] [--realtime-factor F]\n"
                 "options:\n"
                 "  --scenario FILE       scenario JSON (format in tools/world/README.md)\n"
                 "  --live                publish on LCM in real time (the default mode)\n"
                 "  --export DIR          write a dataset folder as fast as possible\n"
                 "  --replay DIR          publish a dataset folder on LCM\n"
                 "  --frames N            export: frames per camera (default: the scenario's duration)\n"
                 "  --seed S              override the scenario's seed (sensor noise)\n"
                 "  --duration S          scenario seconds to run (default: the scenario's / dataset's)\n"
                 "  --realtime-factor F   wall speed vs scenario time, 0 = as fast as possible (default 1)\n"
                 "  --sprites DIR         pedestrian sprites (default $CPOBU_HOME/world/sprites)\n"
                 "  --lcm URL             LCM provider (default: LCM_DEFAULT_URL or udpm)\n"
                 "  --log-level L         error|warn|info|debug (default info)\n");
}

[[noreturn]] void die_usage(const std::string &msg)
{
    std::fprintf(stderr, "cp-world: %s (see --help)\n", msg.c_str());
    std::exit(2);
}

double parse_double(const char *opt, const char *v, double lo, double hi)
{
    char *end = nullptr;
    errno = 0;
    double d = std::strtod(v, &end);
    if (errno || end == v || *end || !(d >= lo && d <= hi))
        die_usage(std::string(opt) + ": expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "], got '" + v + "'");
    return d;
}

unsigned long long parse_u64(const char *opt, const char *v)
{
    char *end = nullptr;
    errno = 0;
    unsigned long long x = std::strtoull(v, &end, 0);
    if (errno || end == v || *end || v[0] == '-')
        die_usage(std::string(opt) + ": expected a non-negative integer, got '" + v + "'");
    return x;
}

} // namespace

int main(int argc, char **argv)
{
    std::string scenario, export_dir, replay_dir, sprites = cpw::default_sprite_dir(), url, level = "info";
    long frames = 0;
    bool have_seed = false;
    unsigned long long seed = 0;
    cpw::RunOptions opt;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto val = [&]() -> const char * {
            if (i + 1 >= argc)
                die_usage(a + " needs a value");
            return argv[++i];
        };
        if (a == "-h" || a == "--help") {
            usage(stdout);
            return 0;
        } else if (a == "--scenario")
            scenario = val();
        else if (a == "--live")
            ;
        else if (a == "--export")
            export_dir = val();
        else if (a == "--replay")
            replay_dir = val();
        else if (a == "--frames")
            frames = (long)parse_double("--frames", val(), 1, 1e7);
        else if (a == "--seed") {
            seed = parse_u64("--seed", val());
            have_seed = true;
        } else if (a == "--duration")
            opt.duration_s = parse_double("--duration", val(), 0, 1e7);
        else if (a == "--realtime-factor")
            opt.realtime_factor = parse_double("--realtime-factor", val(), 0, 1000);
        else if (a == "--sprites")
            sprites = val();
        else if (a == "--lcm")
            url = val();
        else if (a == "--log-level")
            level = val();
        else
            die_usage("unknown option '" + a + "'");
    }
    int lv = cp_log_parse_level(level.c_str());
    if (lv < 0)
        die_usage("--log-level: expected error|warn|info|debug, got '" + level + "'");
    cp_log_init("cp-world", lv);
    if (!export_dir.empty() && !replay_dir.empty())
        die_usage("--export and --replay exclude each other");
    if (replay_dir.empty() && scenario.empty())
        die_usage("--scenario FILE is required");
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
            CP_INFO(600, "replay %s: %ld ticks at %g Hz", replay_dir.c_str(), ds.ticks, ds.rate_hz);
            cpw::RunStats st;
            int rc = cpw::run_replay(ds, lc, opt, &cp_stop_signal, &st);
            CP_INFO(602, "replay done: ticks %ld camera_ticks %ld frames %llu truths %llu states %llu slips %lld "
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
        if (!have_seed)
            seed = sc.seed;
        cpw::SpriteSet spr = cpw::load_sprites(sprites);
        CP_INFO(603, "scenario %s: %zu vehicles, %zu pedestrians, seed %llu, %zu sprites", sc.name.c_str(),
                sc.vehicles.size(), sc.pedestrians.size(), seed, spr.sprites.size());
        cpw::Simulation sim(sc, spr, seed);
        if (!export_dir.empty()) {
            if (sim.cameras().empty()) {
                std::fprintf(stderr, "cp-world: %s: vehicles: no vehicle has a camera, nothing to export\n",
                             scenario.c_str());
                return 2;
            }
            long ticks = cpw::run_export(sim, sc, export_dir, frames);
            CP_INFO(604, "exported %s: %ld ticks, %zu cameras", export_dir.c_str(), ticks, sim.cameras().size());
            return 0;
        }
        lcm_t *lc = lcm_create(url.empty() ? nullptr : url.c_str());
        if (!lc) {
            std::fprintf(stderr, "cp-world: cannot create LCM (%s)\n", url.empty() ? "default" : url.c_str());
            return 1;
        }
        cpw::RunStats st;
        int rc = cpw::run_live(sim, lc, opt, &cp_stop_signal, &st);
        CP_INFO(605, "live done: ticks %ld camera_ticks %ld frames %llu truths %llu states %llu slips %lld "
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
