/* cp-detect: the ego's perception daemon (issue 5 item 4). Thin main over
 * DetectNode (detect_node.h): arguments and config table, LCM, the loop that
 * drains the bus without blocking while frames are pending and detects the
 * newest frame of each source, clean stop on SIGINT/SIGTERM. */
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/core/utils/logger.hpp>

#include "cp_config.h"
#include "cp_err.h"
#include "cp_lcm.h"
#include "cp_log.h"
#include "cp_signal.h"
#include "cp_time.h"
#include "detect_config.h"
#include "detect_node.h"

namespace {

const char *kUsage =
    "usage: cp-detect --ego-id N [--model NAME|PATH] [--config FILE] [--set k=v]... [--help]\n"
    "Detects pedestrians in CAM_<N> and HELPER_FRAME_<N>, publishes DETECTIONS_<N>, FUSED_<N>,\n"
    "and EVAL_<N> when GT_<vehicle> is on the bus. Settings (--set key=value or a config file):\n";

int usage(const std::string &msg)
{
    std::fprintf(stderr, "cp-detect: %s (see --help)\n", msg.c_str());
    return 2;
}

void log_stats(const cpd::DetectStats &s, const char *when)
{
    CP_INFO(cpd::EV_STATS,
            "%s: cam %lld helper %lld gt %lld | detected %lld dropped %lld bad_msg %lld bad_jpeg %lld too_large %lld "
            "bad_camera %lld detect_fail %lld sources_full %lld | fused %lld published %lld publish_fail %lld "
            "eval_no_gt %lld | max wait %.1f ms, max latency %.1f ms",
            when, s.cam_msgs, s.helper_msgs, s.gt_msgs, s.frames_detected, s.dropped, s.bad_msgs, s.bad_jpeg, s.too_large,
            s.bad_camera, s.detect_fail, s.sources_full, s.fused_cycles, s.published, s.publish_fail, s.eval_no_gt,
            s.max_wait_ms, s.max_latency_ms);
}

} // namespace

int main(int argc, char **argv)
{
    /* OpenCV's own log lines would break the one-line error rule; its
     * failures reach us as exceptions and are reported there. */
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    std::size_t ntab;
    const cp_cfg_entry_t *tab = cpd::detect_config_table(&ntab);
    cpd::DetectConfig cfg;
    if (cp_config_defaults(tab, ntab, &cfg) < 0)
        return 1;
    long ego = -1;
    cpd::ConfigArgs cargs;
    std::string e;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!std::strcmp(a, "-h") || !std::strcmp(a, "--help")) {
            std::fputs(kUsage, stdout);
            cp_config_print_help(tab, ntab, stdout);
            return 0;
        }
        if (i + 1 >= argc)
            return usage(std::string("option '") + a + "' needs a value");
        const char *v = argv[++i];
        if (!std::strcmp(a, "--ego-id")) {
            char *end = nullptr;
            errno = 0;
            ego = std::strtol(v, &end, 10);
            if (end == v || *end || errno || ego < 0 || ego > 1000000)
                return usage(std::string("--ego-id needs a vehicle id (0..1000000), got '") + v + "'");
        } else {
            const int taken = cpd::config_option(cfg, cargs, a, v, e);
            if (taken < 0) {
                std::fprintf(stderr, "cp-detect: %s\n", e.c_str());
                return 2;
            }
            if (taken == 0)
                return usage(std::string("unknown option '") + a + "'");
        }
    }
    if (cpd::config_finish(cfg, cargs, e) < 0) {
        std::fprintf(stderr, "cp-detect: %s\n", e.c_str());
        return 2;
    }
    if (ego < 0)
        return usage("--ego-id is required");
    const int level = cp_log_parse_level(cfg.log_level);
    if (level < 0)
        return usage(std::string("log_level '") + cfg.log_level + "' is not error, warn, info or debug");
    cp_log_init("cp-detect", level);

    lcm_t *lc = lcm_create(cfg.lcm_url[0] ? cfg.lcm_url : nullptr);
    if (!lc) {
        std::fprintf(stderr, "cp-detect: cannot create LCM instance (url '%s')\n", cfg.lcm_url);
        return 1;
    }
    cpd::DetectNode node;
    if (node.init(cfg, static_cast<int>(ego), lc, e) < 0 || node.subscribe(e) < 0) {
        std::fprintf(stderr, "cp-detect: %s\n", e.c_str());
        lcm_destroy(lc);
        return 2;
    }
    if (cp_signal_install() < 0) {
        std::fprintf(stderr, "cp-detect: cannot install signal handlers\n");
        lcm_destroy(lc);
        return 1;
    }
    CP_INFO(cpd::EV_START, "ego %ld: detecting CAM_%ld and HELPER_FRAME_%ld", ego, ego, ego);

    const cp_mono_ns_t stats_period = static_cast<cp_mono_ns_t>(cfg.stats_every_s) * CP_NS_PER_S;
    cp_mono_ns_t next_stats = cp_mono_now() + stats_period;
    int rc = 0;
    while (!cp_stop_signal) {
        /* Take everything already queued, so each source's slot holds its
         * newest frame; wait (bounded) only when nothing is pending. */
        int got;
        int drained = 0;
        do {
            got = cp_lcm_handle_once(lc, node.pending() ? cp_mono_now() : cp_mono_now() + 100 * CP_NS_PER_MS);
            drained += got > 0;
        } while (got > 0 && drained < 256 && !cp_stop_signal);
        if (got < 0) {
            CP_ERROR(cpd::EV_STOP, "LCM receive failed: %s", cp_strerror(got));
            rc = 1;
            break;
        }
        (void)node.step(cp_mono_now());
        if (stats_period > 0 && cp_mono_now() >= next_stats) {
            log_stats(node.stats(), "stats");
            next_stats += stats_period;
        }
    }
    log_stats(node.stats(), "final");
    CP_INFO(cpd::EV_STOP, "stopped (signal %d)", static_cast<int>(cp_stop_signal));
    lcm_destroy(lc);
    return rc;
}
