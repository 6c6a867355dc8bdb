/* cp-sec-tool: makes the project's keys and certificates (tools/sec_keys.sh
 * runs it for a scenario) and prints certificates.
 *
 *   cp-sec-tool keygen OUT.key.pem
 *   cp-sec-tool ca --key CA.key.pem --out ca.cert [--days N]
 *   cp-sec-tool issue --ca-key CA.key.pem --ca-cert ca.cert --key V.key.pem --subject ID
 *                     --out ID.cert [--days N]
 *   cp-sec-tool show FILE.cert
 *
 * Certificates are valid from one day before now for --days days (365). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cp_err.h"
#include "cp_sec.h"

static int usage(void)
{
    fprintf(stderr, "usage: cp-sec-tool keygen OUT.key.pem\n"
                    "       cp-sec-tool ca --key CA.key.pem --out ca.cert [--days N]\n"
                    "       cp-sec-tool issue --ca-key CA.key.pem --ca-cert ca.cert --key V.key.pem "
                    "--subject ID --out ID.cert [--days N]\n"
                    "       cp-sec-tool show FILE.cert\n");
    return 2;
}

static const char *opt(int argc, char **argv, const char *name)
{
    for (int i = 2; i + 1 < argc; i++)
        if (strcmp(argv[i], name) == 0)
            return argv[i + 1];
    return NULL;
}

static int write_file(const char *path, const uint8_t *buf, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return CP_ERR_IO;
    int ok = fwrite(buf, 1, n, f) == n;
    ok = fclose(f) == 0 && ok;
    return ok ? CP_OK : CP_ERR_IO;
}

static void hex(const uint8_t *b, size_t n)
{
    for (size_t i = 0; i < n; i++)
        printf("%02x", b[i]);
}

static uint32_t valid_from(void) { return (uint32_t)(time(NULL) - 86400); }
static uint32_t valid_until(long days) { return (uint32_t)(time(NULL) + days * 86400); }

static int cmd_ca(int argc, char **argv, sec_hasher_t *h, long days)
{
    const char *key = opt(argc, argv, "--key"), *out = opt(argc, argv, "--out");
    if (!key || !out)
        return usage();
    sec_key_t *k = sec_key_load_pem(key);
    uint8_t cert[SEC_CERT_BYTES];
    /* A root names itself as issuer: the HashedId8 of its own encoding
     * cannot be inside it, so the field is zero. */
    int rc = k ? sec_cert_issue(h, k, NULL, k, SEC_CERT_ROOT, -1, valid_from(), valid_until(days), cert)
               : CP_ERR_IO;
    if (rc == CP_OK)
        rc = write_file(out, cert, sizeof cert);
    sec_key_free(k);
    if (rc != CP_OK)
        fprintf(stderr, "cp-sec-tool: ca: %s\n", cp_strerror(rc));
    return rc == CP_OK ? 0 : 1;
}

static int cmd_issue(int argc, char **argv, sec_hasher_t *h, long days)
{
    const char *ca_key = opt(argc, argv, "--ca-key"), *ca_cert = opt(argc, argv, "--ca-cert"),
               *key = opt(argc, argv, "--key"), *subject = opt(argc, argv, "--subject"),
               *out = opt(argc, argv, "--out");
    if (!ca_key || !ca_cert || !key || !subject || !out)
        return usage();
    char *end;
    long id = strtol(subject, &end, 10);
    if (*end || id < 0 || id > INT32_MAX) {
        fprintf(stderr, "cp-sec-tool: --subject must be a vehicle id >= 0\n");
        return 2;
    }
    uint8_t ca[SEC_CERT_BYTES], ca_id[SEC_HASHED_ID_BYTES], cert[SEC_CERT_BYTES];
    sec_key_t *ck = sec_key_load_pem(ca_key), *vk = sec_key_load_pem(key);
    sec_cert_t cc;
    int rc = ck && vk ? sec_cert_read_file(ca_cert, ca, &cc) : CP_ERR_IO;
    if (rc == CP_OK)
        rc = sec_cert_digest(h, ca, ca_id);
    if (rc == CP_OK)
        rc = sec_cert_issue(h, ck, ca_id, vk, SEC_CERT_VEHICLE, (int32_t)id, valid_from(), valid_until(days),
                            cert);
    if (rc == CP_OK)
        rc = write_file(out, cert, sizeof cert);
    sec_key_free(ck);
    sec_key_free(vk);
    if (rc != CP_OK)
        fprintf(stderr, "cp-sec-tool: issue: %s\n", cp_strerror(rc));
    return rc == CP_OK ? 0 : 1;
}

static int cmd_show(const char *path, sec_hasher_t *h)
{
    uint8_t b[SEC_CERT_BYTES], id[SEC_HASHED_ID_BYTES];
    sec_cert_t c;
    if (sec_cert_read_file(path, b, &c) != CP_OK || sec_cert_digest(h, b, id) != CP_OK) {
        fprintf(stderr, "cp-sec-tool: %s is not a certificate\n", path);
        return 1;
    }
    printf("kind %s subject %d valid %u..%u hashed_id ", c.kind == SEC_CERT_ROOT ? "root" : "vehicle",
           (int)c.subject_id, (unsigned)c.valid_from_s, (unsigned)c.valid_until_s);
    hex(id, sizeof id);
    printf(" issuer ");
    hex(c.issuer, sizeof c.issuer);
    printf(" key ");
    hex(c.public_key, sizeof c.public_key);
    printf("\n");
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 3)
        return usage();
    const char *d = opt(argc, argv, "--days");
    long days = d ? strtol(d, NULL, 10) : 365;
    if (days < 1 || days > 3650)
        return usage();
    sec_hasher_t *h = sec_hasher_new();
    if (!h)
        return 1;
    int rc;
    if (strcmp(argv[1], "keygen") == 0) {
        sec_key_t *k = sec_key_generate();
        rc = k && sec_key_save_pem(k, argv[2]) == CP_OK ? 0 : 1;
        if (rc)
            fprintf(stderr, "cp-sec-tool: keygen %s failed\n", argv[2]);
        sec_key_free(k);
    } else if (strcmp(argv[1], "ca") == 0) {
        rc = cmd_ca(argc, argv, h, days);
    } else if (strcmp(argv[1], "issue") == 0) {
        rc = cmd_issue(argc, argv, h, days);
    } else if (strcmp(argv[1], "show") == 0) {
        rc = cmd_show(argv[2], h);
    } else {
        rc = usage();
    }
    sec_hasher_free(h);
    return rc;
}
