/* The inner message types of over-the-air envelopes, told apart by the
 * 8-byte LCM fingerprint that starts every encoding, as small indices: so
 * cp-chemu can count per type without knowing the types. Fixed capacity:
 * the first CP_MSG_KINDS - 1 fingerprints seen get their own index, every
 * later one (and a payload shorter than a fingerprint) shares the last. */
#ifndef CP_MSG_KIND_H
#define CP_MSG_KIND_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define CP_MSG_KINDS 8   /* the project has six over-the-air message types */
#define CP_MSG_FP_BYTES 8

typedef struct {
    uint8_t fp[CP_MSG_KINDS - 1][CP_MSG_FP_BYTES];
    int n;               /* fingerprints with their own index so far */
    int64_t shared;      /* payloads given the shared last index     */
} cp_msg_kinds_t;

/* All zero is a valid empty table, too. */
void cp_msg_kinds_init(cp_msg_kinds_t *k);

/* The index, in [0, CP_MSG_KINDS), of the type of the payload data[0..len). */
int cp_msg_kind(cp_msg_kinds_t *k, const uint8_t *data, int len);

#ifdef __cplusplus
}
#endif

#endif /* CP_MSG_KIND_H */
