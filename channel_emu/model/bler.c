/* BLER curves of docs/sidelink.md section 1 (points every 2 dB from -2 to
 * 20 dB). */
#include "bler.h"

#define BLER_NPTS 12
#define BLER_X0_DB (-2.0)
#define BLER_STEP_DB 2.0
#define BLER_FLOOR 1e-4

static const double bler_tab[SL_BLER_NCURVES][BLER_NPTS] = {
    /* r0.7 */ {1, 1, 0.9, 0.7, 0.4, 0.13, 0.045, 0.017, 0.007, 1e-3, 1e-3, 1e-3},
    /* r0.5 */ {1, 0.9, 0.7, 0.3, 0.09, 0.02, 0.002, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3},
};

double sl_bler(sl_bler_curve_t curve, double sinr_db)
{
    if ((unsigned)curve >= SL_BLER_NCURVES || !(sinr_db >= BLER_X0_DB))
        return 1.0;   /* also NaN */
    const double *t = bler_tab[curve];
    double x = (sinr_db - BLER_X0_DB) / BLER_STEP_DB;
    if (x > BLER_NPTS - 1)
        return BLER_FLOOR;   /* [A]'s 1e-6 dB ramp to the floor above 20 dB */
    int i = (int)x;
    if (i >= BLER_NPTS - 1)
        return t[BLER_NPTS - 1];
    double w = x - i;
    return (1.0 - w) * t[i] + w * t[i + 1];
}
