/* on_ota end to end, through the OBU's public API over memq:// with fake
 * time (test/obu/obu_testbed.h): an ego (0) and two helpers (1, 2) run their
 * protocol on the testbed's air; every fuzz input is a burst of packets a
 * rogue node injects on OTA_RX_<dst>. Each packet record:
 *   u8 flags   bit 0-1: receiver (0 ego, 1 helper 1, 2 helper 2), bit 2: the
 *              bytes are a whole (possibly malformed) envelope, bits 3-7: ms
 *              of fake time to run afterwards
 *   u8 src     envelope sender id (0..255)
 *   u16 len    inner bytes (clipped to what is left)
 *   len bytes  the inner message (or the envelope)
 * The OBUs' state carries over from input to input, as on a real bus. */
#include <stdint.h>
#include <string.h>

#include "cp_channels.h"
#include "cp_lcm.h"
#include "cp_log.h"
#include "fuzz_util.h"
#include "obu_testbed.h"

static obu_t ego, h1, h2;
static testbed_t tb;
static int ready;
static cp_ota_packet_t pkt;
static uint8_t buf[CP_OTA_MAX_BYTES + 256];

static void setup(void)
{
    cp_log_init("fuzz", -1);   /* silent: the counters tell */
    obu_config_t cfg;
    if (cp_config_defaults(obu_config_table, obu_config_table_len, &cfg) != 0)
        abort();
    tb_init(&tb);
    if (tb_start(&tb, &ego, 0, OBU_ROLE_EGO, &cfg) != 0 || tb_start(&tb, &h1, 1, OBU_ROLE_HELPER, &cfg) != 0 ||
        tb_start(&tb, &h2, 2, OBU_ROLE_HELPER, &cfg) != 0)
        abort();
    tb_publish_state(&tb, 0, 0, 0, 10, 1);
    tb_publish_state(&tb, 1, 30, 1, 10, 0);
    tb_publish_state(&tb, 2, 60, 0, 10, 0);
    tb_run(&tb, 1500);   /* a request, Acks and a grant are on the air by now */
    ready = 1;
}

FZ_SETUP_ONCE(setup)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!ready)
        setup();
    fz_reader_t r = {data, size};
    for (int k = 0; k < 16 && r.n > 0; k++) {
        uint8_t flags = fz_u8(&r);
        int32_t src = fz_u8(&r);
        size_t len = fz_u16(&r);
        if (len > r.n)
            len = r.n;
        int dst = (flags & 3) % 3;
        char ch[CP_CHANNEL_MAX];
        cp_channel(ch, CP_CH_OTA_RX, dst);
        if (flags & 4) {
            (void)lcm_publish(tb.lc, ch, r.p, (unsigned)len);
        } else {
            if (len > CP_OTA_MAX_BYTES)
                len = CP_OTA_MAX_BYTES;
            memset(&pkt, 0, offsetof(cp_ota_packet_t, data));
            pkt.utime = tb.wall_us;
            pkt.src_id = src;
            pkt.dst_id = -1;
            pkt.seq = k;
            pkt.air_bytes = (int16_t)len;
            pkt.len = (int16_t)len;
            memcpy(pkt.data, r.p, len);
            (void)CP_PUBLISH(tb.lc, ch, cp_ota_packet_t, &pkt, buf, sizeof buf);
        }
        r.p += len;
        r.n -= len;
        tb_run(&tb, 1 + (flags >> 3));
    }
    return 0;
}
