/* The DDS bridge's routes reader on arbitrary text; every accepted route
 * must name a valid topic and channel and a known direction. */
#define _GNU_SOURCE   /* fmemopen */
#include <stdint.h>
#include <stdio.h>

#include "fuzz_util.h"
#include "routes.h"

static cpb_routes_t rt;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[256];
    if (size == 0)
        return 0;
    FILE *f = fmemopen((void *)(uintptr_t)data, size, "r");
    if (!f)
        return 0;
    int rc = cpb_routes_parse(&rt, f, "fuzz", err, sizeof err);
    fclose(f);
    if (rc != 0)
        return 0;
    FZ_CHECK(rt.n >= 0 && rt.n <= CPB_MAX_ROUTES);
    for (int i = 0; i < rt.n; i++) {
        FZ_CHECK(cpb_topic_valid(rt.r[i].topic) == 0);
        FZ_CHECK(cpb_channel_valid(rt.r[i].channel) == 0);
        FZ_CHECK(cpb_dir_name(rt.r[i].dir) != NULL);
    }
    return 0;
}
