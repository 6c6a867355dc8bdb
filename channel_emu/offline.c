/* Offline simulation CLI; specs/sidelink.md sections 2 and 3 (eq. 35). */
#include "offline.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "highway_sim.h"
#include "sl_analytical.h"

#ifndef CP_SOURCE_DIR
#define CP_SOURCE_DIR "."
#endif

/* The state is large (a few MB) and used once per process. */
static sl_hw_state_t hw_state;

static void usage(FILE *f)
{
    fprintf(f,
            "usage: cp-chemu --simulate [options]\n"
            "  --density VEH_PER_M   vehicles per metre, all lanes (0.1)\n"
            "  --rate-hz HZ          10, 20 or 50 (10)\n"
            "  --tx-power-dbm DBM    (20)\n"
            "  --subchannels S       2 or 4 (4)\n"
            "  --bandwidth-mhz B     10 or 20 (10)\n"
            "  --packet-bytes B      1..1400 (190)\n"
            "  --road-m LENGTH       ring road length (5000)\n"
            "  --lanes L             (3)\n"
            "  --duration-s T        measured seconds (20)\n"
            "  --warmup-s W          (5)\n"
            "  --prob-keep P         probResourceKeep (0.4)\n"
            "  --seed N              (1)\n"
            "  --csv OUT.csv         distance_m,pdr,p_hd,p_sen,p_pro,p_col\n"
            "  --plot OUT.png        simulated over analytical\n"
            "  --analytical          write the model's values instead of simulating\n");
}

static int parse_double(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (errno || end == s || *end || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

static int parse_int(const char *s, long long *out)
{
    char *end;
    errno = 0;
    long long v = strtoll(s, &end, 10);
    if (errno || end == s || *end)
        return -1;
    *out = v;
    return 0;
}

static void ana_cfg_of(const sl_hw_cfg_t *c, sl_analytical_cfg_t *a)
{
    sl_analytical_cfg_default(a);
    a->density_veh_per_m = c->density;
    a->rate_hz = c->rate_hz;
    a->tx_power_dbm = c->tx_power_dbm;
    a->subchannels = c->subchannels;
    a->packet_bytes = c->packet_bytes > SL_ANALYTICAL_MAX_BYTES ? SL_ANALYTICAL_MAX_BYTES
                                                                 : c->packet_bytes;
    a->sensing_dbm = c->sensing_dbm;
    a->shadow_sigma_db = c->sigma_db;
    a->harq = c->harq;
}

static int write_csv(const char *path, double v[SL_HW_NBINS][6])
{
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "cp-chemu: cannot write %s: %s\n", path, strerror(errno));
        return -1;
    }
    fprintf(f, "distance_m,pdr,p_hd,p_sen,p_pro,p_col\n");
    for (int b = 0; b < SL_HW_NBINS; b++)
        fprintf(f, "%.0f,%.6f,%.6f,%.6f,%.6f,%.6f\n", v[b][0], v[b][1], v[b][2], v[b][3],
                v[b][4], v[b][5]);
    if (fclose(f) != 0) {
        fprintf(stderr, "cp-chemu: cannot write %s\n", path);
        return -1;
    }
    return 0;
}

int sl_offline_main(int argc, char **argv)
{
    sl_hw_cfg_t c;
    sl_hw_cfg_default(&c);
    const char *csv = NULL, *plot = NULL;
    int analytical = 0;
    enum { O_SIM = 256, O_DENS, O_RATE, O_PT, O_S, O_BW, O_B, O_ROAD, O_LANES, O_DUR, O_WARM,
           O_KEEP, O_SEED, O_FLOOR, O_HARQ, O_CUT, O_THREADS, O_CSV, O_PLOT, O_ANA, O_HELP };
    static const struct option opts[] = {
        {"simulate", no_argument, 0, O_SIM},       {"density", required_argument, 0, O_DENS},
        {"rate-hz", required_argument, 0, O_RATE}, {"tx-power-dbm", required_argument, 0, O_PT},
        {"subchannels", required_argument, 0, O_S}, {"bandwidth-mhz", required_argument, 0, O_BW},
        {"packet-bytes", required_argument, 0, O_B}, {"road-m", required_argument, 0, O_ROAD},
        {"lanes", required_argument, 0, O_LANES},   {"duration-s", required_argument, 0, O_DUR},
        {"warmup-s", required_argument, 0, O_WARM}, {"prob-keep", required_argument, 0, O_KEEP},
        {"seed", required_argument, 0, O_SEED},     {"csv", required_argument, 0, O_CSV},
        {"plot", required_argument, 0, O_PLOT},     {"analytical", no_argument, 0, O_ANA},
        {"rssi-floor-dbm", required_argument, 0, O_FLOOR}, {"harq", required_argument, 0, O_HARQ},
        {"interf-cut-db", required_argument, 0, O_CUT}, {"threads", required_argument, 0, O_THREADS},
        {"help", no_argument, 0, O_HELP},           {0, 0, 0, 0}};
    optind = 1;
    opterr = 0;
    int o;
    while ((o = getopt_long(argc, argv, "", opts, NULL)) != -1) {
        long long i = 0;
        int bad = 0;
        switch (o) {
        case O_SIM: break;
        case O_DENS: bad = parse_double(optarg, &c.density); break;
        case O_RATE: bad = parse_double(optarg, &c.rate_hz); break;
        case O_PT: bad = parse_double(optarg, &c.tx_power_dbm); break;
        case O_S: bad = parse_int(optarg, &i); c.subchannels = (int)i; break;
        case O_BW: bad = parse_int(optarg, &i); c.bandwidth_mhz = (int)i; break;
        case O_B: bad = parse_int(optarg, &i); c.packet_bytes = (int)i; break;
        case O_ROAD: bad = parse_double(optarg, &c.road_m); break;
        case O_LANES: bad = parse_int(optarg, &i); c.lanes = (int)i; break;
        case O_DUR: bad = parse_double(optarg, &c.duration_s); break;
        case O_WARM: bad = parse_double(optarg, &c.warmup_s); break;
        case O_KEEP: bad = parse_double(optarg, &c.prob_keep); break;
        case O_SEED:
            bad = parse_int(optarg, &i) || i < 0;
            c.seed = (uint64_t)i;
            break;
        case O_FLOOR: bad = parse_double(optarg, &c.rssi_floor_dbm); break;
        case O_HARQ: bad = parse_int(optarg, &i); c.harq = (int)i; break;
        case O_CUT: bad = parse_double(optarg, &c.interf_cut_db); break;
        case O_THREADS: bad = parse_int(optarg, &i); c.threads = (int)i; break;
        case O_CSV: csv = optarg; break;
        case O_PLOT: plot = optarg; break;
        case O_ANA: analytical = 1; break;
        case O_HELP: usage(stdout); return 0;
        default:
            fprintf(stderr, "cp-chemu: unknown flag or missing value: %s\n", argv[optind - 1]);
            usage(stderr);
            return 2;
        }
        if (bad) {
            const char *name = "?";
            for (int k = 0; opts[k].name; k++)
                if (opts[k].val == o)
                    name = opts[k].name;
            fprintf(stderr, "cp-chemu: bad value for --%s: %s\n", name, optarg);
            return 2;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "cp-chemu: unexpected argument: %s\n", argv[optind]);
        return 2;
    }
    const char *why = NULL;
    if (sl_hw_cfg_check(&c, &why) < 0) {
        fprintf(stderr, "cp-chemu: %s\n", why);
        return 2;
    }

    /* The model for the same configuration (reference for the MAD). */
    sl_analytical_cfg_t ac;
    ana_cfg_of(&c, &ac);
    double ana[SL_HW_NBINS][6];
    int have_ana = c.bandwidth_mhz == 10 && c.packet_bytes <= SL_ANALYTICAL_MAX_BYTES;
    double ana_cbr = NAN;
    if (have_ana) {
        double dist[SL_HW_NBINS];
        sl_analytical_point_t pts[SL_HW_NBINS];
        for (int b = 0; b < SL_HW_NBINS; b++)
            dist[b] = b * SL_HW_BIN_M;
        have_ana = sl_analytical_eval_many(&ac, dist, SL_HW_NBINS, pts) == 0;
        for (int b = 0; b < SL_HW_NBINS && have_ana; b++) {
            const sl_analytical_point_t *p = &pts[b];
            ana_cbr = p->cbr;
            double row[6] = {dist[b], p->pdr, p->p_hd, p->p_sen, p->p_pro, p->p_col};
            memcpy(ana[b], row, sizeof row);
        }
    }
    printf("config density=%.4g rate_hz=%.4g tx_power_dbm=%.4g subchannels=%d bandwidth_mhz=%d "
           "packet_bytes=%d road_m=%.6g lanes=%d duration_s=%.6g warmup_s=%.6g prob_keep=%.3g "
           "seed=%llu\n",
           c.density, c.rate_hz, c.tx_power_dbm, c.subchannels, c.bandwidth_mhz, c.packet_bytes,
           c.road_m, c.lanes, c.duration_s, c.warmup_s, c.prob_keep, (unsigned long long)c.seed);
    if (analytical) {
        if (!have_ana) {
            fprintf(stderr, "cp-chemu: the analytical model covers 10 MHz and <= %d bytes only\n",
                    SL_ANALYTICAL_MAX_BYTES);
            return 2;
        }
        printf("analytical cbr=%.4f\n", ana_cbr);
        return csv && write_csv(csv, ana) < 0 ? 1 : 0;
    }

    struct timespec t0, t1, c0, c1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
    sl_hw_result_t res;
    int rc = sl_hw_run(&c, &hw_state, &res);
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    if (rc < 0) {
        fprintf(stderr, "cp-chemu: simulation failed (%d)\n", rc);
        return 1;
    }
    double wall = (double)(t1.tv_sec - t0.tv_sec) + (double)(t1.tv_nsec - t0.tv_nsec) * 1e-9;
    double cpu = (double)(c1.tv_sec - c0.tv_sec) + (double)(c1.tv_nsec - c0.tv_nsec) * 1e-9;
    double sim_s = c.warmup_s + c.duration_s;
    double sim[SL_HW_NBINS][6];
    double mad[5] = {0};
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
    printf("vehicles=%d packets=%lld selections=%lld keeps=%lld sps_failures=%lld "
           "sense_truncated=%lld cbr=%.4f occupancy=%.4f retx=%lld sa_frac=%.3f sb_frac=%.3f "
           "raises=%.2f interf_cut_m=%.0f\n",
           res.n_vehicles, (long long)res.packets, (long long)res.selections,
           (long long)res.keeps, (long long)res.sps_failures, (long long)res.sense_truncated,
           res.cbr, res.occupancy, (long long)res.retx, res.sa_frac, res.sb_frac, res.raises,
           res.interf_cut_m);
    printf("speed wall_s=%.3f cpu_s=%.3f sim_s=%.3g vehicle_s_per_wall_s=%.1f "
           "vehicle_s_per_cpu_s=%.1f realtime_x=%.2f realtime_x_cpu=%.2f\n",
           wall, cpu, sim_s, res.n_vehicles * sim_s / wall, res.n_vehicles * sim_s / cpu,
           sim_s / wall, sim_s / cpu);
    if (have_ana && nb > 0)
        printf("mad_pct pdr=%.3f hd=%.3f sen=%.3f pro=%.3f col=%.3f bins=%d analytical_cbr=%.4f\n",
               mad[0] / nb, mad[1] / nb, mad[2] / nb, mad[3] / nb, mad[4] / nb, nb, ana_cbr);
    if (csv && write_csv(csv, sim) < 0)
        return 1;
    if (plot) {
        if (!have_ana) {
            fprintf(stderr, "cp-chemu: --plot needs a configuration the model covers\n");
            return 2;
        }
        char sim_csv[4096], ana_csv[4096], cmd[16384];
        snprintf(sim_csv, sizeof sim_csv, "%s.sim.csv", plot);
        snprintf(ana_csv, sizeof ana_csv, "%s.ana.csv", plot);
        if (write_csv(sim_csv, sim) < 0 || write_csv(ana_csv, ana) < 0)
            return 1;
        const char *home = getenv("HOME");
        const char *src = getenv("CPOBU_SOURCE_DIR");
        snprintf(cmd, sizeof cmd,
                 "'%s/.cache/cpobu/venv/bin/python' '%s/tools/experiments/plot_sidelink.py' "
                 "--sim '%s' --ana '%s' --out '%s' --title 'beta=%g lambda=%g Pt=%g S=%d B=%d'",
                 home ? home : "", src ? src : CP_SOURCE_DIR, sim_csv, ana_csv, plot, c.density,
                 c.rate_hz, c.tx_power_dbm, c.subchannels, c.packet_bytes);
        if (system(cmd) != 0) {
            fprintf(stderr, "cp-chemu: plotting failed: %s\n", cmd);
            return 1;
        }
        (void)remove(sim_csv);
        (void)remove(ana_csv);
    }
    return 0;
}
