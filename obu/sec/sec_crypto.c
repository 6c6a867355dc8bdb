#include "sec_crypto.h"

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <openssl/core_names.h>
#include <openssl/evp.h>
#include <openssl/param_build.h>
#include <openssl/pem.h>

#include "cp_err.h"

struct sec_key {
    EVP_PKEY *pkey;
    EVP_PKEY_CTX *sign_ctx;    /* initialised once for signing (key pairs) */
    EVP_PKEY_CTX *verify_ctx;  /* initialised once for verifying */
};

struct sec_hasher {
    EVP_MD *sha256;
    EVP_MD_CTX *md;
};

sec_hasher_t *sec_hasher_new(void)
{
    sec_hasher_t *h = calloc(1, sizeof *h);
    if (!h)
        return NULL;
    h->sha256 = EVP_MD_fetch(NULL, "SHA256", NULL);
    h->md = EVP_MD_CTX_new();
    if (!h->sha256 || !h->md) {
        sec_hasher_free(h);
        return NULL;
    }
    return h;
}

void sec_hasher_free(sec_hasher_t *h)
{
    if (!h)
        return;
    EVP_MD_CTX_free(h->md);
    EVP_MD_free(h->sha256);
    free(h);
}

int sec_sha256(sec_hasher_t *h, const void *const parts[], const size_t lens[], int n,
               uint8_t out[SEC_DIGEST_BYTES])
{
    unsigned int olen = 0;
    if (!h || EVP_DigestInit_ex2(h->md, h->sha256, NULL) != 1)
        return CP_ERR_STATE;
    for (int i = 0; i < n; i++)
        if (lens[i] > 0 && EVP_DigestUpdate(h->md, parts[i], lens[i]) != 1)
            return CP_ERR_STATE;
    if (EVP_DigestFinal_ex(h->md, out, &olen) != 1 || olen != SEC_DIGEST_BYTES)
        return CP_ERR_STATE;
    return CP_OK;
}

/* Makes the contexts once, so signing and verifying do not set up per call. */
static sec_key_t *wrap(EVP_PKEY *pkey, int private_key)
{
    sec_key_t *k = calloc(1, sizeof *k);
    if (!k) {
        EVP_PKEY_free(pkey);
        return NULL;
    }
    k->pkey = pkey;
    k->verify_ctx = EVP_PKEY_CTX_new_from_pkey(NULL, pkey, NULL);
    if (!k->verify_ctx || EVP_PKEY_verify_init(k->verify_ctx) != 1)
        goto fail;
    if (private_key) {
        k->sign_ctx = EVP_PKEY_CTX_new_from_pkey(NULL, pkey, NULL);
        if (!k->sign_ctx || EVP_PKEY_sign_init(k->sign_ctx) != 1)
            goto fail;
    }
    return k;
fail:
    sec_key_free(k);
    return NULL;
}

static int is_p256(const EVP_PKEY *pkey)
{
    char group[32];
    size_t glen = 0;
    return EVP_PKEY_get_base_id(pkey) == EVP_PKEY_EC &&
           EVP_PKEY_get_utf8_string_param(pkey, OSSL_PKEY_PARAM_GROUP_NAME, group, sizeof group, &glen) ==
               1 &&
           strcmp(group, "prime256v1") == 0;
}

sec_key_t *sec_key_from_point(const uint8_t point[SEC_POINT_BYTES])
{
    if (!point || (point[0] != 0x02 && point[0] != 0x03))
        return NULL;
    char group[] = "prime256v1";
    uint8_t pt[SEC_POINT_BYTES];
    memcpy(pt, point, sizeof pt);
    OSSL_PARAM params[] = {
        OSSL_PARAM_construct_utf8_string(OSSL_PKEY_PARAM_GROUP_NAME, group, 0),
        OSSL_PARAM_construct_octet_string(OSSL_PKEY_PARAM_PUB_KEY, pt, sizeof pt),
        OSSL_PARAM_construct_end(),
    };
    EVP_PKEY *pkey = NULL;
    EVP_PKEY_CTX *pctx = EVP_PKEY_CTX_new_from_name(NULL, "EC", NULL);
    int ok = pctx && EVP_PKEY_fromdata_init(pctx) == 1 &&
             EVP_PKEY_fromdata(pctx, &pkey, EVP_PKEY_PUBLIC_KEY, params) == 1;
    EVP_PKEY_CTX_free(pctx);
    if (!ok) {
        EVP_PKEY_free(pkey);
        return NULL;
    }
    return wrap(pkey, 0);
}

sec_key_t *sec_key_generate(void)
{
    EVP_PKEY *pkey = EVP_EC_gen("P-256");
    return pkey ? wrap(pkey, 1) : NULL;
}

sec_key_t *sec_key_load_pem(const char *path)
{
    FILE *f = path ? fopen(path, "r") : NULL;
    if (!f)
        return NULL;
    EVP_PKEY *pkey = PEM_read_PrivateKey(f, NULL, NULL, NULL);
    fclose(f);
    if (!pkey || !is_p256(pkey)) {
        EVP_PKEY_free(pkey);
        return NULL;
    }
    return wrap(pkey, 1);
}

int sec_key_save_pem(const sec_key_t *k, const char *path)
{
    if (!k || !k->sign_ctx || !path)
        return CP_ERR_ARG;
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd < 0)
        return CP_ERR_IO;
    FILE *f = fdopen(fd, "w");
    if (!f) {
        close(fd);
        return CP_ERR_IO;
    }
    int ok = PEM_write_PrivateKey(f, k->pkey, NULL, NULL, 0, NULL, NULL) == 1;
    ok = (fclose(f) == 0) && ok;
    return ok ? CP_OK : CP_ERR_IO;
}

int sec_key_point(const sec_key_t *k, uint8_t point[SEC_POINT_BYTES])
{
    uint8_t raw[2 * 32 + 1];
    size_t len = 0;
    if (!k || EVP_PKEY_get_octet_string_param(k->pkey, OSSL_PKEY_PARAM_PUB_KEY, raw, sizeof raw, &len) != 1)
        return CP_ERR_STATE;
    if (len == SEC_POINT_BYTES && (raw[0] == 0x02 || raw[0] == 0x03)) {
        memcpy(point, raw, SEC_POINT_BYTES);
        return CP_OK;
    }
    if (len != sizeof raw || raw[0] != 0x04)
        return CP_ERR_STATE;
    point[0] = (uint8_t)(0x02 | (raw[64] & 1));   /* SEC 1 section 2.3.3: parity of y */
    memcpy(point + 1, raw + 1, 32);
    return CP_OK;
}

void sec_key_free(sec_key_t *k)
{
    if (!k)
        return;
    EVP_PKEY_CTX_free(k->sign_ctx);
    EVP_PKEY_CTX_free(k->verify_ctx);
    EVP_PKEY_free(k->pkey);
    free(k);
}

/* ---- ECDSA-Sig-Value ::= SEQUENCE { r INTEGER, s INTEGER } (DER) ------- */

/* One INTEGER into 32 big-endian bytes; returns bytes consumed or -1. */
static int der_int(const uint8_t *p, size_t len, uint8_t out[32])
{
    if (len < 2 || p[0] != 0x02)
        return -1;
    size_t n = p[1];
    if (n == 0 || n > 33 || n + 2 > len || (p[2] & 0x80))
        return -1;                                   /* negative or overlong */
    if (n > 1 && p[2] == 0x00 && !(p[3] & 0x80))
        return -1;                                   /* non-minimal */
    const uint8_t *v = p + 2;
    size_t vn = n;
    if (vn == 33) {
        if (v[0] != 0x00)
            return -1;
        v++;
        vn--;
    }
    memset(out, 0, 32);
    memcpy(out + (32 - vn), v, vn);
    return (int)(n + 2);
}

int sec_sig_der_to_raw(const uint8_t *der, size_t len, uint8_t raw[SEC_SIG_BYTES])
{
    if (!der || len < 2 || der[0] != 0x30 || der[1] != len - 2 || der[1] > 70)
        return CP_ERR_DECODE;
    int a = der_int(der + 2, len - 2, raw);
    if (a < 0)
        return CP_ERR_DECODE;
    int b = der_int(der + 2 + a, len - 2 - (size_t)a, raw + 32);
    if (b < 0 || (size_t)(2 + a + b) != len)
        return CP_ERR_DECODE;
    return CP_OK;
}

static size_t put_int(uint8_t *p, const uint8_t v[32])
{
    size_t skip = 0;
    while (skip < 31 && v[skip] == 0)
        skip++;
    size_t n = 32 - skip, pad = (v[skip] & 0x80) ? 1 : 0;
    p[0] = 0x02;
    p[1] = (uint8_t)(n + pad);
    if (pad)
        p[2] = 0x00;
    memcpy(p + 2 + pad, v + skip, n);
    return 2 + pad + n;
}

int sec_sig_raw_to_der(const uint8_t raw[SEC_SIG_BYTES], uint8_t der[72])
{
    size_t n = 2;
    n += put_int(der + n, raw);
    n += put_int(der + n, raw + 32);
    der[0] = 0x30;
    der[1] = (uint8_t)(n - 2);
    return (int)n;
}

int sec_sign_digest(sec_key_t *k, const uint8_t digest[SEC_DIGEST_BYTES], uint8_t sig[SEC_SIG_BYTES])
{
    uint8_t der[80];
    size_t len = sizeof der;
    if (!k || !k->sign_ctx || EVP_PKEY_sign(k->sign_ctx, der, &len, digest, SEC_DIGEST_BYTES) != 1)
        return CP_ERR_STATE;
    return sec_sig_der_to_raw(der, len, sig) == CP_OK ? CP_OK : CP_ERR_STATE;
}

int sec_verify_digest(sec_key_t *k, const uint8_t digest[SEC_DIGEST_BYTES],
                      const uint8_t sig[SEC_SIG_BYTES])
{
    uint8_t der[72];
    if (!k || !k->verify_ctx)
        return 0;
    int n = sec_sig_raw_to_der(sig, der);
    return EVP_PKEY_verify(k->verify_ctx, der, (size_t)n, digest, SEC_DIGEST_BYTES) == 1;
}
