/* Reception of one packet at one receiver with the error attribution of
 * docs/sidelink.md section 3 (mutually exclusive, eq. 6 order):
 * HD (the receiver transmits in that subframe) -> SEN (P_r = P_t - PL - X,
 * X ~ N(0, sigma^2), below P_sen) -> PRO (fails at BLER(SNR)) -> COL (fails
 * at BLER(SINR) with the interference of every other transmission in the
 * subframe summed over the overlapping sub-channels). One uniform u decides
 * PRO (u < BLER(SNR)) and COL (BLER(SNR) <= u < BLER(SINR)), so COL counts
 * exactly the losses interference adds. */
#ifndef SL_RECEPTION_H
#define SL_RECEPTION_H

#include "cp_rng.h"
#include "grid.h"
#include "pathloss.h"

typedef enum {
    SL_RX_OK = 0,
    SL_RX_HD = 1,
    SL_RX_SEN = 2,
    SL_RX_PRO = 3,
    SL_RX_COL = 4,
    SL_RX_NOUTCOMES
} sl_rx_outcome_t;

/* One transmission in the current subframe. */
typedef struct {
    double tx_dbm;
    int subch;      /* first sub-channel */
    int n_subch;    /* sub-channels it occupies */
} sl_tx_t;

typedef struct {
    const sl_grid_t *grid;
    double sensing_dbm;         /* P_sen, -90.5 dBm                 */
    double sigma_db;            /* shadowing, 3 dB                  */
    const sl_pl_table_t *pl;    /* NULL: exact path loss            */
} sl_rx_cfg_t;

typedef struct {
    double rx_dbm;      /* P_r of the wanted packet (NaN under HD) */
    double sinr_db;     /* SINR, NaN when not reached              */
    int n_interferers;  /* overlapping transmissions summed        */
} sl_rx_info_t;

/* Decides packet k of the n_tx transmissions of one subframe at a receiver;
 * dist_m[i] is the distance from transmitter i to the receiver (m), and
 * rx_transmitting says whether the receiver itself sends in this subframe.
 * info may be NULL. */
sl_rx_outcome_t sl_rx_decide(const sl_rx_cfg_t *cfg, const sl_tx_t *txs, int n_tx, int k,
                             const double *dist_m, int rx_transmitting, cp_rng_t *rng,
                             sl_rx_info_t *info);

/* The same decision once the powers are known: rx_dbm is the wanted
 * packet's shadowed received power, interf_mw the interference summed over
 * its sub-channels (0: none), u the packet's uniform draw. SEN if rx_dbm is
 * below P_sen, PRO if u < BLER(SNR), COL if u < BLER(SINR). The offline
 * highway uses it with one shadowing draw per transmitter and receiver
 * shared by every packet that receiver decodes in the subframe. info may
 * be NULL. */
sl_rx_outcome_t sl_rx_decide_sinr(const sl_rx_cfg_t *cfg, double rx_dbm, double noise_dbm,
                                  double interf_mw, double u, sl_rx_info_t *info);

/* Short name: "ok", "hd", "sen", "pro", "col". */
const char *sl_rx_outcome_name(sl_rx_outcome_t o);

#endif /* SL_RECEPTION_H */
