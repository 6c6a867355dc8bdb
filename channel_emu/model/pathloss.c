/* WINNER+ B1 LOS path loss (environment height 0) with a free-space floor;
 * docs/sidelink.md section 1. */
#include "pathloss.h"

#include <math.h>

#define SPEED_OF_LIGHT 3e8   /* as in [A]: d_BP = 177.3 m (docs/sidelink.md section 1) */

double sl_pathloss_breakpoint_m(void)
{
    return 4.0 * SL_ANTENNA_M * SL_ANTENNA_M * SL_CARRIER_GHZ * 1e9 / SPEED_OF_LIGHT;
}

double sl_pathloss_db(double d_m)
{
    double d = fabs(d_m);
    if (d < SL_PL_MIN_D_M)
        d = SL_PL_MIN_D_M;
    const double f = SL_CARRIER_GHZ;
    double pl;
    if (d < sl_pathloss_breakpoint_m())
        pl = 22.7 * log10(d) + 27.0 + 20.0 * log10(f);
    else
        pl = 40.0 * log10(d) + 7.56 - 2.0 * 17.3 * log10(SL_ANTENNA_M) + 2.7 * log10(f);
    /* Free-space floor: it dominates below about 102 m. */
    double pl_free = 20.0 * log10(d) + 46.4 + 20.0 * log10(f / 5.0);
    return pl > pl_free ? pl : pl_free;
}

double sl_shadowing_db(cp_rng_t *rng, double sigma_db)
{
    return sigma_db * cp_rng_normal(rng);
}

/* Phi^-1(u) by bisection on erfc: exact to 1e-12, used at init only. */
static double inv_phi(double u)
{
    double lo = -40.0, hi = 40.0;
    for (int i = 0; i < 200 && hi - lo > 1e-12; i++) {
        double mid = 0.5 * (lo + hi);
        if (0.5 * erfc(-mid / sqrt(2.0)) < u)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

void sl_pathloss_table_init(sl_pl_table_t *t)
{
    for (int i = 0; i < SL_PL_TABLE_N; i++) {
        t->db[i] = (float)sl_pathloss_db((double)i / SL_PL_TABLE_RES);
        t->lin[i] = (float)pow(10.0, -(double)t->db[i] / 10.0);
    }
    t->inv_norm[0] = -40.0f;   /* never used: bin 0 is drawn exactly */
    t->inv_norm[SL_NORM_TABLE_N] = 40.0f;
    for (int i = 1; i < SL_NORM_TABLE_N; i++)
        t->inv_norm[i] = (float)inv_phi((double)i / SL_NORM_TABLE_N);
}

double sl_shadowing_fast_db(const sl_pl_table_t *t, cp_rng_t *rng, double sigma_db)
{
    double u = cp_rng_uniform(rng);
    double x = u * SL_NORM_TABLE_N;
    int i = (int)x;
    if (i <= 0 || i >= SL_NORM_TABLE_N - 1)
        return sigma_db * inv_phi(u);   /* the outer bins exactly (1 draw in 2048) */
    double w = x - i;
    return sigma_db * ((1.0 - w) * (double)t->inv_norm[i] + w * (double)t->inv_norm[i + 1]);
}

double sl_pathloss_fast_db(const sl_pl_table_t *t, double d_m)
{
    double d = fabs(d_m);
    if (d >= SL_PL_TABLE_MAX_M)
        return sl_pathloss_db(d);
    double x = d * SL_PL_TABLE_RES;
    int i = (int)x;
    double w = x - i;
    return (1.0 - w) * (double)t->db[i] + w * (double)t->db[i + 1];
}

double sl_pathloss_fast_gain(const sl_pl_table_t *t, double d_m)
{
    double d = fabs(d_m);
    if (d >= SL_PL_TABLE_MAX_M)
        return pow(10.0, -sl_pathloss_db(d) / 10.0);
    double x = d * SL_PL_TABLE_RES;
    int i = (int)x;
    double w = x - i;
    return (1.0 - w) * (double)t->lin[i] + w * (double)t->lin[i + 1];
}

void sl_shadow_table_init(sl_shadow_table_t *s, const sl_pl_table_t *t, double sigma_db)
{
    s->sigma_db = sigma_db;
    for (int i = 0; i <= SL_NORM_TABLE_N; i++) {
        double x = sigma_db * (double)t->inv_norm[i];
        s->db[i] = (float)x;
        s->lin[i] = (float)pow(10.0, -x / 10.0);
    }
}

void sl_shadow_draw(const sl_shadow_table_t *s, cp_rng_t *rng, double *x_db, double *lin)
{
    double u = cp_rng_uniform(rng);
    double x = u * SL_NORM_TABLE_N;
    int i = (int)x;
    if (i <= 0 || i >= SL_NORM_TABLE_N - 1) {
        *x_db = s->sigma_db * inv_phi(u);   /* the outer bins exactly */
        *lin = pow(10.0, -*x_db / 10.0);
        return;
    }
    double w = x - i;
    *x_db = (1.0 - w) * (double)s->db[i] + w * (double)s->db[i + 1];
    *lin = (1.0 - w) * (double)s->lin[i] + w * (double)s->lin[i + 1];
}
