/* The live sidelink emulator behind cp-chemu, as a library driven by
 * injected time (the daemon's main owns the clock and the LCM socket).
 *
 * Contract (issue 4; DESIGN.md "cp-chemu"):
 * - OBUs publish every over-the-air message as cp_ota_packet_t on OTA_TX;
 *   sl_emu_on_ota_tx() queues it for its sender (fixed capacity per sender,
 *   overflow counted). Malformed or oversized messages and senders with no
 *   known helper/ego state are counted and logged, never fatal.
 * - Positions come from VEH_STATE_<id> (sl_emu_on_vehicle_state); roles
 *   helper and ego are OBU receivers, background vehicles are not.
 * - sl_emu_tick() is called once per 1 ms subframe. Each OBU runs Mode 4 SPS
 *   (sps.c) with a reservation of rsv_slots sub-channel slots per rri_ms:
 *   ceil(rsv_slots / S) resources of up to S sub-channels, each with its own
 *   counter and keep decision. A packet with rsv_slots = 0 rides on the
 *   current reservation (or asks for its own size when there is none).
 *   A packet occupies ceil(air_bytes * 8 / slot_bits) slots; each reserved
 *   occurrence carries the next slots of the sender's queue in order, so a
 *   packet fits in one subframe when it can, else its parts go on
 *   consecutive reserved occurrences, and it survives at a receiver only if
 *   every part does. Unused occurrences (reselect_after in a row) release a
 *   resource.
 * - With protect_peer (default) an OBU's selections avoid the subframes the
 *   addressee of its last unicast packet announced in its last 100 ms, so a
 *   streaming helper does not transmit whenever its ego does.
 * - With obu_pdb_ms set (the packet delay budget of the OBUs' traffic) an
 *   OBU's selection window ends obu_pdb_ms after the trigger (T2 >= 20 as
 *   36.213 allows), and a resource whose counter ran out is reselected when
 *   the sender's next packet arrives (36.321: resource reselection on new
 *   data), not in the middle of a queue. A sender that puts a burst on the
 *   air right after a periodic event (a camera frame) keeps its reservations
 *   within the budget after that event.
 * - Simulated background vehicles (bg_density veh/m on a straight road
 *   through the first OBU) send periodic packets with their own SPS, so the
 *   channel is loaded; they are UEs in the same sensing and interference.
 * - Every OBU part is decided at every OBU receiver with reception.c (HD ->
 *   SEN -> PRO -> COL, interference summed); survivors are delivered on
 *   OTA_RX_<receiver> (broadcast: every OBU receiver but the sender; unicast:
 *   only dst_id, though it interferes everywhere) at the modelled time, the
 *   end of the subframe of the last part plus proc_delay_ms, with
 *   deliver_utime set. In perfect mode nothing is lost; timing is the same.
 * - Once per stats period a cp_link_stats_t goes out on LINK_STATS.
 * No heap: every capacity below is a compile-time constant. */
#ifndef SL_EMU_H
#define SL_EMU_H

#include <stdint.h>

#include "cp_config.h"
#include "cp_limits.h"
#include "cp_link_stats_t.h"
#include "cp_msg_kind.h"
#include "cp_ota_packet_t.h"
#include "cp_rng.h"
#include "cp_seq.h"
#include "cp_vehicle_state_t.h"
#include "grid.h"
#include "pathloss.h"
#include "reception.h"
#include "sensing.h"
#include "sps.h"

#define SL_EMU_MAX_OBU     CP_MAX_VEHICLES  /* OBUs (helpers and the ego)        */
#define SL_EMU_QUEUE_CAP   32               /* packets queued per OBU            */
#define SL_EMU_MAX_RES     SL_SPS_MAX_T2    /* resources per RRI of one OBU      */
_Static_assert(SL_EMU_MAX_RES == CP_SL_MAX_RESOURCES, "cp-obu sizes its slot pool by CP_SL_MAX_RESOURCES");
#define SL_EMU_MAX_BG      2048             /* simulated background vehicles     */
#define SL_EMU_MAX_UE      (SL_EMU_MAX_OBU + SL_EMU_MAX_BG)
#define SL_EMU_MAX_TX_SF   512              /* transmissions in one subframe     */
#define SL_EMU_DELIV_CAP   512              /* decided packets awaiting delivery */
#define SL_EMU_SENSE_CAP   65536
#define SL_EMU_LATE_BIN_US 10               /* lateness histogram resolution     */
#define SL_EMU_LATE_BINS   10000            /* up to 100 ms                      */
#define SL_EMU_STATE_TIMEOUT_S 5.0          /* an OBU unheard for longer leaves  */
#define SL_EMU_SEL_PER_TICK 2               /* resource selections per OBU and
                                               subframe: bounds the tick's work */

_Static_assert(CP_MAX_VEHICLES <= 64, "receiver masks are 64-bit");

typedef struct {
    long long bandwidth_mhz;  /* 10 or 20                                */
    long long subchannels;    /* model S: 2 or 4                         */
    double tx_power_dbm;
    double sensing_dbm;
    double sigma_db;
    double prob_keep;
    long long reselect_after; /* unused reserved occurrences before release */
    double bg_density;        /* background vehicles per metre           */
    double bg_road_m;         /* background road length                  */
    long long bg_lanes;
    double bg_rate_hz;        /* 10, 20 or 50                            */
    long long bg_packet_bytes;
    double bg_speed_mps;
    double proc_delay_ms;     /* added to the end of the last subframe   */
    long long obu_pdb_ms;     /* OBU packet delay budget, 0 = none: T2 of
                                 their selections, taken when a packet arrives */
    int perfect;              /* deliver everything, same timing         */
    int protect_peer;         /* selections keep out of the subframes the
                                 OBU's last unicast addressee reserves      */
    long long seed;
    double stats_period_s;
    long long rt_priority;    /* SCHED_FIFO priority of the daemon, 0 = off */
    char lcm_url[CP_CFG_STRING_MAX];
    char log_level[CP_CFG_STRING_MAX];
} sl_emu_cfg_t;

/* The config table (name, type, range, default, help) over sl_emu_cfg_t. */
extern const cp_cfg_entry_t sl_emu_cfg_table[];
extern const size_t sl_emu_cfg_table_n;

typedef struct {
    cp_ota_packet_t pkt;
    int64_t arrival_sf;
    int slots;           /* sub-channel slots of the whole packet   */
    int sent_slots;      /* slots already on the air                */
    uint64_t alive;      /* receivers (OBU index bits) still intact */
    uint8_t cause[SL_EMU_MAX_OBU];  /* first loss cause per receiver   */
    uint8_t kind;        /* its inner message type (cp_msg_kind.h)  */
} sl_emu_qent_t;

typedef struct {
    int64_t decided, lost;
} sl_emu_link_count_t;

typedef struct {
    int used;
    int vehicle_id;
    int role;
    double x, y, vx, vy;       /* last state, and velocity for extrapolation */
    int64_t state_ns;          /* monotonic time of the last state           */
    /* SPS reservation */
    int n_res, l_subch, rri_ms, rsv_slots;
    int peer_id;               /* addressee of its last unicast packet, -1 none */
    sl_sps_mac_t res[SL_EMU_MAX_RES];
    int unused[SL_EMU_MAX_RES];
    int select_open;           /* with a delay budget: selections triggered by
                                  a packet's arrival still running          */
    /* queue */
    sl_emu_qent_t q[SL_EMU_QUEUE_CAP];
    int q_head, q_len;
    int64_t overflow;
    int64_t tx_packets;
    cp_seq_track_t tx_seq;     /* its OTA_TX numbers: gaps are bus loss */
    int64_t rx_seq;            /* deliveries published to it (ota rx_seq) */
    /* Its packets of each inner message type decided for each receiver
     * (OBU index), and those of them not delivered (ota link_seq, link_lost). */
    sl_emu_link_count_t link_count[CP_MSG_KINDS][SL_EMU_MAX_OBU];
} sl_emu_obu_t;

typedef struct {
    int64_t due_ns;               /* modelled delivery time (monotonic)     */
    uint64_t mask;                /* receivers (OBU index bits)             */
    cp_ota_packet_t pkt;
    sl_emu_link_count_t count[SL_EMU_MAX_OBU];   /* per receiver, before it */
} sl_emu_deliv_t;

typedef struct {
    int32_t tx_id, rx_id;
    double dist_sum;
    int32_t sent, delivered, lost[SL_RX_NOUTCOMES];
} sl_emu_link_t;

typedef void (*sl_emu_publish_fn)(void *ctx, const char *channel, const void *buf, int len);

typedef struct {
    sl_emu_cfg_t cfg;
    sl_grid_t grid;
    sl_sps_cfg_t sps;
    sl_sps_cfg_t sps_obu;     /* the OBUs': T2 = obu_pdb_ms when set */
    sl_pl_table_t pl;
    cp_rng_t rng;
    int64_t t0_ns;               /* monotonic time of subframe 0 */
    int64_t t0_wall_us;          /* wall clock at subframe 0     */
    int64_t sf;                  /* last ticked subframe         */
    /* UEs: [0, SL_EMU_MAX_OBU) OBU slots, then background vehicles */
    sl_emu_obu_t obu[SL_EMU_MAX_OBU];
    sl_ue_t ue[SL_EMU_MAX_UE];
    sl_txlog_t log[SL_EMU_MAX_UE];
    int64_t tx_at[SL_EMU_MAX_UE];
    /* background */
    int n_bg, bg_placed, bg_rri, bg_l;
    double bg_x0, bg_vx[SL_EMU_MAX_BG];
    int bg_phase[SL_EMU_MAX_BG];
    uint8_t bg_pending[SL_EMU_MAX_BG];
    sl_sps_mac_t bg_mac[SL_EMU_MAX_BG];
    /* per subframe */
    sl_tx_t txs[SL_EMU_MAX_TX_SF];
    int ntx;
    int tx_ue[SL_EMU_MAX_TX_SF];
    int tx_q[SL_EMU_MAX_TX_SF];           /* OBU queue slot of the part, -1 */
    double dist[SL_EMU_MAX_TX_SF];
    sl_sense_t sense[SL_EMU_SENSE_CAP];
    int64_t own[SL_TXLOG_CAP];
    sl_sps_work_t work;
    cp_msg_kinds_t kinds;        /* inner message types, by fingerprint */
    /* delivery ring */
    sl_emu_deliv_t deliv[SL_EMU_DELIV_CAP];
    int d_head, d_len;
    /* statistics */
    sl_emu_link_t links[CP_MAX_LINKS];
    int n_links;
    int64_t links_dropped;
    uint32_t late_hist[SL_EMU_LATE_BINS + 1];
    int64_t late_n, late_max_ns;
    double cbr_sum;
    int64_t cbr_n;
    float cbr_last;
    int64_t rx_malformed, rx_unknown, q_overflow, deliv_overflow, tx_overflow;
    int64_t delivered_total, sent_total;
    int64_t bus_lost, bus_gaps, bus_restarts;   /* OTA_TX numbers lost, gaps, restarts: all OBUs */
    int64_t stats_seq;
    int64_t next_stats_sf;
    cp_link_stats_t stats_msg;
    cp_ota_packet_t rx_scratch;
    uint8_t enc[CP_OTA_MAX_BYTES + 512];
    uint8_t stats_enc[sizeof(cp_link_stats_t) + 1024];
} sl_emu_t;

/* Fills cfg with the table defaults. */
void sl_emu_cfg_default(sl_emu_cfg_t *cfg);

/* 0, or CP_ERR_RANGE with a one-line reason in why (may be NULL). */
int sl_emu_cfg_check(const sl_emu_cfg_t *cfg, const char **why);

/* Initialises the emulator with subframe 0 at monotonic t0_ns (wall
 * t0_wall_us). Returns 0 or a negative cp_err_t. */
int sl_emu_init(sl_emu_t *e, const sl_emu_cfg_t *cfg, int64_t t0_ns, int64_t t0_wall_us);

/* A vehicle state (already decoded). */
void sl_emu_on_vehicle_state(sl_emu_t *e, const cp_vehicle_state_t *s, int64_t now_ns);

/* Raw bytes from OTA_TX. Returns 0 when queued, or a negative cp_err_t
 * (CP_ERR_DECODE malformed, CP_ERR_UNKNOWN unknown sender, CP_ERR_FULL queue
 * overflow); every case is counted. */
int sl_emu_on_ota_tx(sl_emu_t *e, const void *buf, int len);

/* Runs subframe sf (consecutive calls with sf increasing by one; a skipped
 * subframe is run late). now_ns is the monotonic time the tick started,
 * for the lateness statistics. Publishes deliveries and LINK_STATS via pub. */
void sl_emu_tick(sl_emu_t *e, int64_t sf, int64_t now_ns, sl_emu_publish_fn pub, void *ctx);

/* Monotonic time at which subframe sf starts. */
int64_t sl_emu_subframe_ns(const sl_emu_t *e, int64_t sf);

/* Lateness percentile (0..1) of the current period, in microseconds. */
double sl_emu_late_percentile_us(const sl_emu_t *e, double q);

#endif /* SL_EMU_H */
