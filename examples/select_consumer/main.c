/* select_consumer: solves one helper-selection instance with the installed
 * cpobu selector, by the GA and by the exact solver, and prints both
 * choices. usage: select_consumer INSTANCE.json */
#include <stdio.h>

#include "instance_json.h"
#include "select.h"

static sel_workspace_t ws;   /* tens of kB: static, the library's own rule */

static int solve(const sel_instance_t *inst, sel_algo_t algo, sel_result_t *res)
{
    sel_params_t p;
    sel_params_defaults(&p);
    p.algo = algo;
    return sel_solve(inst, &p, &ws, res);
}

static void print(const char *name, const sel_result_t *r)
{
    printf("%s: F=%.6f helpers", name, r->F);
    for (int k = 0; k < r->n_selected; k++)
        printf(" %d:%d", r->selected[k], r->slots[k]);
    printf("\n");
}

int main(int argc, char **argv)
{
    static sel_instance_t inst;
    char err[256];
    if (argc != 2) {
        fprintf(stderr, "usage: select_consumer INSTANCE.json\n");
        return 2;
    }
    if (sel_instance_load(argv[1], &inst, err, sizeof err) != 0) {
        fprintf(stderr, "select_consumer: %s\n", err);
        return 2;
    }
    sel_result_t ga, exact;
    if (solve(&inst, SEL_ALGO_GA, &ga) != 0 || solve(&inst, SEL_ALGO_EXACT, &exact) != 0) {
        fprintf(stderr, "select_consumer: solve failed\n");
        return 1;
    }
    print("ga", &ga);
    print("exact", &exact);
    return 0;
}
