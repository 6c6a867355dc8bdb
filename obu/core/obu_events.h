/* Event ids of the OBU's log lines (stable: tests and log readers match
 * them). The OBU owns the range 100-199 (obu/common/cp_events.h). */
#ifndef OBU_EVENTS_H
#define OBU_EVENTS_H

#include "cp_events.h"

enum {
    OBU_EV_START = 100,
    OBU_EV_STOP,
    OBU_EV_MALFORMED = 110,     /* undecodable message on a subscribed channel */
    OBU_EV_UNKNOWN_KIND,        /* OTA packet with an unknown inner type */
    OBU_EV_BAD_SENDER,          /* inner sender id disagrees with the envelope */
    OBU_EV_TABLE_FULL,
    OBU_EV_REQUEST = 120,       /* ego sent a help request */
    OBU_EV_DECISION,            /* ego decided: helpers and slots */
    OBU_EV_MISS,                /* ego cycle missed its deadline */
    OBU_EV_NO_STATE,            /* no own vehicle state yet */
    OBU_EV_GRANTED = 130,       /* helper got a grant */
    OBU_EV_GRANT_END,
    OBU_EV_FRAME_DROP,          /* helper dropped a frame it could not send in time */
    OBU_EV_ENCODE_FAIL,
    OBU_EV_FRAME_DONE = 140,    /* ego closed a helper frame */
    OBU_EV_FRAGMENT_BAD,
    OBU_EV_SELECT_FAIL,
    OBU_EV_SEC_START = 150,     /* security layer up (or why not) */
    OBU_EV_SEC_REJECT,          /* a message or fragment failed a security check */
    OBU_EV_IMPLAUSIBLE = 160,   /* a beacon failed a plausibility check (plausibility.h) */
    OBU_EV_UNBOUND,             /* a control message the protocol state does not bind to */
    OBU_EV_BUS_LOSS = 170,      /* messages lost on the bus (gaps in OTA_RX rx_seq, CAM and VEH_STATE seq) */
    OBU_EV_LIST_BAD = 180       /* an object list refused (own perception, or from the air) */
};

CP_EV_IN_RANGE(OBU_EV_START, CP_EV_OBU_FIRST);
CP_EV_IN_RANGE(OBU_EV_SELECT_FAIL, CP_EV_OBU_FIRST);
CP_EV_IN_RANGE(OBU_EV_SEC_REJECT, CP_EV_OBU_FIRST);
CP_EV_IN_RANGE(OBU_EV_UNBOUND, CP_EV_OBU_FIRST);
CP_EV_IN_RANGE(OBU_EV_BUS_LOSS, CP_EV_OBU_FIRST);
CP_EV_IN_RANGE(OBU_EV_LIST_BAD, CP_EV_OBU_FIRST);

#endif
