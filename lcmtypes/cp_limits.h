/* Compile-time capacities of cpobu. Every fixed array in the C daemons and
 * every fixed LCM array is sized by one of these; cp_limits_check.c ties them
 * to the constants declared in the .lcm files, so the two cannot drift. */
#ifndef CP_LIMITS_H
#define CP_LIMITS_H

#define CP_MAX_VEHICLES      64   /* vehicles an OBU or the selector tracks   */
#define CP_MAX_CANDIDATES    64   /* volunteers in one selection              */
#define CP_MAX_HELPERS       16   /* helpers in one grant                     */
#define CP_MAX_FRAGMENTS    256   /* fragments of one helper frame            */
#define CP_FRAG_MAX_PAYLOAD 1200  /* JPEG bytes in one fragment               */
#define CP_OTA_MAX_BYTES    1500  /* encoded inner message in one OTA packet  */
#define CP_MAX_DETECTIONS    64   /* detections in one frame                  */
#define CP_MAX_FUSED         64   /* fused objects in one cycle               */
#define CP_MAX_PEDESTRIANS   64   /* ground-truth pedestrians per camera      */
#define CP_MAX_LINKS        128   /* directed links in one link_stats_t       */
#define CP_MAX_SOURCES        8   /* vehicles merged into one fused object    */
#define CP_MAX_LIST_OBJECTS  24   /* objects in one object_list_t: a full list
                                     and its signature fit one OTA packet     */
#define CP_MAX_JPEG_BYTES (512 * 1024) /* one JPEG on a local bus             */
/* Across daemons: the resources of S sub-channels one OBU may hold per
 * reservation interval in cp-chemu's Mode 4 scheduler. A helper holds one for
 * its beacons plus its granted stream slots rounded up to whole resources,
 * so an ego may grant at most S * (CP_SL_MAX_RESOURCES - 1) slots per period
 * (cp-obu checks its slot pool against it at start-up; cp-chemu refuses a
 * larger reservation). */
#define CP_SL_MAX_RESOURCES 100

#endif /* CP_LIMITS_H */
