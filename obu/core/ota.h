/* The over-the-air envelope: wraps one encoded inner message into an
 * ota_packet_t and tells the inner type of a received one by its LCM
 * fingerprint (the first 8 bytes of every LCM encoding). */
#ifndef OBU_OTA_H
#define OBU_OTA_H

#include <stdint.h>

#include "cp_ota_packet_t.h"

typedef enum {
    OTA_UNKNOWN = 0,
    OTA_BEACON,
    OTA_HELP_REQUEST,
    OTA_GRANT,
    OTA_FRAGMENT,
    OTA_MANIFEST,         /* frame_manifest_t (security on, obu_sec.h) */
    OTA_OBJECT_LIST       /* object_list_t, its air encoding (cp_object_list.h) */
} ota_kind_t;

/* Fingerprint bytes are computed once (ota_init) so classification is a
 * memcmp, not a hash walk per packet. */
void ota_init(void);
ota_kind_t ota_kind(const uint8_t *data, int len);
const char *ota_kind_name(ota_kind_t k);

/* Fills pkt around an already encoded inner message (len bytes in inner).
 * air_bytes is what the transmission occupies on the air. Returns 0 or
 * CP_ERR_FULL when the inner message does not fit. */
int ota_wrap(cp_ota_packet_t *pkt, int32_t src, int32_t dst, int64_t seq, const void *inner,
             int len, int air_bytes, int rsv_slots, int rri_ms, int64_t now_wall);

#endif
