/* cp-obu: one vehicle's OBU daemon, helper or ego. A thin loop over the OBU
 * library: wait for LCM traffic until the next timer (absolute monotonic
 * time), stamp the time, dispatch, run the timers; stop on SIGINT/SIGTERM. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cp_config.h"
#include "cp_err.h"
#include "cp_log.h"
#include "cp_signal.h"
#include "cp_time.h"
#include "obu.h"

static obu_t obu;
static obu_frames_t frames;   /* tens of MB of frame buffers: static, never on the stack */

static void usage(FILE *out)
{
    fprintf(out, "usage: cp-obu --id N --role helper|ego [--config FILE] [--set KEY=VALUE]...\n"
                 "              [--lcm-url URL] [--print-config] [--help]\n\nsettings:\n");
    cp_config_print_help(obu_config_table, obu_config_table_len, out);
}

static obu_time_t now_pair(void)
{
    obu_time_t t = {cp_mono_now(), cp_wall_now()};
    return t;
}

int main(int argc, char **argv)
{
    static obu_config_t cfg;
    char err[256];
    long id = -1;
    int role = -1, print_cfg = 0;
    const char *url = NULL;
    if (cp_config_defaults(obu_config_table, obu_config_table_len, &cfg) != 0)
        return 1;
    /* Pass 1: the config file, so --set on the command line wins over it. */
    for (int i = 1; i < argc; i++)
        if (!strcmp(argv[i], "--config") && i + 1 < argc &&
            cp_config_load(obu_config_table, obu_config_table_len, &cfg, argv[++i], err, sizeof err) != 0) {
            fprintf(stderr, "cp-obu: %s\n", err);
            return 2;
        }
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int has_val = i + 1 < argc;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(a, "--id") && has_val) {
            char *end;
            id = strtol(argv[++i], &end, 10);
            if (*end || id < 0 || id > 1000000) {
                fprintf(stderr, "cp-obu: --id: '%s' is not a vehicle id (0..1000000)\n", argv[i]);
                return 2;
            }
        } else if (!strcmp(a, "--role") && has_val) {
            i++;
            role = !strcmp(argv[i], "ego") ? OBU_ROLE_EGO : !strcmp(argv[i], "helper") ? OBU_ROLE_HELPER : -2;
            if (role == -2) {
                fprintf(stderr, "cp-obu: --role: '%s' is not helper or ego\n", argv[i]);
                return 2;
            }
        } else if (!strcmp(a, "--config") && has_val) {
            i++;                                  /* loaded in pass 1 */
        } else if (!strcmp(a, "--set") && has_val) {
            if (cp_config_set_pair(obu_config_table, obu_config_table_len, &cfg, argv[++i], err, sizeof err)) {
                fprintf(stderr, "cp-obu: --set: %s\n", err);
                return 2;
            }
        } else if (!strcmp(a, "--lcm-url") && has_val) {
            url = argv[++i];
        } else if (!strcmp(a, "--print-config")) {
            print_cfg = 1;
        } else {
            fprintf(stderr, "cp-obu: unknown or incomplete option '%s' (see --help)\n", a);
            return 2;
        }
    }
    if (id < 0 || role < 0) {
        fprintf(stderr, "cp-obu: --id and --role are required (see --help)\n");
        return 2;
    }
    obu_resolved_t rs;
    if (obu_config_resolve(&cfg, &rs, err, sizeof err) != 0) {
        fprintf(stderr, "cp-obu: %s\n", err);
        return 2;
    }
    if (print_cfg) {
        cp_config_print(obu_config_table, obu_config_table_len, &cfg, stdout);
        return 0;
    }
    static char component[32];
    (void)snprintf(component, sizeof component, "cp-obu.%ld", id);
    cp_log_init(component, rs.log_level);
    if (cp_signal_install() != 0) {
        CP_ERROR(OBU_EV_START, "cannot install signal handlers");
        return 1;
    }
    lcm_t *lc = lcm_create(url);
    if (!lc) {
        CP_ERROR(OBU_EV_START, "lcm_create(%s) failed (multicast needs tools/netns.sh)", url ? url : "default");
        return 1;
    }
    int rc = obu_init(&obu, (int32_t)id, (obu_role_t)role, &cfg, lc, now_pair(), &frames);
    if (rc != CP_OK) {
        CP_ERROR(OBU_EV_START, "init failed: %s", cp_strerror(rc));
        lcm_destroy(lc);
        return 1;
    }
    struct pollfd pfd = {.fd = lcm_get_fileno(lc), .events = POLLIN, .revents = 0};
    int64_t lcm_errors = 0;
    while (!cp_stop_signal) {
        int64_t wake = obu_next_wakeup(&obu), now = cp_mono_now();
        int timeout_ms = wake <= now ? 0 : (int)((wake - now + CP_NS_PER_MS - 1) / CP_NS_PER_MS);
        if (timeout_ms > 1000)
            timeout_ms = 1000;
        int n = poll(&pfd, 1, timeout_ms);
        obu_set_time(&obu, now_pair());
        if (n > 0 && lcm_handle(lc) != 0)
            lcm_errors++;
        else if (n < 0 && errno != EINTR)
            lcm_errors++;
        obu_set_time(&obu, now_pair());
        obu_tick(&obu);
    }
    obu_log_counters(&obu, (int)cp_stop_signal, lcm_errors);
    obu_fini(&obu);
    lcm_destroy(lc);
    return 0;
}
