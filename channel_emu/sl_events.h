/* Event ids of cp-chemu's log lines (cp_log.h), in the sidelink's range
 * 400-499 (obu/common/cp_events.h): the emulator library's (emu.c) and the
 * live daemon's (emu_main.c). */
#ifndef SL_EVENTS_H
#define SL_EVENTS_H

#include "cp_events.h"

enum {
    EV_MALFORMED = 401,    /* undecodable message on a subscribed channel */
    EV_UNKNOWN = 402,
    EV_OVERFLOW = 403,
    EV_OBU_NEW = 404,
    EV_OBU_GONE = 405,
    EV_BG = 406,
    EV_DELIV_FULL = 407,
    EV_LINKS_FULL = 408,
    EV_TX_FULL = 409,
    EV_START = 410,        /* the live daemon */
    EV_STOP = 411,
    EV_SLIP = 412,
    EV_STATS = 413,
    EV_LCM = 414,
    EV_BUS_LOSS = 415      /* gaps in an OBU's OTA_TX sequence: lost on the bus */
};

CP_EV_IN_RANGE(EV_MALFORMED, CP_EV_SIDELINK_FIRST);
CP_EV_IN_RANGE(EV_BUS_LOSS, CP_EV_SIDELINK_FIRST);

#endif
