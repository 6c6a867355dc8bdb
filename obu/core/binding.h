/* The helper's side of the request / Ack / grant protocol, per ego: which
 * requests it Acked, and which grants it may obey. A grant binds only when
 * it comes from an ego the helper Acked, names one of the requests it Acked
 * (request ids are random nonces, so they cannot be guessed ahead), carries
 * a grant sequence number above the last one obeyed for that request, and
 * stays within the slot pool one helper can reserve on the sidelink.
 * Everything a forged or stale control message can change is here, in one
 * place, so an authenticity check (signatures) can sit in front of it. */
#ifndef OBU_BINDING_H
#define OBU_BINDING_H

#include <stdint.h>

#include "cp_grant_t.h"
#include "cp_help_request_t.h"
#include "token_bucket.h"

#define BIND_MAX_EGOS      8    /* egos a helper keeps request state for */
#define BIND_REQUESTS      8    /* Acked requests remembered per ego */
#define BIND_ACKS_PER_S    10   /* Acks per ego and second (a flood of forged requests is not echoed) */
#define BIND_ACK_BURST     4

typedef struct {
    int64_t request_id;
    int64_t acked_ns;
    int64_t last_grant_seq;    /* highest grant seq obeyed under this request; INT64_MIN none */
} bind_request_t;

typedef struct {
    int32_t ego_id;            /* -1 free */
    int64_t last_ns;           /* last request from it (LRU eviction) */
    bind_request_t req[BIND_REQUESTS];
    int next;                  /* ring position */
    token_bucket_t acks;       /* Ack rate */
} bind_ego_t;

typedef enum {
    BIND_ACK = 0,              /* answer it */
    BIND_DUPLICATE,            /* already answered */
    BIND_BUSY,                 /* serving another ego */
    BIND_RATE,                 /* too many requests from this ego */
} bind_request_verdict_t;

typedef enum {
    BIND_OBEY = 0,
    BIND_NOT_ACKED,            /* from an ego, or for a request, we never Acked */
    BIND_OLD_SEQ,              /* not newer than a grant already obeyed */
    BIND_OVER_POOL,            /* slots beyond what one helper can reserve */
    BIND_OTHER_EGO,            /* we serve another ego */
    BIND_MALFORMED             /* period, slot size or count out of range */
} bind_grant_verdict_t;

#define BIND_N_GRANT_VERDICTS 6
#define BIND_N_REQUEST_VERDICTS 4

typedef struct {
    bind_ego_t ego[BIND_MAX_EGOS];
    int64_t memory_ns;         /* an Acked request binds grants this long */
    int32_t pool_slots;        /* the most slots one grant may give all its helpers together */
    int64_t grants_refused[BIND_N_GRANT_VERDICTS];     /* by bind_grant_verdict_t */
    int64_t requests_refused[BIND_N_REQUEST_VERDICTS]; /* by bind_request_verdict_t */
} bind_t;

void bind_init(bind_t *b, int64_t memory_ns, int32_t pool_slots);
/* A help request from req->ego_id at now_ns; serving_ego is the ego whose
 * grant the helper holds (-1 none). On BIND_ACK the request is recorded. */
bind_request_verdict_t bind_on_request(bind_t *b, const cp_help_request_t *req, int32_t serving_ego,
                                       int64_t now_ns);
/* A grant naming us at index k (k < 0: it leaves us out); serving_ego is
 * the ego whose grant we hold (-1 none). On BIND_OBEY the grant's seq is
 * recorded for its request. */
bind_grant_verdict_t bind_on_grant(bind_t *b, const cp_grant_t *g, int k, int32_t serving_ego, int64_t now_ns);
const char *bind_grant_verdict_name(bind_grant_verdict_t v);
const char *bind_request_verdict_name(bind_request_verdict_t v);

#endif
