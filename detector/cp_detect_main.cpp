/* cp-detect: the ego's perception daemon. Thin main over DetectNode
 * (detect_node.h): arguments (cp_cli.h over the config table), LCM, the loop that
 * drains the bus without blocking while frames are pending and detects the
 * newest frame of each source, clean stop on SIGINT/SIGTERM. With several
 * vehicle ids one process hosts one node per vehicle on one LCM instance
 * (the bench's helpers sharing objects: one socket takes the multicast
 * traffic once instead of once per vehicle), stepped in turn. */
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/utils/logger.hpp>

#include "cp_cli.h"
#include "cp_config.h"
#include "cp_err.h"
#include "cp_lcm.h"
#include "cp_log.h"
#include "cp_service.h"
#include "cp_signal.h"
#include "cp_time.h"
#include "detect_config.h"
#include "detect_node.h"

namespace {

const cp_cli_opt_t kOpts[] = {
    {"--ego-id", nullptr, "N[,N...]", "the vehicle whose frames are detected (required); several ids: one node each, in one process"},
    {"--model", "model", "NAME|PATH", "the same as --set model=NAME|PATH"},
};

constexpr int kMaxNodes = CP_MAX_HELPERS;   /* vehicles one process perceives for */

struct Args {
    const cpd::DetectConfig *cfg;
    long ids[kMaxNodes] = {};
    int n_ids = 0;
    int level = -1;
};

int on_option(void *ctx, const char *, const char *v, char *err, std::size_t errlen)
{
    Args &a = *static_cast<Args *>(ctx);
    a.n_ids = 0;
    const char *p = v;
    for (;;) {
        char *end = nullptr;
        errno = 0;
        const long id = std::strtol(p, &end, 10);
        if (end == p || (*end && *end != ',') || errno || id < 0 || id > 1000000) {
            std::snprintf(err, errlen, "needs vehicle ids (0..1000000, comma-separated), got '%s'", v);
            return -1;
        }
        for (int k = 0; k < a.n_ids; ++k)
            if (a.ids[k] == id) {
                std::snprintf(err, errlen, "vehicle %ld named twice in '%s'", id, v);
                return -1;
            }
        if (a.n_ids >= kMaxNodes) {
            std::snprintf(err, errlen, "more than %d vehicle ids in '%s'", kMaxNodes, v);
            return -1;
        }
        a.ids[a.n_ids++] = id;
        if (!*end)
            return 0;
        p = end + 1;
    }
}

int check(void *ctx, char *err, std::size_t errlen)
{
    Args &a = *static_cast<Args *>(ctx);
    std::string e;
    if (a.n_ids == 0)
        e = "--ego-id is required";
    else if ((a.level = cpd::config_log_level(*a.cfg, e)) >= 0)
        return 0;
    std::snprintf(err, errlen, "%s", e.c_str());
    return -1;
}

void log_stats(const cpd::DetectNode &node, const char *when_one, bool several)
{
    char when_buf[64];
    const char *when = when_one;
    if (several) {   /* which vehicle's node, when one process hosts several */
        std::snprintf(when_buf, sizeof when_buf, "%s vehicle %d", when_one, node.ego_id());
        when = when_buf;
    }
    const cpd::DetectStats &s = node.stats();
    CP_INFO(cpd::EV_STATS,
            "%s: cam %lld helper %lld gt %lld | detected %lld (band %lld, whole %lld) dropped %lld bad_msg %lld "
            "bad_jpeg %lld too_large %lld bad_camera %lld detect_fail %lld sources_full %lld | fused %lld (helper "
            "frames not granted %lld) outputs %lld (no ego camera %lld, stale inputs %lld, late %lld > %lld ms, max age %.1f ms) published %lld "
            "publish_fail %lld eval_no_gt %lld | max wait %.1f ms, max latency %.1f ms | lost on the bus: cam %lld "
            "helper %lld gt %lld cycle %lld (numbering restarts %lld)",
            when, s.cam_msgs, s.helper_msgs, s.gt_msgs, s.frames_detected, s.band_frames, s.full_frames, s.dropped,
            s.bad_msgs, s.bad_jpeg, s.too_large, s.bad_camera, s.detect_fail, s.sources_full, s.fused_cycles,
            s.not_granted, s.fused_outputs, s.fuse_no_ego, s.stale_inputs, s.late_outputs, node.config().deadline_ms,
            s.max_output_age_ms, s.published, s.publish_fail, s.eval_no_gt, s.max_wait_ms,
            s.max_latency_ms, s.cam_lost, s.helper_lost, s.gt_lost, s.cycle_lost, s.seq_restarts);
    /* Object lists on a line of their own: one line holds at most 511
     * characters (cp_log.c), and the line above comes close to it with
     * large counts. */
    CP_INFO(cpd::EV_STATS,
            "%s: object lists: own frames skipped %lld, own lists %lld | received %lld, used %lld, bad %lld, "
            "old %lld, not granted %lld",
            when, s.own_skipped, s.own_lists, s.lists_msgs, s.lists_used, s.lists_bad, s.lists_old,
            s.lists_not_granted);
    /* Per source: frames detected / replaced while pending. */
    int ids[cpd::kMaxSources];
    long long det[cpd::kMaxSources], drop[cpd::kMaxSources];
    const int n = node.source_counts(ids, det, drop, cpd::kMaxSources);
    char line[1024];
    std::size_t off = 0;
    for (int k = 0; k < n && off < sizeof line; ++k) {
        const int w = std::snprintf(line + off, sizeof line - off, " %d:%lld/%lld", ids[k], det[k], drop[k]);
        if (w < 0)
            break;
        off += static_cast<std::size_t>(w);
    }
    CP_INFO(cpd::EV_STATS, "%s: per source detected/dropped:%s", when, n ? line : " none");
}

bool any_pending(cpd::DetectNode *const *nodes, int n)
{
    for (int k = 0; k < n; ++k)
        if (nodes[k]->pending())
            return true;
    return false;
}

/* Until a signal: returns 0, or 1 when LCM receiving failed. */
int run(cpd::DetectNode *const *nodes, int n_nodes, lcm_t *lc, const cpd::DetectConfig &cfg, cp_service_t &svc)
{
    const cp_mono_ns_t stats_period = static_cast<cp_mono_ns_t>(cfg.stats_every_s) * CP_NS_PER_S;
    cp_mono_ns_t next_stats = cp_mono_now() + stats_period;
    int rc = 0;
    while (!cp_stop_signal) {
        /* Take everything already queued, so each source's slot holds its
         * newest frame; wait (bounded) only when nothing is pending. */
        int got;
        int drained = 0;
        do {
            got = cp_lcm_handle_once(lc, any_pending(nodes, n_nodes) ? cp_mono_now()
                                                                     : cp_mono_now() + 100 * CP_NS_PER_MS);
            drained += got > 0;
        } while (got > 0 && drained < 256 && !cp_stop_signal);
        if (got < 0) {
            CP_ERROR(cpd::EV_STOP, "LCM receive failed: %s", cp_strerror(got));
            rc = 1;
            break;
        }
        for (int k = 0; k < n_nodes; ++k)   /* one forward each, then the bus again */
            (void)nodes[k]->step(cp_mono_now());
        cp_service_kick(&svc, cp_mono_now(), 1);   /* the loop came round: healthy */
        if (stats_period > 0 && cp_mono_now() >= next_stats) {
            for (int k = 0; k < n_nodes; ++k)
                log_stats(*nodes[k], "stats", n_nodes > 1);
            next_stats += stats_period;
        }
    }
    return rc;
}

} // namespace

int main(int argc, char **argv)
{
    /* OpenCV's own log lines would break the one-line error rule; its
     * failures reach us as exceptions and are reported there. */
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    cpd::DetectConfig cfg;
    cp_cli_t cli;
    if (!cpd::config_cli(cfg, "cp-detect", cli))
        return 1;
    Args args;
    args.cfg = &cfg;
    cli.synopsis = "--ego-id N[,N...] [options]";
    cli.about = "Detects pedestrians in CAM_<N> and HELPER_FRAME_<N>, fuses the object lists of HELPER_OBJECTS_<N>,\n"
                "publishes DETECTIONS_<N>, FUSED_<N>, OBJECTS_<N> (publish_objects) and EVAL_<N> when\n"
                "GT_<vehicle> is on the bus.";
    cli.opts = kOpts;
    cli.n_opts = sizeof kOpts / sizeof kOpts[0];
    cli.on_option = on_option;
    cli.check = check;
    cli.ctx = &args;
    const int prc = cp_cli_parse(&cli, argc, argv);
    if (prc != CP_CLI_RUN)
        return prc;
    cp_log_init("cp-detect", args.level);
    std::string e;

    lcm_t *lc = lcm_create(cfg.lcm_url[0] ? cfg.lcm_url : nullptr);
    if (!lc) {
        std::fprintf(stderr, "cp-detect: cannot create LCM instance (url '%s')\n", cfg.lcm_url);
        return 1;
    }
    std::vector<std::unique_ptr<cpd::DetectNode>> owned;
    cpd::DetectNode *nodes[kMaxNodes];
    for (int k = 0; k < args.n_ids; ++k) {
        owned.emplace_back(new cpd::DetectNode());
        nodes[k] = owned.back().get();
        if (nodes[k]->init(cfg, static_cast<int>(args.ids[k]), lc, e) < 0 || nodes[k]->subscribe(e) < 0) {
            std::fprintf(stderr, "cp-detect: vehicle %ld: %s\n", args.ids[k], e.c_str());
            owned.clear();
            lcm_destroy(lc);
            return 2;
        }
    }
    if (cp_signal_install() < 0) {
        std::fprintf(stderr, "cp-detect: cannot install signal handlers\n");
        lcm_destroy(lc);
        return 1;
    }
    for (int k = 0; k < args.n_ids; ++k)
        CP_INFO(cpd::EV_START, "ego %ld: detecting CAM_%ld and HELPER_FRAME_%ld", args.ids[k], args.ids[k],
                args.ids[k]);

    cp_service_t svc;
    cp_service_init(&svc, cp_mono_now());
    (void)cp_service_ready(&svc, "detecting");
    const int rc = run(nodes, args.n_ids, lc, cfg, svc);
    cp_service_stopping(&svc);
    for (int k = 0; k < args.n_ids; ++k)
        log_stats(*nodes[k], "final", args.n_ids > 1);
    CP_INFO(cpd::EV_STOP, "stopped (signal %d)", static_cast<int>(cp_stop_signal));
    owned.clear();   /* the nodes go before the LCM instance they subscribed on */
    lcm_destroy(lc);
    return rc;
}
