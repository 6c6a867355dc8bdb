#include "obu_tx.h"

#include "beacon.h"
#include "cp_channels.h"
#include "cp_err.h"
#include "cp_lcm.h"
#include "cp_time.h"
#include "ota.h"

void obu_tx_init(obu_ctx_t *c)
{
    c->tx.next_beacon_ns = c->now.mono_ns + cp_rng_range(&c->rng, 0, c->cfg.beacon_period_ms * CP_NS_PER_MS);
}

void obu_tx_reservation(const obu_ctx_t *c, int *rsv_slots, int *rri_ms)
{
    int S = (int)c->cfg.sl_subchannels;
    int rsv = S;
    if (c->tx.stream_slots > 0)
        rsv += (c->tx.stream_slots + S - 1) / S * S;
    *rsv_slots = rsv;
    *rri_ms = (int)c->cfg.beacon_period_ms;
}

void obu_tx_set_stream_slots(obu_ctx_t *c, int slots) { c->tx.stream_slots = slots > 0 ? slots : 0; }

/* Signs (obu_sec.h: not fragments, not with security off), wraps, publishes.
 * The signature's bytes are air bytes too. */
static int send_sealed(obu_ctx_t *c, int32_t dst, const void *inner, int len, int air_bytes, int with_cert)
{
    obu_tx_t *t = &c->tx;
    int rsv_slots, rri_ms;
    const uint8_t *out;
    int out_len;
    int rc = obu_sec_seal(c, dst, inner, len, with_cert, &out, &out_len);
    if (rc != CP_OK) {
        c->cnt.tx_errors++;
        return rc;
    }
    air_bytes += out_len - len;
    obu_tx_reservation(c, &rsv_slots, &rri_ms);
    rc = ota_wrap(&t->ota, c->id, dst, t->ota_seq, out, out_len, air_bytes, rsv_slots, rri_ms, c->now.wall_us);
    if (rc == CP_OK)
        rc = CP_PUBLISH(c->lc, CP_CH_OTA_TX, cp_ota_packet_t, &t->ota, t->buf, sizeof t->buf);
    if (rc != CP_OK) {
        c->cnt.tx_errors++;
        return rc;
    }
    t->ota_seq++;
    c->cnt.tx_packets++;
    c->cnt.tx_bytes += air_bytes;
    return CP_OK;
}

int obu_tx_send(obu_ctx_t *c, int32_t dst, const void *inner, int len, int air_bytes)
{
    return send_sealed(c, dst, inner, len, air_bytes, 0);
}

/* The skip rule, for every control message sent. */
static void took_beacon_place(obu_ctx_t *c)
{
    if (c->tx.skip_beacons < 2)
        c->tx.skip_beacons++;
}

/* Control messages carry the whole certificate: a receiver must not miss a
 * request or a grant for want of it. */
int obu_tx_control(obu_ctx_t *c, const void *inner, int len)
{
    int rc = send_sealed(c, CP_OTA_PACKET_T_BROADCAST, inner, len, len, 1);
    if (rc == CP_OK)
        took_beacon_place(c);
    return rc;
}

static int send_beacon(obu_ctx_t *c, int64_t request_id, int32_t ego_id, int64_t demand_bits, int with_cert)
{
    beacon_info_t info = {
        .vehicle_id = c->id,
        .utime = c->now.wall_us,
        .seq = c->tx.beacon_seq,
        .request_id = request_id,
        .ack_ego_id = ego_id,
        .volunteer = c->role == OBU_ROLE_HELPER && c->cfg.volunteer,
        .visual_range_m = obu_visual_range(c),
        .tx_power_dbm = c->cfg.tx_power_dbm,
        .mean_delay_ms = c->cfg.base_delay_ms,
        .demand_bits = demand_bits,
        .link_expected = 0,
        .link_received = 0,
    };
    const nbr_entry_t *ego = ego_id >= 0 ? nbr_live(&c->nb, ego_id, c->now.mono_ns, obu_silent_ns(c)) : NULL;
    if (ego)
        link_est_counts(&ego->link, &info.link_expected, &info.link_received);
    cp_beacon_t b;
    beacon_build(&b, &c->self, &info);
    int len = cp_beacon_t_encode(c->tx.inner, 0, (int)sizeof c->tx.inner, &b);
    if (len < 0)
        return CP_ERR_FULL;
    int rc = send_sealed(c, CP_OTA_PACKET_T_BROADCAST, c->tx.inner, len, len, with_cert);
    if (rc == CP_OK)
        c->tx.beacon_seq++;
    return rc;
}

int obu_tx_beacon(obu_ctx_t *c, int64_t demand_bits) { return send_beacon(c, -1, -1, demand_bits, 0); }

int obu_tx_ack(obu_ctx_t *c, int64_t request_id, int32_t ego_id, int64_t demand_bits)
{
    int rc = send_beacon(c, request_id, ego_id, demand_bits, 1);
    if (rc == CP_OK)
        took_beacon_place(c);
    return rc;
}

void obu_tx_align_beacon(obu_ctx_t *c, int64_t tol_ns)
{
    obu_tx_t *t = &c->tx;
    int64_t period = c->cfg.beacon_period_ms * CP_NS_PER_MS;
    int64_t ahead = t->next_beacon_ns - c->now.mono_ns;
    if (ahead <= tol_ns || ahead >= period - tol_ns)
        return;   /* due about now, or one just went */
    t->next_beacon_ns = c->now.mono_ns;
    t->beacons_aligned++;
}

int obu_tx_beacon_due(obu_ctx_t *c)
{
    obu_tx_t *t = &c->tx;
    if (c->now.mono_ns < t->next_beacon_ns)
        return 0;
    int due = 1;
    if (t->skip_beacons > 0) {
        t->skip_beacons--;
        due = 0;
    }
    int64_t period = c->cfg.beacon_period_ms * CP_NS_PER_MS;
    t->next_beacon_ns += period;
    if (t->next_beacon_ns <= c->now.mono_ns)   /* stalled: skip, do not burst */
        t->next_beacon_ns = c->now.mono_ns + period;
    return due;
}
