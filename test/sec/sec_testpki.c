#define _DEFAULT_SOURCE /* mkdtemp */
#include "sec_testpki.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cp_err.h"

static int write_file(const char *path, const uint8_t *b, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    int ok = fwrite(b, 1, n, f) == n;
    return fclose(f) == 0 && ok ? 0 : -1;
}

static int read_file(const char *path, uint8_t *b, size_t n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    size_t got = fread(b, 1, n, f);
    fclose(f);
    return got == n ? 0 : -1;
}

int sec_testpki_add(const sec_testpki_t *p, int32_t id, uint32_t from_s, uint32_t until_s)
{
    char path[320];
    uint8_t ca[SEC_CERT_BYTES], ca_id[SEC_HASHED_ID_BYTES], cert[SEC_CERT_BYTES];
    sec_hasher_t *h = sec_hasher_new();
    (void)snprintf(path, sizeof path, "%s/ca.key.pem", p->dir);
    sec_key_t *ck = sec_key_load_pem(path), *vk = sec_key_generate();
    (void)snprintf(path, sizeof path, "%s/ca.cert", p->dir);
    int rc = h && ck && vk && read_file(path, ca, sizeof ca) == 0 ? 0 : -1;
    if (rc == 0)
        rc = sec_cert_digest(h, ca, ca_id) == CP_OK &&
                     sec_cert_issue(h, ck, ca_id, vk, SEC_CERT_VEHICLE, id, from_s, until_s, cert) == CP_OK
                 ? 0
                 : -1;
    (void)snprintf(path, sizeof path, "%s/%d.key.pem", p->dir, (int)id);
    if (rc == 0)
        rc = sec_key_save_pem(vk, path) == CP_OK ? 0 : -1;
    (void)snprintf(path, sizeof path, "%s/%d.cert", p->dir, (int)id);
    if (rc == 0)
        rc = write_file(path, cert, sizeof cert);
    sec_key_free(ck);
    sec_key_free(vk);
    sec_hasher_free(h);
    return rc;
}

int sec_testpki_make(sec_testpki_t *p, const int32_t *ids, int n, uint32_t from_s, uint32_t until_s)
{
    char path[320];
    uint8_t cert[SEC_CERT_BYTES];
    const char *tmp = getenv("TMPDIR");
    (void)snprintf(p->dir, sizeof p->dir, "%s/cpobu-sec-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(p->dir))
        return -1;
    p->valid_from_s = from_s;
    p->valid_until_s = until_s;
    sec_hasher_t *h = sec_hasher_new();
    sec_key_t *ck = sec_key_generate();
    int rc = h && ck && sec_cert_issue(h, ck, NULL, ck, SEC_CERT_ROOT, -1, from_s, until_s, cert) == CP_OK ? 0 : -1;
    (void)snprintf(path, sizeof path, "%s/ca.key.pem", p->dir);
    if (rc == 0)
        rc = sec_key_save_pem(ck, path) == CP_OK ? 0 : -1;
    (void)snprintf(path, sizeof path, "%s/ca.cert", p->dir);
    if (rc == 0)
        rc = write_file(path, cert, sizeof cert);
    sec_key_free(ck);
    sec_hasher_free(h);
    for (int i = 0; rc == 0 && i < n; i++)
        rc = sec_testpki_add(p, ids[i], from_s, until_s);
    return rc;
}

void sec_testpki_remove(sec_testpki_t *p)
{
    char path[600];
    DIR *d = opendir(p->dir);
    if (!d)
        return;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.')
            continue;
        (void)snprintf(path, sizeof path, "%s/%s", p->dir, e->d_name);
        (void)unlink(path);
    }
    closedir(d);
    (void)rmdir(p->dir);
}
