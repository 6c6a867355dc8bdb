/* Big-endian field access for the security layer's wire formats. */
#ifndef SEC_BYTES_H
#define SEC_BYTES_H

#include <stdint.h>

static inline uint32_t sec_get_be32(const uint8_t *b)
{
    return (uint32_t)b[0] << 24 | (uint32_t)b[1] << 16 | (uint32_t)b[2] << 8 | (uint32_t)b[3];
}

static inline void sec_put_be32(uint8_t *b, uint32_t v)
{
    b[0] = (uint8_t)(v >> 24);
    b[1] = (uint8_t)(v >> 16);
    b[2] = (uint8_t)(v >> 8);
    b[3] = (uint8_t)v;
}

static inline uint64_t sec_get_be64(const uint8_t *b)
{
    return (uint64_t)sec_get_be32(b) << 32 | sec_get_be32(b + 4);
}

static inline void sec_put_be64(uint8_t *b, uint64_t v)
{
    sec_put_be32(b, (uint32_t)(v >> 32));
    sec_put_be32(b + 4, (uint32_t)v);
}

#endif
