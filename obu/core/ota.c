#include "ota.h"

#include <string.h>

#include "cp_beacon_t.h"
#include "cp_err.h"
#include "cp_frame_fragment_t.h"
#include "cp_frame_manifest_t.h"
#include "cp_grant_t.h"
#include "cp_help_request_t.h"
#include "cp_object_list_t.h"

static uint8_t fp[OTA_OBJECT_LIST + 1][8];

static void put_be64(uint8_t *b, int64_t v)
{
    for (int i = 0; i < 8; i++)
        b[i] = (uint8_t)((uint64_t)v >> (56 - 8 * i));
}

void ota_init(void)
{
    put_be64(fp[OTA_BEACON], __cp_beacon_t_get_hash());
    put_be64(fp[OTA_HELP_REQUEST], __cp_help_request_t_get_hash());
    put_be64(fp[OTA_GRANT], __cp_grant_t_get_hash());
    put_be64(fp[OTA_FRAGMENT], __cp_frame_fragment_t_get_hash());
    put_be64(fp[OTA_MANIFEST], __cp_frame_manifest_t_get_hash());
    put_be64(fp[OTA_OBJECT_LIST], __cp_object_list_t_get_hash());
}

ota_kind_t ota_kind(const uint8_t *data, int len)
{
    if (!data || len < 8)
        return OTA_UNKNOWN;
    for (int k = OTA_BEACON; k <= OTA_OBJECT_LIST; k++)
        if (memcmp(data, fp[k], 8) == 0)
            return (ota_kind_t)k;
    return OTA_UNKNOWN;
}

const char *ota_kind_name(ota_kind_t k)
{
    static const char *const names[] = {"unknown", "beacon", "help_request", "grant", "fragment", "manifest", "object_list"};
    return (k >= OTA_UNKNOWN && k <= OTA_OBJECT_LIST) ? names[k] : "unknown";
}

int ota_wrap(cp_ota_packet_t *pkt, int32_t src, int32_t dst, int64_t seq, const void *inner,
             int len, int air_bytes, int rsv_slots, int rri_ms, int64_t now_wall)
{
    if (len < 0 || len > CP_OTA_PACKET_T_MAX_BYTES)
        return CP_ERR_FULL;
    pkt->utime = now_wall;
    pkt->src_id = src;
    pkt->dst_id = dst;
    pkt->seq = seq;
    pkt->priority = 4;
    pkt->deliver_utime = 0;
    pkt->air_bytes = (int16_t)air_bytes;
    pkt->rsv_slots = (int16_t)rsv_slots;
    pkt->rri_ms = (int16_t)rri_ms;
    pkt->len = (int16_t)len;
    memcpy(pkt->data, inner, (size_t)len);
    return CP_OK;
}
