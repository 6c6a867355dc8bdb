/* cp-slsim: the offline Mode 4 highway (highway_sim.h), or with
 * --analytical the model (sl_analytical.h), as a CSV of PDR and errors
 * versus distance and a summary with the MAD of eq. (35) against the model
 * (docs/sidelink.md, "Offline highway"). The command line is the runtime's
 * (cp_cli.h) over the table below; the plots come from
 * tools/experiments/plot_sidelink.py. */
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "cp_cli.h"
#include "cp_config.h"
#include "highway_sim.h"
#include "sl_analytical.h"

/* The settings, as the table sees them (INT fields are long long). */
typedef struct {
    double density, rate_hz, tx_power_dbm;
    long long subchannels, bandwidth_mhz, packet_bytes;
    double road_m;
    long long lanes;
    double duration_s, warmup_s;
    long long seed;
    double sensing_dbm, sigma_db, prob_keep, speed_mps, speed_sd_mps;
    int harq;
    double interf_cut_db;
    long long threads;
    double rssi_floor_dbm;
    char csv[CP_CFG_STRING_MAX];
    int analytical;
} sim_cfg_t;

#define F(name, type, field, lo, hi, def, help) \
    {name, type, offsetof(sim_cfg_t, field), lo, hi, def, help}
static const cp_cfg_entry_t sim_table[] = {
    F("density", CP_CFG_DOUBLE, density, 0.0001, 1, "0.1", "vehicles per metre, all lanes"),
    F("rate_hz", CP_CFG_DOUBLE, rate_hz, 10, 50, "10", "packets per second: 10, 20 or 50"),
    F("tx_power_dbm", CP_CFG_DOUBLE, tx_power_dbm, -10, 33, "20", "transmit power"),
    F("subchannels", CP_CFG_INT, subchannels, 2, 4, "4", "S of the model: 2 or 4"),
    F("bandwidth_mhz", CP_CFG_INT, bandwidth_mhz, 10, 20, "10", "10 or 20 MHz"),
    F("packet_bytes", CP_CFG_INT, packet_bytes, 1, 1400, "190", "packet size"),
    F("road_m", CP_CFG_DOUBLE, road_m, 1200, SL_HW_MAX_ROAD_M, "5000", "ring road length"),
    F("lanes", CP_CFG_INT, lanes, 1, 8, "3", "lanes, 4 m apart, half each way"),
    F("duration_s", CP_CFG_DOUBLE, duration_s, 0.001, 3600, "20", "measured seconds"),
    F("warmup_s", CP_CFG_DOUBLE, warmup_s, 0, 600, "5", "seconds before measuring"),
    F("seed", CP_CFG_INT, seed, 0, 9.2e18, "1", "PRNG seed (printed)"),
    F("sensing_dbm", CP_CFG_DOUBLE, sensing_dbm, -130, -50, "-90.5", "P_sen: decoding floor and RSRP threshold"),
    F("sigma_db", CP_CFG_DOUBLE, sigma_db, 0.1, 20, "3", "log-normal shadowing sigma"),
    F("prob_keep", CP_CFG_DOUBLE, prob_keep, 0, 1, "0", "probResourceKeep"),
    F("speed_mps", CP_CFG_DOUBLE, speed_mps, 0, 60, "30", "mean speed"),
    F("speed_sd_mps", CP_CFG_DOUBLE, speed_sd_mps, 0, 20, "3", "speed standard deviation"),
    F("harq", CP_CFG_BOOL, harq, 0, 1, "false", "one blind retransmission per packet"),
    F("interf_cut_db", CP_CFG_DOUBLE, interf_cut_db, 0, 100, "33", "ignore interferers this far below the noise (0: none)"),
    F("threads", CP_CFG_INT, threads, 1, 2, "1", "2: reception on a second thread (same result)"),
    F("rssi_floor_dbm", CP_CFG_DOUBLE, rssi_floor_dbm, -150, -50, "-90.5", "weakest signal in the sensed S-RSSI"),
    F("csv", CP_CFG_STRING, csv, 0, 0, "", "write distance_m,pdr,p_hd,p_sen,p_pro,p_col here"),
    F("analytical", CP_CFG_BOOL, analytical, 0, 1, "false", "the model's values instead of a simulation"),
};
#undef F

/* The state is large (tens of MB) and used once per process. */
static sl_hw_state_t hw_state;

static void hw_cfg_of(const sim_cfg_t *s, sl_hw_cfg_t *c)
{
    sl_hw_cfg_default(c);
    c->density = s->density;
    c->rate_hz = s->rate_hz;
    c->tx_power_dbm = s->tx_power_dbm;
    c->subchannels = (int)s->subchannels;
    c->bandwidth_mhz = (int)s->bandwidth_mhz;
    c->packet_bytes = (int)s->packet_bytes;
    c->road_m = s->road_m;
    c->lanes = (int)s->lanes;
    c->duration_s = s->duration_s;
    c->warmup_s = s->warmup_s;
    c->seed = (uint64_t)s->seed;
    c->sensing_dbm = s->sensing_dbm;
    c->sigma_db = s->sigma_db;
    c->prob_keep = s->prob_keep;
    c->speed_mps = s->speed_mps;
    c->speed_sd_mps = s->speed_sd_mps;
    c->harq = s->harq;
    c->interf_cut_db = s->interf_cut_db;
    c->threads = (int)s->threads;
    c->rssi_floor_dbm = s->rssi_floor_dbm;
}

static void ana_cfg_of(const sl_hw_cfg_t *c, sl_analytical_cfg_t *a)
{
    sl_analytical_cfg_default(a);
    a->density_veh_per_m = c->density;
    a->rate_hz = c->rate_hz;
    a->tx_power_dbm = c->tx_power_dbm;
    a->subchannels = c->subchannels;
    a->packet_bytes = c->packet_bytes;
    a->sensing_dbm = c->sensing_dbm;
    a->shadow_sigma_db = c->sigma_db;
    a->harq = c->harq;
}

static int check(void *ctx, char *err, size_t errlen)
{
    const sim_cfg_t *s = ctx;
    sl_hw_cfg_t c;
    hw_cfg_of(s, &c);
    const char *why = NULL;
    if (sl_hw_cfg_check(&c, &why) < 0) {
        (void)snprintf(err, errlen, "%s", why);
        return -1;
    }
    if (s->analytical && (c.bandwidth_mhz != 10 || c.packet_bytes > SL_ANALYTICAL_MAX_BYTES)) {
        (void)snprintf(err, errlen, "the analytical model covers 10 MHz and <= %d bytes only",
                       SL_ANALYTICAL_MAX_BYTES);
        return -1;
    }
    return 0;
}

static int write_csv(const char *path, double v[SL_HW_NBINS][6])
{
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "cp-slsim: cannot write %s: %s\n", path, strerror(errno));
        return -1;
    }
    fprintf(f, "distance_m,pdr,p_hd,p_sen,p_pro,p_col\n");
    for (int b = 0; b < SL_HW_NBINS; b++)
        fprintf(f, "%.0f,%.6f,%.6f,%.6f,%.6f,%.6f\n", v[b][0], v[b][1], v[b][2], v[b][3],
                v[b][4], v[b][5]);
    if (fclose(f) != 0) {
        fprintf(stderr, "cp-slsim: cannot write %s\n", path);
        return -1;
    }
    return 0;
}

/* The model at the bin centres; 0, or -1 where it does not apply. */
static int model_rows(const sl_hw_cfg_t *c, double ana[SL_HW_NBINS][6], double *cbr)
{
    if (c->bandwidth_mhz != 10 || c->packet_bytes > SL_ANALYTICAL_MAX_BYTES)
        return -1;
    sl_analytical_cfg_t ac;
    ana_cfg_of(c, &ac);
    double dist[SL_HW_NBINS];
    sl_analytical_point_t pts[SL_HW_NBINS];
    for (int b = 0; b < SL_HW_NBINS; b++)
        dist[b] = b * SL_HW_BIN_M;
    if (sl_analytical_eval_many(&ac, dist, SL_HW_NBINS, pts) != 0)
        return -1;
    for (int b = 0; b < SL_HW_NBINS; b++) {
        const sl_analytical_point_t *p = &pts[b];
        double row[6] = {dist[b], p->pdr, p->p_hd, p->p_sen, p->p_pro, p->p_col};
        memcpy(ana[b], row, sizeof row);
        *cbr = p->cbr;
    }
    return 0;
}

static double since(const struct timespec *a, const struct timespec *b)
{
    return (double)(b->tv_sec - a->tv_sec) + (double)(b->tv_nsec - a->tv_nsec) * 1e-9;
}

int main(int argc, char **argv)
{
    sim_cfg_t s;
    memset(&s, 0, sizeof s);
    (void)cp_config_defaults(sim_table, sizeof sim_table / sizeof sim_table[0], &s);
    static const cp_cli_opt_t opts[] = {
        {"--density", "density", "VEH_PER_M", "--set density=..."},
        {"--rate-hz", "rate_hz", "HZ", "--set rate_hz=..."},
        {"--tx-power-dbm", "tx_power_dbm", "DBM", "--set tx_power_dbm=..."},
        {"--subchannels", "subchannels", "S", "--set subchannels=..."},
        {"--bandwidth-mhz", "bandwidth_mhz", "MHZ", "--set bandwidth_mhz=..."},
        {"--packet-bytes", "packet_bytes", "B", "--set packet_bytes=..."},
        {"--road-m", "road_m", "M", "--set road_m=..."},
        {"--lanes", "lanes", "N", "--set lanes=..."},
        {"--duration-s", "duration_s", "S", "--set duration_s=..."},
        {"--warmup-s", "warmup_s", "S", "--set warmup_s=..."},
        {"--prob-keep", "prob_keep", "P", "--set prob_keep=..."},
        {"--seed", "seed", "N", "--set seed=..."},
        {"--harq", "harq", NULL, "--set harq=true"},
        {"--threads", "threads", "N", "--set threads=..."},
        {"--csv", "csv", "FILE", "--set csv=FILE"},
        {"--analytical", "analytical", NULL, "--set analytical=true"},
    };
    cp_cli_t cli = {.prog = "cp-slsim", .synopsis = "[options]",
                    .about = "Offline LTE-V2X Mode 4 highway (SPS Monte-Carlo) or the analytical model.",
                    .table = sim_table, .n_table = sizeof sim_table / sizeof sim_table[0],
                    .cfg = &s, .opts = opts, .n_opts = sizeof opts / sizeof opts[0],
                    .check = check, .ctx = &s};
    int prc = cp_cli_parse(&cli, argc, argv);
    if (prc != CP_CLI_RUN)
        return prc;
    sl_hw_cfg_t c;
    hw_cfg_of(&s, &c);
    printf("config density=%.4g rate_hz=%.4g tx_power_dbm=%.4g subchannels=%d bandwidth_mhz=%d "
           "packet_bytes=%d road_m=%.6g lanes=%d duration_s=%.6g warmup_s=%.6g prob_keep=%.3g "
           "harq=%d interf_cut_db=%.3g threads=%d seed=%llu\n",
           c.density, c.rate_hz, c.tx_power_dbm, c.subchannels, c.bandwidth_mhz, c.packet_bytes,
           c.road_m, c.lanes, c.duration_s, c.warmup_s, c.prob_keep, c.harq, c.interf_cut_db,
           c.threads, (unsigned long long)c.seed);
    double ana[SL_HW_NBINS][6], ana_cbr = NAN;
    const int have_ana = model_rows(&c, ana, &ana_cbr) == 0;
    if (s.analytical) {
        if (!have_ana) {
            fprintf(stderr, "cp-slsim: the model does not apply (overloaded channel)\n");
            return 1;
        }
        printf("analytical cbr=%.4f\n", ana_cbr);
        return s.csv[0] && write_csv(s.csv, ana) < 0 ? 1 : 0;
    }

    struct timespec t0, t1, c0, c1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
    sl_hw_result_t res;
    int rc = sl_hw_run(&c, &hw_state, &res);
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    if (rc < 0) {
        fprintf(stderr, "cp-slsim: simulation failed (%d)\n", rc);
        return 1;
    }
    const double wall = since(&t0, &t1), cpu = since(&c0, &c1);
    const double sim_s = c.warmup_s + c.duration_s;
    double sim[SL_HW_NBINS][6], mad[5] = {0};
    int nb = 0;
    for (int b = 0; b < SL_HW_NBINS; b++) {
        double r[5];
        sl_hw_bin_ratios(&res, b, &r[0], &r[1], &r[2], &r[3], &r[4]);
        sim[b][0] = b * SL_HW_BIN_M;
        for (int k = 0; k < 5; k++)
            sim[b][k + 1] = r[k];
        if (have_ana && !isnan(r[0])) {
            for (int k = 0; k < 5; k++)
                mad[k] += fabs(r[k] - ana[b][k + 1]) * 100.0;
            nb++;
        }
    }
    printf("vehicles=%d packets=%lld retx=%lld selections=%lld keeps=%lld sps_failures=%lld "
           "sense_truncated=%lld tx_overflow=%lld cbr=%.4f occupancy=%.4f sa_frac=%.3f "
           "sb_frac=%.3f raises=%.2f interf_cut_m=%.0f\n",
           res.n_vehicles, (long long)res.packets, (long long)res.retx, (long long)res.selections,
           (long long)res.keeps, (long long)res.sps_failures, (long long)res.sense_truncated,
           (long long)res.tx_overflow, res.cbr, res.occupancy, res.sa_frac, res.sb_frac,
           res.raises, res.interf_cut_m);
    printf("speed wall_s=%.3f cpu_s=%.3f sim_s=%.3g vehicle_s_per_wall_s=%.1f "
           "vehicle_s_per_cpu_s=%.1f realtime_x=%.2f realtime_x_cpu=%.2f\n",
           wall, cpu, sim_s, res.n_vehicles * sim_s / wall, res.n_vehicles * sim_s / cpu,
           sim_s / wall, sim_s / cpu);
    if (have_ana && nb > 0)
        printf("mad_pct pdr=%.3f hd=%.3f sen=%.3f pro=%.3f col=%.3f bins=%d analytical_cbr=%.4f\n",
               mad[0] / nb, mad[1] / nb, mad[2] / nb, mad[3] / nb, mad[4] / nb, nb, ana_cbr);
    return s.csv[0] && write_csv(s.csv, sim) < 0 ? 1 : 0;
}
