/* The registry of log event ids (cp_log.h): every component owns one range
 * of 100 ids and declares its ids, by name, in its own events header. A
 * log reader or test matches "component[id]" and can tell from the id alone
 * which component and which header it belongs to. Each events header checks
 * its ids against its range at compile time (CP_EV_IN_RANGE).
 *
 *   range     component                 events header
 *   100-199   cp-obu                    obu/core/obu_events.h
 *   200-299   cp-select                 (logs no events)
 *   400-499   cp-chemu                  channel_emu/sl_events.h
 *   500-599   cp-detect, cp-eval        detector/detect_events.h
 *   600-699   cp-world                  tools/world/world_events.h
 *   800-899   cp-dds-bridge             tools/dds_bridge/bridge.h (CPB_EV_*)
 *
 * 1-99, 300-399 and 700-799 are free. */
#ifndef CP_EVENTS_H
#define CP_EVENTS_H

enum {
    CP_EV_OBU_FIRST = 100,
    CP_EV_SELECT_FIRST = 200,
    CP_EV_SIDELINK_FIRST = 400,
    CP_EV_DETECT_FIRST = 500,
    CP_EV_WORLD_FIRST = 600,
    CP_EV_BRIDGE_FIRST = 800,
    CP_EV_RANGE = 100
};

#ifdef __cplusplus
#define CP_EV_STATIC_ASSERT static_assert
#else
#define CP_EV_STATIC_ASSERT _Static_assert
#endif

/* Checks that event id `id` lies in the range starting at `first`. */
#define CP_EV_IN_RANGE(id, first) \
    CP_EV_STATIC_ASSERT((int)(id) >= (int)(first) && (int)(id) < (int)(first) + (int)CP_EV_RANGE, \
                        #id " outside its component's range")

#endif /* CP_EVENTS_H */
