/* A throw-away PKI for the security tests: a CA and vehicle keys and
 * certificates in a fresh temporary folder, made with the library itself
 * (nothing secret is ever committed). */
#ifndef SEC_TESTPKI_H
#define SEC_TESTPKI_H

#include <stdint.h>

#include "cp_sec.h"

typedef struct {
    char dir[256];
    uint32_t valid_from_s, valid_until_s;
} sec_testpki_t;

/* Makes dir with ca.key.pem, ca.cert and <id>.key.pem, <id>.cert for each
 * of the n ids, valid from..until (seconds). Returns 0 or -1. */
int sec_testpki_make(sec_testpki_t *p, const int32_t *ids, int n, uint32_t from_s, uint32_t until_s);
/* Adds (or replaces) vehicle id's key and certificate, valid from..until. */
int sec_testpki_add(const sec_testpki_t *p, int32_t id, uint32_t from_s, uint32_t until_s);
/* Removes the folder and its files. */
void sec_testpki_remove(sec_testpki_t *p);

#endif
