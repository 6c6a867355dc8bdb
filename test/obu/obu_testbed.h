/* A test bench for OBUs in one process: one memq:// bus, fake time, an
 * "air" that copies every OTA_TX packet to each other OBU's OTA_RX channel
 * (optionally dropping some), and helpers to publish vehicle states and
 * camera frames. */
#ifndef OBU_TESTBED_H
#define OBU_TESTBED_H

#include <lcm/lcm.h>
#include <stdint.h>

#include "cp_msg_kind.h"
#include "jpeg_codec.h"
#include "obu.h"
#include "stripes.h"

#define TB_MAX_OBUS 6
#define TB_SEQ_IDS 256   /* vehicle ids numbered apart (id modulo this) */

/* Return non-zero to drop the packet from src to dst. */
typedef int (*tb_drop_fn)(void *ctx, const cp_ota_packet_t *p, int32_t dst);
/* Return non-zero to drop a numbered local message (VEH_STATE_<id>, CAM_<id>). */
typedef int (*tb_local_drop_fn)(void *ctx, const char *channel, int64_t seq);

typedef struct {
    lcm_t *lc;
    int64_t mono_ns, wall_us;
    /* The OBUs' duration clock (obu_t.clock): never behind mono_ns and
     * read_step_ns later on every read, so phase timings inside one step are
     * real durations (default 1 us a read; a test makes the clock slow to
     * force a late decision). */
    int64_t clock_ns, read_step_ns;
    int64_t clock_reads;
    int n;
    obu_t *obus[TB_MAX_OBUS];
    tb_drop_fn drop;
    void *drop_ctx;
    int64_t relayed, dropped;
    /* Numbering as cp-chemu does (ota rx_seq per receiver; link_seq and
     * link_lost per sender, receiver and inner type, lost: what `drop`
     * dropped), and a bus that loses numbered deliveries (bus_drop, as a
     * full socket buffer would). Senders that are not bench OBUs share the
     * last row. */
    int number_rx;
    int64_t rx_seq[TB_MAX_OBUS];
    cp_msg_kinds_t kinds;
    struct {
        int64_t decided, lost;
    } link[TB_MAX_OBUS + 1][TB_MAX_OBUS][CP_MSG_KINDS];
    tb_drop_fn bus_drop;
    void *bus_drop_ctx;
    int64_t bus_dropped[TB_MAX_OBUS];
    /* Vehicle states numbered per vehicle as cp-world does (camera frames
     * carry seq = frame_id), and a bus that loses some of them. */
    int64_t state_seq[TB_SEQ_IDS];
    tb_local_drop_fn local_drop;
    void *local_drop_ctx;
    int64_t local_dropped;
    int muted[TB_MAX_OBUS];      /* an OBU whose transmissions vanish */
    uint8_t buf[4096];
} testbed_t;

void tb_init(testbed_t *tb);
void tb_fini(testbed_t *tb);
/* Starts o as vehicle id in the given role on the bench: obu_init at the
 * bench's time with frame buffers from the bench's static pool (what
 * cp-obu's main owns), then the bench's fake clock. Returns obu_init's
 * result. */
int tb_start(testbed_t *tb, obu_t *o, int32_t id, obu_role_t role, const obu_config_t *cfg);
void tb_publish_state(testbed_t *tb, int32_t id, double x, int lane, double speed, int8_t role);
/* The same with a free pose: world y and heading (rad). */
void tb_publish_pose(testbed_t *tb, int32_t id, double x, double y, double heading_rad, int lane, double speed,
                     int8_t role);
/* Publishes len raw bytes on a channel and dispatches them at the bench's time. */
void tb_publish_raw(testbed_t *tb, const char *channel, const void *data, int len);
/* Publishes a camera frame of a synthetic w x h image (pattern by seed). */
void tb_publish_camera(testbed_t *tb, int32_t id, int64_t frame_id, int w, int h, int seed);
/* Advances fake time by dt_ms in 1 ms steps, dispatching and ticking. */
void tb_run(testbed_t *tb, int dt_ms);
/* Synthetic RGB image used by tb_publish_camera. */
void tb_pattern(uint8_t *rgb, int w, int h, int seed);

/* Value of every channel of a row no received stripe covers (reassembly.h:
 * rows of missing stripes stay mid-grey). */
#define TB_FILL 128
/* The image reassembly must produce from the stripe set s cut from src
 * (s->width x s->height RGB): each stripe not marked in missing (NULL: none
 * missing) is encoded here as a full JPEG from its source rows at its own
 * quality and decoded into its rows; every other row is TB_FILL. Independent
 * of the abbreviated fragments the helper sends. Returns 0 or a cp_err_t. */
int tb_expected_image(jpeg_codec_t *c, const stripe_set_t *s, const uint8_t *src, const uint8_t *missing,
                      uint8_t *out);

#endif
