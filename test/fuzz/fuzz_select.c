/* The selection instance JSON reader and, for every instance it accepts,
 * the solver: the GA and the exact selection with the exact allocation, and
 * the greedy baseline (the exact one up to 24 vehicles, to keep the loop fast). A solved instance must give a selection of at most M
 * distinct ids with finite objectives. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_util.h"
#include "instance_json.h"
#include "select.h"

static sel_instance_t inst;
static sel_workspace_t ws;
static char text[SEL_JSON_MAX_BYTES + 1];

static void check(const sel_result_t *res)
{
    FZ_CHECK(res->n_selected >= 0 && res->n_selected <= SEL_MAX_SELECT);
    FZ_CHECK(isfinite(res->F1) && isfinite(res->F2) && isfinite(res->F));
    for (int i = 0; i < res->n_selected; i++)
        for (int j = i + 1; j < res->n_selected; j++)
            FZ_CHECK(res->selected[i] != res->selected[j]);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[256];
    if (size > SEL_JSON_MAX_BYTES)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    if (sel_instance_from_json(text, &inst, err, sizeof err) != 0)
        return 0;
    static const sel_algo_t algos[] = {SEL_ALGO_GA, SEL_ALGO_EXACT, SEL_ALGO_GREEDY};
    for (size_t a = 0; a < sizeof algos / sizeof algos[0]; a++) {
        if (algos[a] == SEL_ALGO_EXACT && inst.n_vehicles > 24)
            continue;   /* enumeration is bounded (SEL_ENUM_LIMIT), but slow for a fuzz loop */
        sel_params_t p;
        sel_params_defaults(&p);
        p.algo = algos[a];
        p.generations = 20;
        sel_result_t res;
        if (sel_solve(&inst, &p, &ws, &res) == 0)
            check(&res);
    }
    return 0;
}
