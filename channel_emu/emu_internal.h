/* The emulator's internal seams between its files (emu.c and the
 * concerns it calls each subframe). Not part of the contract (emu.h). */
#ifndef SL_EMU_INTERNAL_H
#define SL_EMU_INTERNAL_H

#include "emu.h"

/* emu_config.c: the RRI of a packet rate. */
int sl_emu_rri_of_rate(double hz);

/* emu_tx.c */
int sl_emu_collect(sl_emu_t *e, int ue, int64_t now);
void sl_emu_note_pick(sl_emu_t *e, const sl_sps_pick_t *p);
void sl_emu_log_tx(sl_emu_t *e, int ue, int subch, int n_subch, int announce, int prio, int64_t sf);
int sl_emu_add_tx(sl_emu_t *e, int ue, int subch, int n_subch, double tx_dbm);
uint64_t sl_emu_intended(const sl_emu_t *e, int sender, const cp_ota_packet_t *p);
void sl_emu_obu_tx(sl_emu_t *e, int64_t sf);

/* emu_bg.c */
void sl_emu_place_background(sl_emu_t *e, double x, double y);
void sl_emu_bg_step(sl_emu_t *e, int64_t sf);
void sl_emu_bg_tx(sl_emu_t *e, int64_t sf);

/* emu_rx.c */
void sl_emu_receive(sl_emu_t *e, int64_t sf);
void sl_emu_deliver_due(sl_emu_t *e, int64_t now_ns, sl_emu_publish_fn pub, void *ctx);

/* emu_stats.c */
sl_emu_link_t *sl_emu_link_of(sl_emu_t *e, int tx_id, int rx_id);
/* Counts a packet of sender OBU s and inner type kind as decided for each
 * receiver in the bit mask `meant`, and delivered to those in `alive`
 * (ota link_seq, link_lost). */
void sl_emu_count_decided(sl_emu_t *e, int s, int kind, uint64_t meant, uint64_t alive);
void sl_emu_publish_stats(sl_emu_t *e, int64_t sf, sl_emu_publish_fn pub, void *ctx);

#endif /* SL_EMU_INTERNAL_H */
