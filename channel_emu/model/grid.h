/* The sidelink resource grid: bandwidth, sub-channels, subframes, the TBS of
 * one sub-channel slot and the noise over its data RBs; docs/sidelink.md
 * sections 1.1 and 2.1 ("S = 4", "S = 2", "20 MHz"). */
#ifndef SL_GRID_H
#define SL_GRID_H

#include "bler.h"

#define SL_SUBFRAME_MS  1     /* one TTI                                   */
#define SL_MAX_SUBCH    8     /* sub-channels per subframe (20 MHz, S = 4) */

typedef struct {
    int bandwidth_mhz;      /* 10 or 20                                    */
    int n_rb;               /* 50 or 100                                   */
    int model_s;            /* S of the analytical model: 2 or 4           */
    int n_subch;            /* sub-channels per subframe: S (10 MHz), 2S (20) */
    int subch_rb;           /* RBs per sub-channel, PSCCH (2 RBs) included */
    int data_rb;            /* PSSCH RBs of a one-sub-channel packet       */
    int mcs;                /* MCS of every PSSCH                          */
    int slot_bits;          /* TBS of one sub-channel slot (bits)          */
    sl_bler_curve_t curve;  /* BLER curve of that MCS                      */
    double noise_dbm;       /* noise over data_rb (-95 dBm per 10 MHz, NF 9) */
} sl_grid_t;

/* Fills the grid for 10 or 20 MHz and S = 2 or 4. S = 4: 12-RB sub-channels,
 * 10 data RBs, MCS 9 (TBS 1544 bits), curve r0.7. S = 2: 14-RB sub-channels
 * ([O]), 12 data RBs, curve r0.5, MCS 8 (TBS 1672), the lowest MCS whose TBS
 * holds 190 B in 12 RBs (the spec's MCS 7 label gives 1480 < 1520 bits).
 * 20 MHz doubles the sub-channels and keeps the noise per RB. Returns 0 or
 * CP_ERR_RANGE. */
int sl_grid_init(sl_grid_t *g, int bandwidth_mhz, int model_s);

/* Sub-channel slots a transmission of bytes occupies: ceil(8 bytes / slot_bits),
 * at least 1. */
int sl_grid_slots(const sl_grid_t *g, int bytes);

/* Noise over the data RBs of a packet spanning l_subch adjacent sub-channels. */
double sl_grid_noise_dbm(const sl_grid_t *g, int l_subch);

#endif /* SL_GRID_H */
