#include "obu_config.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cp_err.h"
#include "cp_limits.h"
#include "cp_log.h"
#include "rri.h"
#include "select.h"

#define F(field) offsetof(obu_config_t, field)

const cp_cfg_entry_t obu_config_table[] = {
    {"log_level", CP_CFG_STRING, F(log_level), 0, 0, "info", "error, warn, info or debug"},
    {"beacon_period_ms", CP_CFG_INT, F(beacon_period_ms), 10, 1000, "100", "Ack/CAM beacon period"},
    {"tx_power_dbm", CP_CFG_DOUBLE, F(tx_power_dbm), -10, 33, "20", "transmit power reported and used"},
    {"visual_range_m", CP_CFG_DOUBLE, F(visual_range_m), 1, 1000, "60", "visual range estimate without a fog sensor"},
    {"visibility_from_gt", CP_CFG_BOOL, F(visibility_from_gt), 0, 0, "true", "read GT_<id>.visibility_m as the fog sensor"},
    {"silent_ms", CP_CFG_INT, F(silent_ms), 100, 10000, "600", "a neighbour unheard this long is not a candidate"},
    {"seed", CP_CFG_INT, F(seed), 0, 4e18, "1", "PRNG seed (logged)"},
    {"volunteer", CP_CFG_BOOL, F(volunteer), 0, 0, "true", "helper: offer help when asked"},
    {"stream_quality", CP_CFG_INT, F(stream_quality), 10, 95, "60", "helper: JPEG quality of streamed stripes"},
    {"stream_scale", CP_CFG_INT, F(stream_scale), 1, 4, "1", "helper: stream at 1/scale of the camera size (1, 2, 4)"},
    {"stripe_rows", CP_CFG_INT, F(stripe_rows), 8, 64, "16", "helper: rows per fragment stripe"},
    {"base_delay_ms", CP_CFG_DOUBLE, F(base_delay_ms), 0, 1000, "20", "helper: delay estimate floor in Acks"},
    {"max_frame_age_ms", CP_CFG_INT, F(max_frame_age_ms), 10, 60000, "1500", "helper: a frame in flight longer is replaced by a newer one"},
    {"stream_latency_ms", CP_CFG_INT, F(stream_latency_ms), 10, 60000, "100", "helper: ask for the slots that put a frame on the air within this"},
    {"share", CP_CFG_STRING, F(share), 0, 0, "frames", "helper: what a granted helper sends, frames (its camera frames) or objects (object lists of its own cp-detect, OBJECTS_<id>; docs/object_lists.md)"},
    {"demand_bits", CP_CFG_INT, F(demand_bits), 1000, 10000000, "80000", "helper: bits per period before a frame is measured"},
    {"cycle_ms", CP_CFG_INT, F(cycle_ms), 200, 60000, "1000", "ego: selection cycle"},
    {"ack_window_ms", CP_CFG_INT, F(ack_window_ms), 10, 5000, "350", "ego: Ack collection window"},
    {"deadline_us", CP_CFG_INT, F(deadline_us), 100, 1000000, "10000", "ego: decision deadline after the window"},
    {"solver_budget_us", CP_CFG_INT, F(solver_budget_us), 10, 1000000, "2000", "ego: GA budget inside the deadline"},
    {"max_helpers", CP_CFG_INT, F(max_helpers), 0, SEL_MAX_SELECT, "3", "ego: M, helpers recruited per cycle"},
    {"switch_margin", CP_CFG_DOUBLE, F(switch_margin), 0, 1, "0.03", "ego: keep last cycle's helpers unless a new set is this much better (relative F)"},
    {"help_mode", CP_CFG_STRING, F(help_mode), 0, 0, "always", "ego: always, visibility or detections"},
    {"help_visibility_m", CP_CFG_DOUBLE, F(help_visibility_m), 0, 1000, "100", "ego: ask when the own range is below this"},
    {"help_min_detections", CP_CFG_INT, F(help_min_detections), 0, 64, "1", "ego: ask when the own frames show fewer persons"},
    {"algo", CP_CFG_STRING, F(algo), 0, 0, "auto", "ego: auto (need mode: exact up to 16 candidates, else ga), ga, exact, greedy, random, nearest, farthest, slowest"},
    {"alloc", CP_CFG_STRING, F(alloc), 0, 0, "exact", "ego: exact, ga, uniform, random"},
    {"ga_pop", CP_CFG_INT, F(ga_pop), 2, SEL_MAX_POP, "32", "ego: GA population"},
    {"ga_generations", CP_CFG_INT, F(ga_generations), 1, 100000, "40", "ego: GA generations"},
    {"rb_slots", CP_CFG_INT, F(rb_slots), 0, 2000, "300", "ego: sub-channel slots per grant period for helpers"},
    {"slot_bits", CP_CFG_INT, F(slot_bits), 100, 100000, "1544", "ego: bits per slot (MCS 9, 10 RBs)"},
    {"grant_period_ms", CP_CFG_INT, F(grant_period_ms), 20, 1000, "100", "ego: grant period (the SPS RRI)"},
    {"grant_validity_ms", CP_CFG_INT, F(grant_validity_ms), 100, 60000, "1500", "ego: grant lifetime"},
    {"channel_aware", CP_CFG_BOOL, F(channel_aware), 0, 0, "true", "ego: weight coverage by delivery ratio"},
    {"coverage", CP_CFG_STRING, F(coverage), 0, 0, "union", "ego: union or sum"},
    {"decay_per_m", CP_CFG_DOUBLE, F(decay_per_m), 0, 1, "0.02", "ego: coverage decay a"},
    {"max_delay_ms", CP_CFG_DOUBLE, F(max_delay_ms), 0, 10000, "100", "ego: feasibility bound on E[D]"},
    {"prior_weight", CP_CFG_DOUBLE, F(prior_weight), 0, 1000, "10", "ego: beacons the analytical prior is worth"},
    {"link_memory", CP_CFG_DOUBLE, F(link_memory), 1, 100000, "200", "ego: beacons the loss evidence remembers (forgetting)"},
    {"frame_timeout_ms", CP_CFG_INT, F(frame_timeout_ms), 10, 10000, "1200", "ego: reassembly timeout"},
    {"frame_idle_ms", CP_CFG_INT, F(frame_idle_ms), 10, 10000, "250", "ego: close a frame no fragment reached for this long"},
    {"request_fallback", CP_CFG_BOOL, F(request_fallback), 0, 0, "true", "ego: a cycle that hears no Ack decides from the Acks of the request in force (false: it grants nobody)"},
    {"helper_lost_ms", CP_CFG_INT, F(helper_lost_ms), 0, 60000, "400", "ego: a granted helper heard from (beacon, fragment, list) this long ago is lost: re-decide at once from the cycle's other Acks (0: wait for the next cycle)"},
    {"out_jpeg_quality", CP_CFG_INT, F(out_jpeg_quality), 10, 100, "90", "ego: quality of reassembled frames"},
    {"instance_dir", CP_CFG_STRING, F(instance_dir), 0, 0, "", "ego: write each cycle's instance and decision (JSON) here"},
    {"objective", CP_CFG_STRING, F(objective), 0, 0, "need", "ego: need (where the ego needs eyes, docs/selection.md section 4) or paper (the paper's road coverage)"},
    {"need_ahead_m", CP_CFG_DOUBLE, F(need_ahead_m), 10, 500, "100", "ego, need: the grid reaches this far ahead of the ego camera"},
    {"need_road_half_m", CP_CFG_DOUBLE, F(need_road_half_m), 1, 30, "7.25", "ego, need: the grid spans this far either side of the road centre line (world y = 0, road along x)"},
    {"need_cell_m", CP_CFG_DOUBLE, F(need_cell_m), 0.5, 20, "2", "ego, need: grid cell side"},
    {"need_base_density", CP_CFG_DOUBLE, F(need_base_density), 0, 1, "0.0032", "ego, need: pedestrians per m^2 anywhere on the road"},
    {"need_sidewalks", CP_CFG_STRING, F(need_sidewalks), 0, 0, "5.5:7:0.0052,-7:-5.5:0.0052", "ego, need: walking strips, lo:hi:density per m^2 in world y, comma-separated (at most 4)"},
    {"need_crossings", CP_CFG_STRING, F(need_crossings), 0, 0, "", "ego, need: crossings, lo:hi:density per m^2 in world x, comma-separated (at most 8)"},
    {"need_hfov_deg", CP_CFG_DOUBLE, F(need_hfov_deg), 1, 179, "45", "ego, need: every camera's horizontal field of view (beacons do not carry it; the demo's cameras)"},
    {"need_sighting_max_age_ms", CP_CFG_INT, F(need_sighting_max_age_ms), 0, 600000, "15000", "ego, need: fused objects captured longer ago are no sightings"},
    {"need_delivery_window_ms", CP_CFG_INT, F(need_delivery_window_ms), 100, 600000, "5000", "ego, need: a helper's frames closed this recently give its measured delivery"},
    {"sl_density", CP_CFG_DOUBLE, F(sl_density), 0.001, 1, "0.1", "prior: vehicles per metre"},
    {"sl_rate_hz", CP_CFG_DOUBLE, F(sl_rate_hz), 1, 100, "10", "prior: packets per second per vehicle"},
    {"sl_subchannels", CP_CFG_INT, F(sl_subchannels), 2, 4, "4", "prior: sub-channels (2 or 4)"},
    {"sec_enable", CP_CFG_BOOL, F(sec_enable), 0, 0, "false", "sign every beacon, Ack, request, grant and manifest; accept only verified ones (docs/security.md)"},
    {"sec_dir", CP_CFG_STRING, F(sec_dir), 0, 0, "", "security: folder with ca.cert, <id>.key.pem, <id>.cert (tools/sec_keys.sh)"},
    {"sec_freshness_ms", CP_CFG_INT, F(sec_freshness_ms), 1, 200, "200", "security: a message generated further from now is stale"},
    {"sec_cert_period_ms", CP_CFG_INT, F(sec_cert_period_ms), 0, 10000, "1000", "security: send the whole certificate at least this often (0 = always)"},
};
const size_t obu_config_table_len = sizeof obu_config_table / sizeof obu_config_table[0];

/* "lo:hi:density,lo:hi:density": each hi above lo, density in [0, 1]
 * pedestrians per m^2; "" is no band. */
static int parse_bands(const char *key, const char *text, sel_band_t *out, int cap, int *n, char *err,
                       size_t errlen)
{
    *n = 0;
    const char *p = text;
    while (*p) {
        double lo, hi, d;
        int used = 0;
        if (sscanf(p, "%lf:%lf:%lf%n", &lo, &hi, &d, &used) != 3 || (p[used] != ',' && p[used] != '\0')) {
            (void)snprintf(err, errlen, "%s: '%s' is not lo:hi:density[,lo:hi:density...]", key, text);
            return CP_ERR_RANGE;
        }
        if (!(hi > lo) || !(d >= 0.0 && d <= 1.0) || fabs(lo) > 1e4 || fabs(hi) > 1e4) {
            (void)snprintf(err, errlen, "%s: band %d (%g:%g:%g) needs lo < hi within 10 km and density in [0, 1]",
                           key, *n, lo, hi, d);
            return CP_ERR_RANGE;
        }
        if (*n >= cap) {
            (void)snprintf(err, errlen, "%s: more than %d bands", key, cap);
            return CP_ERR_RANGE;
        }
        out[*n].lo_m = lo;
        out[*n].hi_m = hi;
        out[*n].density_per_m2 = d;
        (*n)++;
        p += used + (p[used] == ',');
    }
    return CP_OK;
}

int obu_config_resolve(const obu_config_t *c, obu_resolved_t *r, char *err, size_t errlen)
{
    r->log_level = cp_log_parse_level(c->log_level);
    if (r->log_level < 0) {
        (void)snprintf(err, errlen, "log_level: '%s' is not error, warn, info or debug", c->log_level);
        return CP_ERR_RANGE;
    }
    if (!strcmp(c->help_mode, "always"))
        r->help_mode = OBU_HELP_ALWAYS;
    else if (!strcmp(c->help_mode, "visibility"))
        r->help_mode = OBU_HELP_VISIBILITY;
    else if (!strcmp(c->help_mode, "detections"))
        r->help_mode = OBU_HELP_DETECTIONS;
    else {
        (void)snprintf(err, errlen, "help_mode: '%s' is not always, visibility or detections", c->help_mode);
        return CP_ERR_RANGE;
    }
    if (!strcmp(c->share, "frames"))
        r->share = OBU_SHARE_FRAMES;
    else if (!strcmp(c->share, "objects"))
        r->share = OBU_SHARE_OBJECTS;
    else {
        (void)snprintf(err, errlen, "share: '%s' is not frames or objects", c->share);
        return CP_ERR_RANGE;
    }
    sel_algo_t a = SEL_ALGO_GA;
    r->auto_algo = !strcmp(c->algo, "auto");
    if (!r->auto_algo && sel_algo_parse(c->algo, &a) != 0) {
        (void)snprintf(err, errlen, "algo: unknown algorithm '%s'", c->algo);
        return CP_ERR_RANGE;
    }
    r->algo = (int)a;
    sel_alloc_t al;
    if (sel_alloc_parse(c->alloc, &al) != 0) {
        (void)snprintf(err, errlen, "alloc: unknown allocation '%s'", c->alloc);
        return CP_ERR_RANGE;
    }
    r->alloc = (int)al;
    if (!strcmp(c->coverage, "union"))
        r->coverage = SEL_COVERAGE_UNION;
    else if (!strcmp(c->coverage, "sum"))
        r->coverage = SEL_COVERAGE_SUM;
    else {
        (void)snprintf(err, errlen, "coverage: '%s' is not union or sum", c->coverage);
        return CP_ERR_RANGE;
    }
    if (!strcmp(c->objective, "need"))
        r->objective = SEL_OBJECTIVE_NEED;
    else if (!strcmp(c->objective, "paper"))
        r->objective = SEL_OBJECTIVE_PAPER;
    else {
        (void)snprintf(err, errlen, "objective: '%s' is not need or paper", c->objective);
        return CP_ERR_RANGE;
    }
    int rc = parse_bands("need_sidewalks", c->need_sidewalks, r->sidewalks, SEL_MAX_SIDEWALKS, &r->n_sidewalks, err,
                         errlen);
    if (rc != CP_OK)
        return rc;
    rc = parse_bands("need_crossings", c->need_crossings, r->crossings, SEL_MAX_CROSSINGS, &r->n_crossings, err,
                     errlen);
    if (rc != CP_OK)
        return rc;
    if (c->stream_scale != 1 && c->stream_scale != 2 && c->stream_scale != 4) {
        (void)snprintf(err, errlen, "stream_scale: %lld is not 1, 2 or 4", c->stream_scale);
        return CP_ERR_RANGE;
    }
    long long bp = c->beacon_period_ms;
    if (!sl_rri_allowed(bp)) {
        (void)snprintf(err, errlen, "beacon_period_ms: %lld is not an SPS reservation interval (20, 50, 100, 200, ... 1000)", bp);
        return CP_ERR_RANGE;
    }
    if (c->grant_period_ms != bp) {
        (void)snprintf(err, errlen, "grant_period_ms: %lld must equal beacon_period_ms %lld (one reservation interval)",
                       c->grant_period_ms, bp);
        return CP_ERR_RANGE;
    }
    if (c->sl_subchannels != 2 && c->sl_subchannels != 4) {
        (void)snprintf(err, errlen, "sl_subchannels: %lld is not 2 or 4", c->sl_subchannels);
        return CP_ERR_RANGE;
    }
    /* Limits across daemons: every helper's reservation must stay within
     * what cp-chemu takes from one OBU (lcmtypes/cp_limits.h), or an honest
     * grant gets all of the helper's packets refused. */
    long long max_pool = c->sl_subchannels * (CP_SL_MAX_RESOURCES - 1);
    if (c->rb_slots > max_pool) {
        (void)snprintf(err, errlen,
                       "rb_slots: %lld is more than the sidelink lets one helper reserve: %lld (%lld sub-channels x %d "
                       "resources per interval, one kept for beacons)",
                       c->rb_slots, max_pool, c->sl_subchannels, CP_SL_MAX_RESOURCES - 1);
        return CP_ERR_RANGE;
    }
    if (c->sec_enable && c->sec_dir[0] == '\0') {
        (void)snprintf(err, errlen, "sec_enable: needs sec_dir (tools/sec_keys.sh makes the keys)");
        return CP_ERR_RANGE;
    }
    if (c->solver_budget_us > c->deadline_us) {
        (void)snprintf(err, errlen, "solver_budget_us: %lld exceeds deadline_us %lld", c->solver_budget_us,
                       c->deadline_us);
        return CP_ERR_RANGE;
    }
    return CP_OK;
}
