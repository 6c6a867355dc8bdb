#include "obu_testbed.h"

#include <stdlib.h>
#include <string.h>

#include "cp_camera_frame_t.h"
#include "cp_channels.h"
#include "cp_lcm.h"
#include "cp_vehicle_state_t.h"
#include "jpeg_codec.h"

/* Frame buffers of the bench's OBUs: static like cp-obu's, touched only
 * where a role writes them. */
static obu_frames_t frame_pool[TB_MAX_OBUS];

static int64_t fake_clock(void *ctx)
{
    testbed_t *tb = ctx;
    if (tb->clock_ns < tb->mono_ns)
        tb->clock_ns = tb->mono_ns;
    int64_t now = tb->clock_ns;
    tb->clock_ns += tb->read_step_ns;
    tb->clock_reads++;
    return now;
}

static void on_tx(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    testbed_t *tb = user;
    (void)ch;
    cp_ota_packet_t p;
    if (cp_ota_packet_t_decode(rb->data, 0, (int)rb->data_size, &p) < 0)
        return;
    int src = TB_MAX_OBUS;
    for (int i = 0; i < tb->n; i++) {
        if (tb->obus[i]->ctx.id != p.src_id)
            continue;
        if (tb->muted[i])
            return;
        src = i;
    }
    int kind = cp_msg_kind(&tb->kinds, p.data, p.len);
    for (int i = 0; i < tb->n; i++) {
        int32_t dst = tb->obus[i]->ctx.id;
        if (dst == p.src_id)
            continue;
        int64_t link_seq = ++tb->link[src][i][kind].decided, link_lost = tb->link[src][i][kind].lost;
        if (tb->drop && tb->drop(tb->drop_ctx, &p, dst)) {
            tb->dropped++;
            tb->link[src][i][kind].lost++;
            continue;
        }
        char rx[CP_CHANNEL_MAX];
        cp_channel(rx, CP_CH_OTA_RX, dst);
        tb->relayed++;
        if (!tb->number_rx) {
            (void)lcm_publish(tb->lc, rx, rb->data, rb->data_size);
            continue;
        }
        p.rx_seq = ++tb->rx_seq[i];
        p.link_seq = link_seq;
        p.link_lost = link_lost;
        if (tb->bus_drop && tb->bus_drop(tb->bus_drop_ctx, &p, dst)) {
            tb->bus_dropped[i]++;
            continue;
        }
        (void)CP_PUBLISH(tb->lc, rx, cp_ota_packet_t, &p, tb->buf, sizeof tb->buf);
    }
}

void tb_init(testbed_t *tb)
{
    memset(tb, 0, sizeof *tb);
    tb->lc = lcm_create("memq://");
    tb->mono_ns = 1000 * CP_NS_PER_S;
    tb->wall_us = 1800000000LL * 1000000LL;
    tb->clock_ns = tb->mono_ns;
    tb->read_step_ns = 1000;
    (void)lcm_subscribe(tb->lc, CP_CH_OTA_TX, on_tx, tb);
}

void tb_fini(testbed_t *tb)
{
    for (int i = 0; i < tb->n; i++)
        obu_fini(tb->obus[i]);
    lcm_destroy(tb->lc);
}

int tb_start(testbed_t *tb, obu_t *o, int32_t id, obu_role_t role, const obu_config_t *cfg)
{
    if (tb->n >= TB_MAX_OBUS)
        return -1;
    obu_time_t t = {tb->mono_ns, tb->wall_us};
    int rc = obu_init(o, id, role, cfg, tb->lc, t, &frame_pool[tb->n]);
    if (rc != 0)
        return rc;
    obu_set_clock(o, fake_clock, tb);
    tb->obus[tb->n++] = o;
    return 0;
}

static void drain(testbed_t *tb)
{
    for (int guard = 0; guard < 100000; guard++) {
        obu_time_t t = {tb->mono_ns, tb->wall_us};
        for (int i = 0; i < tb->n; i++)
            obu_set_time(tb->obus[i], t);
        if (lcm_handle_timeout(tb->lc, 0) <= 0)
            return;
    }
}

void tb_publish_state(testbed_t *tb, int32_t id, double x, int lane, double speed, int8_t role)
{
    tb_publish_pose(tb, id, x, 3.5 * lane, 0.0, lane, speed, role);
}

void tb_publish_raw(testbed_t *tb, const char *channel, const void *data, int len)
{
    (void)lcm_publish(tb->lc, channel, data, (unsigned)len);
    drain(tb);
}

void tb_publish_pose(testbed_t *tb, int32_t id, double x, double y, double heading_rad, int lane, double speed,
                     int8_t role)
{
    cp_vehicle_state_t s;
    memset(&s, 0, sizeof s);
    s.utime = tb->wall_us;
    s.seq = tb->state_seq[(uint32_t)id % TB_SEQ_IDS]++;
    s.vehicle_id = id;
    s.role = role;
    s.x = x;
    s.y = y;
    s.heading_rad = heading_rad;
    s.lane = lane;
    s.speed_mps = speed;
    s.length_m = 4.5;
    s.width_m = 1.8;
    char ch[CP_CHANNEL_MAX];
    cp_channel(ch, CP_CH_VEH_STATE, id);
    if (tb->local_drop && tb->local_drop(tb->local_drop_ctx, ch, s.seq)) {
        tb->local_dropped++;
        return;
    }
    (void)CP_PUBLISH(tb->lc, ch, cp_vehicle_state_t, &s, tb->buf, sizeof tb->buf);
    drain(tb);
}

void tb_pattern(uint8_t *rgb, int w, int h, int seed)
{
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            uint8_t *p = rgb + ((size_t)y * (size_t)w + (size_t)x) * 3u;
            p[0] = (uint8_t)((x * 255) / w);
            p[1] = (uint8_t)((y * 255) / h);
            p[2] = (uint8_t)(((x / 32 + y / 32 + seed) & 1) ? 200 : 40);
        }
}

void tb_publish_camera(testbed_t *tb, int32_t id, int64_t frame_id, int w, int h, int seed)
{
    static jpeg_codec_t codec;
    static int codec_ready;
    if (!codec_ready && jpeg_codec_init(&codec) == 0)
        codec_ready = 1;
    uint8_t *rgb = malloc((size_t)w * (size_t)h * 3u);
    uint8_t *jpeg = malloc(512 * 1024);
    uint8_t *buf = malloc(600 * 1024);
    tb_pattern(rgb, w, h, seed);
    int len = jpeg_encode(&codec, rgb, w, w * 3, h, 85, jpeg, 512 * 1024);
    cp_camera_frame_t f;
    memset(&f, 0, sizeof f);
    f.utime = tb->wall_us;
    f.vehicle_id = id;
    f.seq = frame_id;
    f.frame_id = frame_id;
    f.capture_utime = tb->wall_us;
    f.camera.width = w;
    f.camera.height = h;
    f.camera.fx = f.camera.fy = 554.0;
    f.camera.cx = w / 2.0;
    f.camera.cy = h / 2.0;
    f.camera.pixel_m = 3e-6;
    f.jpeg_size = len;
    f.jpeg = jpeg;
    char ch[CP_CHANNEL_MAX];
    cp_channel(ch, CP_CH_CAM, id);
    if (tb->local_drop && tb->local_drop(tb->local_drop_ctx, ch, f.seq))
        tb->local_dropped++;
    else
        (void)CP_PUBLISH(tb->lc, ch, cp_camera_frame_t, &f, buf, 600 * 1024);
    drain(tb);
    free(rgb);
    free(jpeg);
    free(buf);
}

void tb_run(testbed_t *tb, int dt_ms)
{
    for (int s = 0; s < dt_ms; s++) {
        tb->mono_ns += CP_NS_PER_MS;
        tb->wall_us += 1000;
        drain(tb);
        for (int i = 0; i < tb->n; i++)
            obu_tick(tb->obus[i]);
        drain(tb);
    }
}

int tb_expected_image(jpeg_codec_t *c, const stripe_set_t *s, const uint8_t *src, const uint8_t *missing,
                      uint8_t *out)
{
    static uint8_t jpeg[256 * 1024];
    const size_t row = (size_t)s->width * 3u;
    memset(out, TB_FILL, row * (size_t)s->height);
    for (int k = 0; k < s->n; k++) {
        if (missing && missing[k])
            continue;
        int len = jpeg_encode(c, src + (size_t)s->y[k] * row, s->width, (int)row, s->h[k], s->quality[k], jpeg,
                              (int)sizeof jpeg);
        if (len < 0)
            return len;
        int w = 0, h = 0;
        int rc = jpeg_decode(c, jpeg, len, 1, out + (size_t)s->y[k] * row, s->width, s->h[k], &w, &h);
        if (rc != 0)
            return rc;
        if (w != s->width || h != s->h[k])
            return -1;
    }
    return 0;
}
