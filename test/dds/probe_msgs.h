/* Deterministic test messages of every bridged type: the content is a
 * function of (seed, seq) only, so a receiver in another namespace can
 * rebuild what the sender sent and compare encoded bytes. Every field and
 * every array entry (valid or not) is filled; counts stay within capacity
 * and booleans are 0/1 (the DDS side has bool). Used by dds_probe and by
 * the converter unit tests. */
#ifndef PROBE_MSGS_H
#define PROBE_MSGS_H

#include <stdint.h>

#include "bridge_types.h"

/* Fills m (of type t) for (seed, seq). For the camera frame, jpeg must hold
 * jpeg_bytes bytes; m->camera_frame.jpeg points at it. */
void probe_fill(const cpb_type_t *t, uint64_t seed, int64_t seq, cpb_lcm_any_t *m, uint8_t *jpeg,
                int32_t jpeg_bytes);

/* Encodes m into buf (cap bytes); returns the length or -1. */
int probe_encode(const cpb_type_t *t, const cpb_lcm_any_t *m, uint8_t *buf, int cap);

#endif
