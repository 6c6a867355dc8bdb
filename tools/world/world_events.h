/* Event ids of cp-world's log lines (cp_log.h), in the world's range
 * 600-699 (obu/common/cp_events.h). */
#ifndef CPW_WORLD_EVENTS_H
#define CPW_WORLD_EVENTS_H

#include "cp_events.h"

namespace cpw {

enum WorldEvent {
    EV_REPLAY_START = 600,   /* replay of an exported dataset begins */
    EV_PUBLISH_FAIL = 601,   /* a camera frame could not be published */
    EV_REPLAY_DONE = 602,    /* replay statistics */
    EV_SCENARIO = 603,       /* scenario loaded */
    EV_EXPORTED = 604,       /* dataset written */
    EV_LIVE_DONE = 605,      /* live run statistics */
    EV_CAMERA_FOCUS = 606,   /* live camera rates: which cameras at the full rate */
    EV_BAD_CYCLE = 607       /* an undecodable EGO_CYCLE report (ignored) */
};

CP_EV_IN_RANGE(EV_REPLAY_START, CP_EV_WORLD_FIRST);
CP_EV_IN_RANGE(EV_BAD_CYCLE, CP_EV_WORLD_FIRST);

} // namespace cpw

#endif
