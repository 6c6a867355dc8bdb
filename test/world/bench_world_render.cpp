/* Render benchmark: camera frames per second at 640x480
 * with JPEG encoding, for 1 and 4 cameras rendered together (parallel over
 * cameras, as live mode does), on the paper_n10 preset with real sprites.
 * Prints the per-tick time distribution of one run; target 4 cameras at
 * 10 Hz (40 frames/s). usage: bench_world_render [ticks] */
#include "scenario.h"
#include "simulation.h"

#include "cp_time.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "world_test_util.h"

static double pct(std::vector<double> v, double p)
{
    std::sort(v.begin(), v.end());
    return v[(size_t)std::min((double)v.size() - 1, p * (double)(v.size() - 1) + 0.5)];
}

int main(int argc, char **argv)
{
    const int ticks = argc > 1 ? std::atoi(argv[1]) : 60;
    const char *src = std::getenv("CPOBU_SOURCE_DIR");
    std::string path = std::string(src ? src : ".") + "/tools/scenarios/paper_n10.json";
    cpw::SpriteSet spr;
    try {
        spr = cpw::load_sprites(cpw::default_sprite_dir());
    } catch (const std::exception &e) {
        std::fprintf(stderr, "bench: %s\n", e.what());
        return 1;
    }
    int failures = 0;
    for (int ncam : {1, 4}) {
        cpw::Scenario sc = cpw::load_scenario(path);
        int k = 0;
        for (auto &v : sc.vehicles) {
            v.has_camera = k < ncam;
            v.camera.enabled = v.has_camera;
            ++k;
        }
        cpw::Simulation sim(sc, spr, 1);
        std::vector<cpw::FrameRecord> frames;
        std::vector<double> ms, bytes;
        sim.render_cameras(frames); /* warm-up */
        cp_mono_ns_t t_all = cp_mono_now();
        for (int i = 0; i < ticks; ++i) {
            sim.step();
            cp_mono_ns_t t0 = cp_mono_now();
            sim.render_cameras(frames);
            ms.push_back((double)(cp_mono_now() - t0) / 1e6);
            for (const auto &f : frames)
                bytes.push_back((double)f.jpeg.size());
        }
        double total_s = (double)(cp_mono_now() - t_all) / 1e9;
        double fps = ncam * ticks / total_s;
        std::printf("bench_world_render: %d camera(s) 640x480 + JPEG q90, %d ticks: tick ms median %.2f p90 %.2f max "
                    "%.2f; %.1f frames/s (%.1f Hz per camera); JPEG median %.0f bytes\n",
                    ncam, ticks, pct(ms, 0.5), pct(ms, 0.9), pct(ms, 1.0), fps, fps / ncam, pct(bytes, 0.5));
        if (ncam == 4 && fps / ncam < 10)
            ++failures;
    }
    std::printf("bench_world_render: target 4 cameras at 10 Hz: %s\n", failures ? "MISSED" : "met");
    return 0;
}
