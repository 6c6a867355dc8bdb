#define _POSIX_C_SOURCE 200809L
#include "instance_dump.h"

#include <stdio.h>

#include "cp_err.h"

int instance_dump(const char *dir, int64_t cycle, const sel_instance_t *in, const sel_params_t *p,
                  const sel_result_t *solver, const sel_result_t *taken, int kept)
{
    char path[512];
    (void)snprintf(path, sizeof path, "%s/cycle_%lld.json", dir, (long long)cycle);
    FILE *f = fopen(path, "w");
    if (!f)
        return CP_ERR_IO;
    fprintf(f, "{\"M\": %d, \"visibility_m\": %.17g, \"decay_per_m\": %.17g, \"coverage\": \"%s\",\n",
            in->M, in->visibility_m, in->decay_per_m, in->coverage == SEL_COVERAGE_SUM ? "sum" : "union");
    fprintf(f, " \"channel_aware\": %s, \"max_delay_ms\": %.17g,\n", in->channel_aware ? "true" : "false",
            in->max_delay_ms);
    fprintf(f, " \"camera\": {\"exposure_s\": %.17g, \"focal_m\": %.17g, \"pixel_m\": %.17g, \"depth_m\": %.17g},\n",
            in->camera.exposure_s, in->camera.focal_m, in->camera.pixel_m, in->camera.depth_m);
    fprintf(f, " \"weights\": {\"coverage\": %.17g, \"blur\": %.17g, \"throughput\": %.17g, \"energy\": %.17g},\n",
            in->weights.coverage, in->weights.blur, in->weights.throughput, in->weights.energy);
    fprintf(f, " \"blur_ref_speed_mps\": %.17g, \"ego\": {\"lane\": %d, \"speed_mps\": %.17g},\n",
            in->blur_ref_speed_mps, in->ego_lane, in->ego_speed_mps);
    fprintf(f, " \"rb\": {\"slots\": %d, \"slot_bits\": %.17g, \"slot_s\": %.17g, \"period_s\": %.17g},\n",
            in->rb.slots, in->rb.slot_bits, in->rb.slot_s, in->rb.period_s);
    fprintf(f, " \"vehicles\": [");
    for (int i = 0; i < in->n_vehicles; i++) {
        const sel_vehicle_t *v = &in->vehicles[i];
        fprintf(f, "%s\n  {\"id\": %d, \"x\": %.17g, \"y\": %.17g, \"lane\": %d, \"speed_mps\": %.17g, "
                   "\"beta\": %.17g, \"mean_delay_ms\": %.17g, \"tx_power_dbm\": %.17g, "
                   "\"demand_bits\": %.17g, \"candidate\": %s",
                i ? "," : "", v->id, v->x, v->y, v->lane, v->speed_mps, v->beta, v->mean_delay_ms,
                v->tx_power_dbm, v->demand_bits, v->candidate ? "true" : "false");
        if (v->has_visibility)
            fprintf(f, ", \"visibility_m\": %.17g", v->visibility_m);
        fprintf(f, "}");
    }
    fprintf(f, "]}\n");
    int bad = ferror(f);
    bad |= fclose(f);
    if (bad)
        return CP_ERR_IO;

    (void)snprintf(path, sizeof path, "%s/cycle_%lld.decision.json", dir, (long long)cycle);
    f = fopen(path, "w");
    if (!f)
        return CP_ERR_IO;
    fprintf(f, "{\"algo\": \"%s\", \"alloc\": \"%s\", \"seed\": %llu, \"pop\": %d, \"generations\": %d, "
               "\"stall_generations\": %d, \"deadline_hit\": %s, \"kept_previous\": %s,\n",
            sel_algo_name(p->algo), sel_alloc_name(p->alloc), (unsigned long long)p->seed, p->pop,
            p->generations, p->stall_generations, solver->deadline_hit ? "true" : "false", kept ? "true" : "false");
    const sel_result_t *r[2] = {solver, taken};
    const char *name[2] = {"solver", "taken"};
    for (int j = 0; j < 2; j++) {
        fprintf(f, " \"%s\": {\"selected\": [", name[j]);
        for (int k = 0; k < r[j]->n_selected; k++)
            fprintf(f, "%s%d", k ? ", " : "", r[j]->selected[k]);
        fprintf(f, "], \"slots\": [");
        for (int k = 0; k < r[j]->n_selected; k++)
            fprintf(f, "%s%d", k ? ", " : "", r[j]->slots[k]);
        fprintf(f, "], \"F1\": %.17g, \"F2\": %.17g, \"F\": %.17g}%s\n", r[j]->F1, r[j]->F2, r[j]->F,
                j == 0 ? "," : "}");
    }
    bad = ferror(f);
    bad |= fclose(f);
    return bad ? CP_ERR_IO : CP_OK;
}
