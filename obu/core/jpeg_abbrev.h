/* Abbreviated JPEG stripes, after RTP/JPEG (RFC 2435): the sender drops the
 * APP0, DQT and DHT segments of each stripe (~600 bytes, identical in every
 * stripe coded at one quality) and sends the quality instead; the receiver
 * rebuilds the tables by coding a tiny image at that quality with the same
 * encoder settings, and splices them back in. Works because the encoder uses
 * the standard Huffman tables and quality-scaled standard quantisation
 * tables (no optimised tables), with 4:2:0 subsampling. */
#ifndef OBU_JPEG_ABBREV_H
#define OBU_JPEG_ABBREV_H

#include <stdint.h>

#include "jpeg_codec.h"

#define JPEG_TABLES_MAX 1024   /* APP0 + DQT + DHT of one quality */

typedef struct {
    int len[101];                       /* 0 = not built yet */
    uint8_t bytes[101][JPEG_TABLES_MAX];
} jpeg_tables_t;

/* Copies jpeg without its APP0/DQT/DHT segments into out (cap bytes).
 * Returns the new length, or CP_ERR_DECODE (not a baseline JPEG we made),
 * CP_ERR_FULL (does not fit). */
int jpeg_abbreviate(const uint8_t *jpeg, int len, uint8_t *out, int cap);

/* Rebuilds a full JPEG from an abbreviated one coded at quality. tables is a
 * cache owned by the caller (filled on first use of a quality). Returns the
 * length written to out, or a negative cp_err_t. */
int jpeg_restore(jpeg_tables_t *tables, jpeg_codec_t *c, int quality, const uint8_t *abbrev, int len,
                 uint8_t *out, int cap);

#endif
