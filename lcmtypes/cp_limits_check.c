/* Ties cp_limits.h to the constants and array sizes lcm-gen emits. A change
 * on one side only fails the build here. */
#include "cp_limits.h"
#include "cp_detections_t.h"
#include "cp_ego_cycle_t.h"
#include "cp_frame_fragment_t.h"
#include "cp_fused_objects_t.h"
#include "cp_grant_t.h"
#include "cp_ground_truth_t.h"
#include "cp_helper_frame_t.h"
#include "cp_link_stats_t.h"
#include "cp_object_list_t.h"
#include "cp_ota_packet_t.h"

#define CP_DIM(a) (sizeof(a) / sizeof((a)[0]))

_Static_assert(CP_MAX_HELPERS == CP_GRANT_T_MAX_HELPERS, "grant size");
_Static_assert(CP_DIM(((cp_grant_t *)0)->helper_ids) == CP_MAX_HELPERS, "grant array");
_Static_assert(CP_DIM(((cp_grant_t *)0)->slots) == CP_MAX_HELPERS, "grant slots");
_Static_assert(CP_MAX_FRAGMENTS == CP_FRAME_FRAGMENT_T_MAX_FRAGMENTS, "fragments");
_Static_assert(CP_MAX_FRAGMENTS == CP_HELPER_FRAME_T_MAX_FRAGMENTS, "fragments");
_Static_assert(CP_DIM(((cp_helper_frame_t *)0)->missing) == CP_MAX_FRAGMENTS, "missing map");
_Static_assert(CP_FRAG_MAX_PAYLOAD == CP_FRAME_FRAGMENT_T_MAX_PAYLOAD, "payload");
_Static_assert(CP_DIM(((cp_frame_fragment_t *)0)->payload) == CP_FRAG_MAX_PAYLOAD, "payload array");
_Static_assert(CP_OTA_MAX_BYTES == CP_OTA_PACKET_T_MAX_BYTES, "ota size");
_Static_assert(CP_DIM(((cp_ota_packet_t *)0)->data) == CP_OTA_MAX_BYTES, "ota array");
_Static_assert(CP_MAX_DETECTIONS == CP_DETECTIONS_T_MAX_DETECTIONS, "detections");
_Static_assert(CP_DIM(((cp_detections_t *)0)->dets) == CP_MAX_DETECTIONS, "detections array");
_Static_assert(CP_MAX_FUSED == CP_FUSED_OBJECTS_T_MAX_OBJECTS, "fused");
_Static_assert(CP_DIM(((cp_fused_objects_t *)0)->objects) == CP_MAX_FUSED, "fused array");
_Static_assert(CP_MAX_SOURCES == CP_FUSED_OBJECT_T_MAX_SOURCES, "sources");
_Static_assert(CP_MAX_PEDESTRIANS == CP_GROUND_TRUTH_T_MAX_PEDESTRIANS, "pedestrians");
_Static_assert(CP_DIM(((cp_ground_truth_t *)0)->pedestrians) == CP_MAX_PEDESTRIANS, "gt array");
_Static_assert(CP_MAX_LINKS == CP_LINK_STATS_T_MAX_LINKS, "links");
_Static_assert(CP_DIM(((cp_link_stats_t *)0)->links) == CP_MAX_LINKS, "links array");
_Static_assert(CP_MAX_CANDIDATES == CP_EGO_CYCLE_T_MAX_CANDIDATES, "candidates");
_Static_assert(CP_MAX_HELPERS == CP_EGO_CYCLE_T_MAX_HELPERS, "cycle helpers");
_Static_assert(CP_DIM(((cp_ego_cycle_t *)0)->candidate_ids) == CP_MAX_CANDIDATES, "cand array");
_Static_assert(CP_MAX_LIST_OBJECTS == CP_OBJECT_LIST_T_MAX_OBJECTS, "object list");
_Static_assert(CP_DIM(((cp_object_list_t *)0)->objects) == CP_MAX_LIST_OBJECTS, "object list array");
/* An object list never holds more than one frame's detections. */
_Static_assert(CP_MAX_LIST_OBJECTS <= CP_MAX_DETECTIONS, "list within detections");
/* An encoded fragment must fit in one OTA envelope. */
_Static_assert(CP_FRAG_MAX_PAYLOAD + 256 <= CP_OTA_MAX_BYTES, "fragment fits OTA");

/* Keeps the translation unit non-empty for -Wpedantic. */
int cp_limits_checked(void) { return 1; }
