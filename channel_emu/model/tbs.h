/* PSSCH transport block sizes (TS 36.213 Tables 8.6.1-1 and 7.1.7.2.1-1) and
 * the PSSCH RB count rule of 36.213 14.1.1.4C; docs/sidelink.md section 1. */
#ifndef SL_TBS_H
#define SL_TBS_H

#define SL_TBS_N_ITBS  27
#define SL_TBS_MAX_PRB 25

/* I_TBS for an MCS 0..28, or CP_ERR_RANGE. */
int sl_tbs_itbs(int mcs);
/* Modulation order used on the PSSCH, Q'm = min(4, Qm). */
int sl_tbs_qm(int mcs);
/* TBS in bits for an MCS and 1..SL_TBS_MAX_PRB PRBs, or CP_ERR_RANGE. */
int sl_tbs_bits(int mcs, int n_prb);
/* Largest 2^a 3^b 5^c <= l_subch * subch_rb (- 2 when PSCCH is adjacent). */
int sl_pssch_prb(int l_subch, int subch_rb, int adjacent);
/* Smallest PRB count whose TBS holds bits at that MCS, or CP_ERR_RANGE. */
int sl_tbs_min_prb(int mcs, int bits);

#endif /* SL_TBS_H */
