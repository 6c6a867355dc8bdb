/* Analytical model of LTE-V2X Mode 4 (Gonzalez-Martin et al., TVT 2019),
 * following docs/sidelink.md section 4 equation by equation; the
 * reference numbers are those of section 3.
 *
 * Numerics (where this file differs from [A] on purpose):
 * - P_R ~ N(mu_R, sigma^2) truncated at P_sen is integrated on a 0.1 dB grid
 *   as in [A]; the interference P_I ~ N(mu_I, sigma^2) on a grid of
 *   0.25 sigma over +-6 sigma. Instead of [A]'s PDF cross-correlation, p_SINR (eq. 17) is
 *   E_I[G(10 log10(10^(P_I/10) + 10^(N/10)))] with
 *   G(y) = E[BLER(P_R - y) | P_R >= P_sen] tabulated per distance.
 * - delta_PRO (eq. 13) uses the exact noise N, not [A]'s virtual -180 dBm
 *   interferer (docs/sidelink.md section 4, "Numerical artefact"), so it is up to
 *   3.5e-4 lower than the published curve at 400-450 m for S = 4. */
#include "sl_analytical.h"

#include <math.h>
#include <string.h>

#include "bler.h"
#include "cp_err.h"
#include "pathloss.h"

#define SPAN_M      1500         /* PSR support, eq. (29.1): x = -1500..1500 m */
#define NX          (2 * SPAN_M + 1)
#define NLAG        (2 * SPAN_M + 1)   /* R(Delta), Delta = 0..3000 m */
#define INTERF_SPAN_M 1000.0     /* interferers over +-1000 m ([A] Step2/3)  */
#define STEP_DB     0.1          /* grid of the power PDFs ([A] step_dB)     */
#define PR_SIGMAS   7.0          /* P_R grid upper end, in sigmas            */
#define PI_SIGMAS   6.0          /* P_I grid half-width, in sigmas           */
#define PI_STEP_SIGMA 0.25       /* P_I grid step, in sigmas (smooth integrand) */
#define NPI_MAX     49
#define NPR_MAX     2802         /* P_R grid points: 2 * 7 sigmas * 20 dB / 0.1 dB */
#define NG_MAX      4096         /* G(y) grid points                          */
#define T_RAISE_MAX 3000         /* Step-3 threshold raises of 0.1 dB         */
#define MAX_D_M     (3.0 * SPAN_M - INTERF_SPAN_M - 1.0)

typedef struct {
    sl_analytical_cfg_t c;
    double n_res, n_cand;        /* N, N_c (eq. 28) */
    double noise;                /* dBm over the data RBs */
    sl_bler_curve_t curve;
    double psr[NX];              /* PSR(x; P_sen), x = -1500..1500 */
    double beta;                 /* transmissions per metre and period: density x (1 + harq) */
    double spsr, ne2, na2, cbr, alpha;
    double t3, ne3, na3;
    int use3;
    double cc2[NLAG], cc3[NLAG]; /* C_c(Delta) of Step 2 and Step 3 */
} model_t;

static double phi(double z) { return 0.5 * erfc(-z / sqrt(2.0)); }

static double psr_at(const model_t *m, double x, double thr)
{
    return phi((m->c.tx_power_dbm - sl_pathloss_db(x) - thr) / m->c.shadow_sigma_db);
}

void sl_analytical_cfg_default(sl_analytical_cfg_t *cfg)
{
    cfg->density_veh_per_m = 0.1;
    cfg->rate_hz = 10.0;
    cfg->tx_power_dbm = 20.0;
    cfg->subchannels = 4;
    cfg->packet_bytes = 190;
    cfg->noise_dbm = NAN;
    cfg->sensing_dbm = -90.5;
    cfg->shadow_sigma_db = SL_SHADOW_SIGMA_DB;
    cfg->spsr_factor = 2.0;
    cfg->harq = 0;
}

int sl_analytical_cfg_check(const sl_analytical_cfg_t *c)
{
    if (!c)
        return CP_ERR_ARG;
    if (!(c->density_veh_per_m > 0.0 && c->density_veh_per_m <= 1.0) ||
        !(c->rate_hz >= 1.0 && c->rate_hz <= 100.0) ||
        !(c->tx_power_dbm >= -10.0 && c->tx_power_dbm <= 33.0) ||
        (c->subchannels != 2 && c->subchannels != 4) ||
        c->packet_bytes < 1 || c->packet_bytes > SL_ANALYTICAL_MAX_BYTES ||
        !(isnan(c->noise_dbm) || (c->noise_dbm >= -150.0 && c->noise_dbm <= -50.0)) ||
        !(c->sensing_dbm >= -130.0 && c->sensing_dbm <= -50.0) ||
        !(c->shadow_sigma_db > 0.0 && c->shadow_sigma_db <= 20.0) ||
        !(c->spsr_factor >= 0.5 && c->spsr_factor <= 4.0) || (c->harq != 0 && c->harq != 1))
        return CP_ERR_RANGE;
    return CP_OK;
}

/* Excluded resources for a sensed-vehicle count s, eqs. (29) and (33). */
static double excluded(double n, double s)
{
    double h = s / 2.0;
    double ne = h;
    int kmax = (int)floor(h);
    for (int k = 1; k <= kmax; k++) {
        double v = 1.0 - k / (n - h);
        ne += v > 0.0 ? v : 0.0;
    }
    return ne;
}

/* Sum of PSR(x; P_sen) over x = -1500..1500 m (eq. 29.1 without beta). */
static double psr_sum(const sl_analytical_cfg_t *c)
{
    double s = 0.0;
    for (int i = 0; i < NX; i++)
        s += phi((c->tx_power_dbm - sl_pathloss_db(i - SPAN_M) - c->sensing_dbm) /
                 c->shadow_sigma_db);
    return s;
}

/* CBR of eq. (34) for a density, from the PSR sum; -1 when overloaded. */
static double cbr_of(const sl_analytical_cfg_t *c, double sum, double beta)
{
    double n = c->subchannels * 1000.0 / c->rate_hz;
    double spsr = beta * sum;
    if (n - spsr / 2.0 <= 0.0)
        return -1.0;
    double ne = excluded(n, spsr);
    return ne < n ? ne / n : -1.0;
}

int sl_analytical_cbr(const sl_analytical_cfg_t *cfg, double *cbr)
{
    int rc = sl_analytical_cfg_check(cfg);
    if (rc < 0)
        return rc;
    if (!cbr)
        return CP_ERR_ARG;
    double v = cbr_of(cfg, psr_sum(cfg) * (1 + cfg->harq), cfg->density_veh_per_m);
    if (v < 0.0)
        return CP_ERR_RANGE;
    *cbr = v;
    return CP_OK;
}

int sl_analytical_density_for_cbr(const sl_analytical_cfg_t *cfg, double cbr,
                                  double *density_veh_per_m)
{
    int rc = sl_analytical_cfg_check(cfg);
    if (rc < 0)
        return rc;
    if (!density_veh_per_m)
        return CP_ERR_ARG;
    const double sum = psr_sum(cfg) * (1 + cfg->harq);   /* transmissions per vehicle */
    double lo = 1e-6, hi = 1.0;
    double chi = cbr_of(cfg, sum, hi);
    if (chi < 0.0) {   /* overloaded at 1 veh/m: the largest density that is not */
        double a = lo, b = hi;
        for (int i = 0; i < 60; i++) {
            double m = 0.5 * (a + b);
            if (cbr_of(cfg, sum, m) < 0.0)
                b = m;
            else
                a = m;
        }
        hi = a;
        chi = cbr_of(cfg, sum, hi);
    }
    if (!(cbr >= cbr_of(cfg, sum, lo) && cbr <= chi))
        return CP_ERR_RANGE;
    for (int i = 0; i < 60; i++) {
        double m = 0.5 * (lo + hi);
        if (cbr_of(cfg, sum, m) < cbr)
            lo = m;
        else
            hi = m;
    }
    *density_veh_per_m = 0.5 * (lo + hi);
    return CP_OK;
}

/* Everything that depends on the configuration only (eqs. 22, 26-34). */
static int model_prep(model_t *m, const sl_analytical_cfg_t *cfg)
{
    int rc = sl_analytical_cfg_check(cfg);
    if (rc < 0)
        return rc;
    m->c = *cfg;
    /* HARQ: each vehicle holds two reservations per period, so the
     * sensing, the exclusions and the interferers see twice the density */
    const double beta = cfg->density_veh_per_m * (1 + cfg->harq);
    m->beta = beta;
    m->n_res = cfg->subchannels * 1000.0 / cfg->rate_hz;             /* (28) */
    m->n_cand = 0.2 * m->n_res;
    int rbs = cfg->subchannels == 4 ? 10 : 12;
    m->curve = cfg->subchannels == 4 ? SL_BLER_R07 : SL_BLER_R05;
    m->noise = isnan(cfg->noise_dbm) ? -95.0 - 10.0 * log10(50.0 / rbs) : cfg->noise_dbm;

    double s = 0.0;
    for (int i = 0; i < NX; i++) {
        m->psr[i] = psr_at(m, i - SPAN_M, cfg->sensing_dbm);           /* (11) */
        s += m->psr[i];
    }
    m->spsr = beta * s;                                                /* (29.1) */
    if (m->n_res - m->spsr / 2.0 <= 0.0)
        return CP_ERR_RANGE;            /* more sensed vehicles than resources */
    m->ne2 = excluded(m->n_res, m->spsr);                              /* (29) */
    m->na2 = m->n_res - m->ne2;
    m->cbr = m->ne2 / m->n_res;                                        /* (34) */
    if (m->na2 <= 0.0)
        return CP_ERR_RANGE;
    m->alpha = m->cbr < 0.2 ? 0.0 : m->cbr <= 0.7 ? 2.0 * m->cbr - 0.4 : 1.0;  /* (22) */
    m->use3 = m->alpha < 1.0;

    /* Step 3 threshold raise, eqs. (32), (33). */
    m->t3 = cfg->sensing_dbm;
    m->ne3 = m->ne2;
    m->na3 = m->na2;
    if (m->use3) {
        int it;
        for (it = 0; it < T_RAISE_MAX; it++) {
            m->t3 = cfg->sensing_dbm + it * STEP_DB;
            double sn = 0.0;
            for (int i = 0; i < NX; i++)
                sn += psr_at(m, i - SPAN_M, m->t3);
            sn *= cfg->spsr_factor * beta;                              /* (32.1) */
            if (m->n_res - sn / 2.0 <= 0.0)
                continue;
            m->ne3 = excluded(m->n_res, sn);
            m->na3 = m->n_res - m->ne3;
            if (m->na3 >= m->n_cand)
                break;
        }
        if (it == T_RAISE_MAX)
            return CP_ERR_RANGE;
    }

    /* Autocorrelation R(Delta) (30.2) into cc2, then eqs. (30), (27), (26). */
    for (int lag = 0; lag < NLAG; lag++) {
        double r = 0.0;
        for (int i = 0; i + lag < NX; i++)
            r += m->psr[i] * m->psr[i + lag];
        m->cc2[lag] = r;
    }
    const double r0 = m->cc2[0];                                       /* (40) */
    const double n = m->n_res;
    for (int lag = 0; lag < NLAG; lag++) {
        double rr = m->cc2[lag] / r0;
        double ce2 = rr * (beta * m->ne2 * r0 / m->spsr - m->ne2 * m->ne2 / n) +
                     m->ne2 * m->ne2 / n;                              /* (30) */
        double ce3 = rr * (beta * m->ne3 * r0 / m->spsr - m->ne3 * m->ne3 / n) +
                     m->ne3 * m->ne3 / n;  /* Step-3 N_e with Step-2 S_PSR, R */
        double q2 = m->n_cand / m->na2, q3 = m->n_cand / m->na3;
        m->cc2[lag] = (n - 2.0 * m->ne2 + ce2) * q2 * q2;              /* (27), (26) */
        m->cc3[lag] = (n - 2.0 * m->ne3 + ce3) * q3 * q3;
    }
    return CP_OK;
}

/* Per-distance workspace: the truncated P_R grid and G(y). */
typedef struct {
    double g[NG_MAX];
    double b[NG_MAX + NPR_MAX];   /* BLER at P_sen - N + (i - ng + 1) * STEP_DB */
    int ng;
    double y0;
} gtab_t;

static double g_lookup(const gtab_t *gt, double y)
{
    double x = (y - gt->y0) / STEP_DB;
    if (x <= 0.0)
        return gt->g[0];
    int i = (int)x;
    if (i >= gt->ng - 1)
        return 1.0;   /* SINR below every P_R - 2 dB: BLER 1 */
    double w = x - i;
    return (1.0 - w) * gt->g[i] + w * gt->g[i + 1];
}

static void eval_point(const model_t *m, double d, sl_analytical_point_t *out, gtab_t *gt)
{
    const double sigma = m->c.shadow_sigma_db;
    const double psen = m->c.sensing_dbm;
    const double mu_r = m->c.tx_power_dbm - sl_pathloss_db(d);
    const double hd = m->c.rate_hz * (1 + m->c.harq) / 1000.0;          /* (7) */
    const double sen_pre = phi((psen - mu_r) / sigma);                  /* (10) */

    /* P_R grid: psen + j * STEP_DB, truncated normal weights. */
    double pr_w[NPR_MAX];
    int npr = (int)floor((mu_r + PR_SIGMAS * sigma - psen) / STEP_DB) + 1;
    if (npr > NPR_MAX)
        npr = NPR_MAX;
    double wsum = 0.0;
    for (int j = 0; j < npr; j++) {
        double z = (psen + j * STEP_DB - mu_r) / sigma;
        pr_w[j] = exp(-0.5 * z * z);
        wsum += pr_w[j];
    }
    double pro_pre = 1.0, col2 = 0.0, col3 = 0.0;
    if (npr > 0 && wsum > 0.0) {
        for (int j = 0; j < npr; j++)
            pr_w[j] /= wsum;
        pro_pre = 0.0;
        for (int j = 0; j < npr; j++)                                   /* (13) */
            pro_pre += pr_w[j] * sl_bler(m->curve, psen + j * STEP_DB - m->noise);

        /* G(y) from y = N up to the largest P_R + 2 dB. P_R and y share
         * the 0.1 dB step, so P_R_j - y_k depends on j - k only: one BLER
         * row b[], then a correlation. */
        gt->y0 = m->noise;
        gt->ng = (int)ceil((psen + (npr - 1) * STEP_DB + 2.0 - m->noise) / STEP_DB) + 2;
        if (gt->ng > NG_MAX)
            gt->ng = NG_MAX;
        const int off = gt->ng - 1;   /* b[j - k + off] */
        for (int i = 0; i < gt->ng + npr; i++)
            gt->b[i] = sl_bler(m->curve, psen - m->noise + (i - off) * STEP_DB);
        for (int k = 0; k < gt->ng; k++) {
            const double *bk = &gt->b[off - k];
            double g = 0.0;
            for (int j = 0; j < npr; j++)
                g += pr_w[j] * bk[j];
            gt->g[k] = g;
        }

        const double beta = m->beta;
        const int kmax = (int)lround(INTERF_SPAN_M * beta);
        const double nlin = pow(10.0, m->noise / 10.0);
        const double nc2 = m->n_cand * m->n_cand;
        const double tau = m->c.rate_hz;                       /* [A]: tau = lambda */
        const int npi = (int)(2.0 * PI_SIGMAS / PI_STEP_SIGMA) + 1;
        double pi_w[NPI_MAX], pw = 0.0;
        for (int j = 0; j < npi; j++) {
            double t = -PI_SIGMAS + j * PI_STEP_SIGMA;
            pi_w[j] = exp(-0.5 * t * t);
            pw += pi_w[j];
        }
        double prod2 = 1.0, prod3 = 1.0;
        for (int k = -kmax; k <= kmax; k++) {
            if (k == 0)
                continue;   /* the receiver itself */
            double xi = k / beta;
            double mu_i = m->c.tx_power_dbm - sl_pathloss_db(xi);
            double psin = 0.0;                                           /* (17) */
            for (int j = 0; j < npi; j++) {
                double pi_dbm = mu_i + sigma * (-PI_SIGMAS + j * PI_STEP_SIGMA);
                double y = 10.0 * log10(sl_dbm_to_mw(pi_dbm) + nlin);
                psin += pi_w[j] * g_lookup(gt, y);
            }
            psin /= pw;
            double pint = pro_pre < 1.0 ? (psin - pro_pre) / (1.0 - pro_pre) : 0.0; /* (18) */
            if (pint < 0.0)
                pint = 0.0;
            double die = fabs(xi + d);
            int lag = (int)lround(die);
            if (lag >= NLAG)
                lag = NLAG - 1;
            double ps2 = 1.0 - (1.0 - 1.0 / tau) * psr_at(m, die, psen);          /* (24) */
            prod2 *= 1.0 - ps2 * m->cc2[lag] / nc2 * pint;                  /* (23), (15) */
            if (m->use3) {
                double ps3 = 1.0 - (1.0 - 1.0 / tau) * psr_at(m, die, m->t3);
                prod3 *= 1.0 - ps3 * m->cc3[lag] / nc2 * pint;              /* (31), (15) */
            }
        }
        col2 = 1.0 - prod2;                                                 /* (14) */
        col3 = m->use3 ? 1.0 - prod3 : 0.0;
    }
    const double keep = (1.0 - hd) * (1.0 - sen_pre) * (1.0 - pro_pre);
    out->p_hd = hd;                                                         /* (6.1) */
    out->p_sen = sen_pre * (1.0 - hd);                                      /* (6.2) */
    out->p_pro = pro_pre * (1.0 - hd) * (1.0 - sen_pre);                    /* (6.3) */
    out->p_col = m->alpha * col2 * keep + (1.0 - m->alpha) * col3 * keep;   /* (6.4), (6.5), (21) */
    out->pdr = 1.0 - out->p_hd - out->p_sen - out->p_pro - out->p_col;      /* (6) */
    out->cbr = m->cbr;
    if (m->c.harq) {
        /* lost only if both attempts fail; shadowing, half duplex and the
         * interferers are independent between the two subframes, and the
         * loss keeps the cause of the attempt that decides it */
        const double loss = 1.0 - out->pdr;
        out->p_hd *= loss;
        out->p_sen *= loss;
        out->p_pro *= loss;
        out->p_col *= loss;
        out->pdr = 1.0 - loss * loss;
    }
}

/* One model set-up, then n points at distance_m[i] (or i * step when
 * distance_m is NULL). */
static int eval_points(const sl_analytical_cfg_t *cfg, const double *distance_m, double step,
                       int n, sl_analytical_point_t *out)
{
    for (int i = 0; distance_m && i < n; i++)
        if (!(distance_m[i] >= 0.0 && distance_m[i] <= MAX_D_M))
            return CP_ERR_RANGE;
    model_t m;
    gtab_t gt;
    int rc = model_prep(&m, cfg);
    if (rc < 0)
        return rc;
    for (int i = 0; i < n; i++)
        eval_point(&m, distance_m ? distance_m[i] : i * step, &out[i], &gt);
    return CP_OK;
}

int sl_analytical_eval(const sl_analytical_cfg_t *cfg, double distance_m,
                       sl_analytical_point_t *out)
{
    if (!cfg || !out)
        return CP_ERR_ARG;
    return eval_points(cfg, &distance_m, 0.0, 1, out);
}

int sl_analytical_eval_many(const sl_analytical_cfg_t *cfg, const double *distance_m, int n,
                            sl_analytical_point_t *out)
{
    if (!cfg || !distance_m || !out || n < 0)
        return CP_ERR_ARG;
    return eval_points(cfg, distance_m, 0.0, n, out);
}

int sl_analytical_table_init(sl_analytical_table_t *t, const sl_analytical_cfg_t *cfg)
{
    if (!t)
        return CP_ERR_ARG;
    t->valid = 0;
    if (!cfg)
        return CP_ERR_ARG;
    int rc = eval_points(cfg, NULL, SL_TABLE_STEP_M, SL_TABLE_N, t->pt);
    if (rc < 0)
        return rc;
    t->cfg = *cfg;
    t->valid = 1;
    return CP_OK;
}

int sl_analytical_table_point(const sl_analytical_table_t *t, double distance_m,
                              sl_analytical_point_t *out)
{
    if (!t || !out || !t->valid)
        return CP_ERR_STATE;
    double x = distance_m / SL_TABLE_STEP_M;
    if (!(x > 0.0))
        x = 0.0;   /* also NaN */
    if (x >= SL_TABLE_N - 1) {
        *out = t->pt[SL_TABLE_N - 1];
        return CP_OK;
    }
    int i = (int)x;
    double w = x - i;
    const sl_analytical_point_t *a = &t->pt[i], *b = &t->pt[i + 1];
    out->pdr = (1.0 - w) * a->pdr + w * b->pdr;
    out->p_hd = (1.0 - w) * a->p_hd + w * b->p_hd;
    out->p_sen = (1.0 - w) * a->p_sen + w * b->p_sen;
    out->p_pro = (1.0 - w) * a->p_pro + w * b->p_pro;
    out->p_col = (1.0 - w) * a->p_col + w * b->p_col;
    out->cbr = a->cbr;
    return CP_OK;
}

double sl_analytical_table_per(const sl_analytical_table_t *t, double distance_m)
{
    sl_analytical_point_t p;
    if (sl_analytical_table_point(t, distance_m, &p) < 0)
        return 1.0;
    return 1.0 - p.pdr;
}
