/* BLER versus SNR/SINR of 190-byte transport blocks over the V2V channel
 * (3GPP R1-160284 via [A] get_BLER.m); docs/sidelink.md section 1, the
 * "BLER vs SNR/SINR" table. Linear interpolation in the linear-BLER domain,
 * 1 below -2 dB, 1e-4 above 20 dB. */
#ifndef SL_BLER_H
#define SL_BLER_H

typedef enum {
    SL_BLER_R07 = 0,   /* QPSK r = 0.7, 10 data RBs (S = 4) */
    SL_BLER_R05 = 1,   /* QPSK r = 0.5, 12 data RBs (S = 2) */
    SL_BLER_NCURVES
} sl_bler_curve_t;

/* Block error rate at an SINR in dB; an unknown curve gives 1. */
double sl_bler(sl_bler_curve_t curve, double sinr_db);

#endif /* SL_BLER_H */
