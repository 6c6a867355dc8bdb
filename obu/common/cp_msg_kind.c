#include "cp_msg_kind.h"

#include <string.h>

void cp_msg_kinds_init(cp_msg_kinds_t *k)
{
    memset(k, 0, sizeof *k);
}

int cp_msg_kind(cp_msg_kinds_t *k, const uint8_t *data, int len)
{
    if (data && len >= CP_MSG_FP_BYTES) {
        for (int i = 0; i < k->n; i++)
            if (memcmp(k->fp[i], data, CP_MSG_FP_BYTES) == 0)
                return i;
        if (k->n < CP_MSG_KINDS - 1) {
            memcpy(k->fp[k->n], data, CP_MSG_FP_BYTES);
            return k->n++;
        }
    }
    k->shared++;
    return CP_MSG_KINDS - 1;
}
