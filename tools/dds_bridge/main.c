/* cp-dds-bridge: carries chosen LCM channels over Cyclone DDS and back.
 * A thin main over bridge.h: config table + routes file, signals, loop
 * until SIGINT/SIGTERM, clean shutdown. See README.md for the routes file,
 * the channel <-> topic mapping and multi-host set-ups.
 *
 * usage: cp-dds-bridge [--config FILE] [--set key=value]... [--lcm-url URL] [--print-config] [--help]
 * (the runtime's one command line, cp_cli.h) */
#define _POSIX_C_SOURCE 200809L
#include <lcm/lcm.h>
#include <pthread.h>
#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bridge.h"
#include "cp_cli.h"
#include "cp_config.h"
#include "cp_err.h"
#include "cp_log.h"
#include "cp_signal.h"
#include "cp_time.h"

typedef struct {
    char routes[CP_CFG_STRING_MAX];
    char lcm_url[CP_CFG_STRING_MAX];
    char dds_config[CP_CFG_STRING_MAX];
    long long domain_id;
    char status_channel[CP_CFG_STRING_MAX];
    long long status_period_ms;
    char log_level[CP_CFG_STRING_MAX];
} bridge_cfg_t;

#define F(x) offsetof(bridge_cfg_t, x)
static const cp_cfg_entry_t table[] = {
    { "routes", CP_CFG_STRING, F(routes), 0, 0, "", "routes file ([route] blocks, README.md); required" },
    { "lcm_url", CP_CFG_STRING, F(lcm_url), 0, 0, "", "LCM URL; empty = $LCM_DEFAULT_URL or LCM's default" },
    { "dds_config", CP_CFG_STRING, F(dds_config), 0, 0, "",
      "Cyclone DDS XML file for this domain; empty = $CYCLONEDDS_URI" },
    { "domain_id", CP_CFG_INT, F(domain_id), 0, 232, "0", "DDS domain id (ROS_DOMAIN_ID)" },
    { "status_channel", CP_CFG_STRING, F(status_channel), 0, 0, "BRIDGE_STATUS",
      "LCM channel of cp_bridge_status_t; empty = none" },
    { "status_period_ms", CP_CFG_INT, F(status_period_ms), 100, 60000, "1000", "status report period (ms)" },
    { "log_level", CP_CFG_STRING, F(log_level), 0, 0, "info", "error, warn, info or debug" },
};
#undef F
#define N_TABLE (sizeof table / sizeof table[0])

static cpb_bridge_t bridge; /* ~600 kB of fixed storage */

typedef struct {
    bridge_cfg_t *cfg;
    cpb_routes_t *routes;
} args_t;

/* The settings together, and the routes file loaded (before --print-config). */
static int check(void *ctx, char *err, size_t errlen)
{
    const args_t *a = ctx;
    const bridge_cfg_t *cfg = a->cfg;
    if (cp_log_parse_level(cfg->log_level) < 0)
        (void)snprintf(err, errlen, "log_level: '%s' is not error, warn, info or debug", cfg->log_level);
    else if (cfg->routes[0] == '\0')
        (void)snprintf(err, errlen, "routes: no routes file given (--set routes=FILE)");
    else if (cfg->status_channel[0] && cpb_channel_valid(cfg->status_channel))
        (void)snprintf(err, errlen, "status_channel: '%s' is not a plain LCM channel name", cfg->status_channel);
    else
        return cpb_routes_load(a->routes, cfg->routes, err, errlen) == CP_OK ? 0 : -1;
    return -1;
}

static void print_routes(void *ctx, FILE *out)
{
    const cpb_routes_t *routes = ((const args_t *)ctx)->routes;
    for (int i = 0; i < routes->n; i++)
        (void)fprintf(out, "route %s %s %s %s %s history=%d deadline_ms=%lld\n", routes->r[i].channel,
                      routes->r[i].topic, routes->r[i].type->name, cpb_dir_name(routes->r[i].dir),
                      routes->r[i].reliable ? "reliable" : "best_effort", routes->r[i].history,
                      routes->r[i].deadline_ms);
}

static int parse_args(int argc, char **argv, bridge_cfg_t *cfg, cpb_routes_t *routes)
{
    static args_t a;
    a.cfg = cfg;
    a.routes = routes;
    if (cp_config_defaults(table, N_TABLE, cfg) != CP_OK)
        return 2;
    cp_cli_t cli = {.prog = "cp-dds-bridge", .synopsis = "[options]",
                    .about = "Carries LCM channels over Cyclone DDS (routes file: tools/dds_bridge/README.md).",
                    .table = table, .n_table = N_TABLE, .cfg = cfg, .check = check, .print_more = print_routes,
                    .ctx = &a};
    return cp_cli_parse(&cli, argc, argv);
}

int main(int argc, char **argv)
{
    static bridge_cfg_t cfg;
    static cpb_routes_t routes;
    int rc = parse_args(argc, argv, &cfg, &routes);
    if (rc != CP_CLI_RUN)
        return rc;
    cp_log_init("cp-dds-bridge", cp_log_parse_level(cfg.log_level));
    if (cp_signal_install() != 0) {
        CP_ERROR(CPB_EV_START, "cannot install signal handlers");
        return 1;
    }
    /* Cyclone's and LCM's threads inherit a mask that blocks SIGINT/SIGTERM,
     * so the signal interrupts this thread's select() at once. */
    sigset_t stopsigs, old;
    (void)sigemptyset(&stopsigs);
    (void)sigaddset(&stopsigs, SIGINT);
    (void)sigaddset(&stopsigs, SIGTERM);
    (void)pthread_sigmask(SIG_BLOCK, &stopsigs, &old);

    lcm_t *lc = lcm_create(cfg.lcm_url[0] ? cfg.lcm_url : NULL);
    dds_entity_t domain = 0, pp = 0;
    int exit_code = 1;
    if (!lc) {
        CP_ERROR(CPB_EV_START, "lcm_create(%s) failed", cfg.lcm_url[0] ? cfg.lcm_url : "default");
        goto out;
    }
    const dds_domainid_t did = (dds_domainid_t)cfg.domain_id;
    if (cfg.dds_config[0]) {
        char uri[CP_CFG_STRING_MAX + 8];
        (void)snprintf(uri, sizeof uri, "file://%s", cfg.dds_config);
        domain = dds_create_domain(did, uri);
        if (domain < 0) {
            CP_ERROR(CPB_EV_START, "dds_config %s: %s", cfg.dds_config, dds_strretcode(domain));
            goto out;
        }
    }
    pp = dds_create_participant(did, NULL, NULL);
    if (pp < 0) {
        CP_ERROR(CPB_EV_START, "dds_create_participant(domain %u): %s", (unsigned)did, dds_strretcode(pp));
        goto out;
    }
    if (cpb_bridge_init(&bridge, &routes, lc, pp, cfg.status_channel,
                        cfg.status_period_ms * CP_NS_PER_MS, cp_mono_now()) != CP_OK)
        goto out;
    (void)pthread_sigmask(SIG_SETMASK, &old, NULL);
    CP_INFO(CPB_EV_START, "running: %d route(s), domain %u, status on %s", routes.n, (unsigned)did,
            cfg.status_channel[0] ? cfg.status_channel : "(none)");
    exit_code = 0;
    while (!cp_stop_signal) {
        rc = cpb_bridge_step(&bridge, cp_mono_now(), cpb_bridge_next_tick(&bridge), &cp_stop_signal);
        if (rc < 0) {
            CP_ERROR(CPB_EV_STOP, "LCM handling failed: %s", cp_strerror(rc));
            exit_code = 1;
            break;
        }
        (void)cpb_bridge_tick(&bridge, cp_mono_now(), cp_wall_now());
    }
    const cpb_counters_t *c = &bridge.cnt;
    CP_INFO(CPB_EV_STOP,
            "stopping (signal %d): lcm_to_dds=%lld dds_to_lcm=%lld dropped=%lld conversion_errors=%lld "
            "deadline_missed=%lld loops_suppressed=%lld",
            (int)cp_stop_signal, (long long)c->lcm_to_dds, (long long)c->dds_to_lcm,
            (long long)c->dropped, (long long)c->conversion_errors, (long long)c->deadline_missed,
            (long long)c->loops_suppressed);
    cpb_bridge_fini(&bridge);
out:
    if (pp > 0)
        (void)dds_delete(pp);
    if (domain > 0)
        (void)dds_delete(domain);
    if (lc)
        lcm_destroy(lc);
    return exit_code;
}
