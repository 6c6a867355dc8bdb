/* Event ids of cp-detect's and cp-eval's log lines (cp_log.h), in the
 * detector's range 500-599 (obu/common/cp_events.h). */
#ifndef CP_DETECT_EVENTS_H
#define CP_DETECT_EVENTS_H

#include "cp_events.h"

namespace cpd {

enum DetectEvent {
    EV_START = 500,
    EV_MODEL = 501,
    EV_BAD_MSG = 502,
    EV_BAD_JPEG = 503,
    EV_DETECT_FAIL = 504,
    EV_BAD_CAMERA = 505,
    EV_SOURCES_FULL = 506,
    EV_STATS = 507,
    EV_PUBLISH_FAIL = 508,
    EV_STOP = 509,
    EV_BUS_LOSS = 510
};

CP_EV_IN_RANGE(EV_START, CP_EV_DETECT_FIRST);
CP_EV_IN_RANGE(EV_BUS_LOSS, CP_EV_DETECT_FIRST);

} // namespace cpd

#endif
