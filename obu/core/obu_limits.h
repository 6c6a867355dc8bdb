/* Capacities of the OBU core, on top of lcmtypes/cp_limits.h. */
#ifndef OBU_LIMITS_H
#define OBU_LIMITS_H

#include "cp_limits.h"

#define OBU_MAX_NEIGHBOURS   CP_MAX_VEHICLES  /* vehicles heard and tracked      */
#define OBU_MAX_FRAME_W      1280             /* largest camera frame handled    */
#define OBU_MAX_FRAME_H      960
#define OBU_REASM_SLOTS      8                /* helper frames in flight at the ego */
#define OBU_SEQ_WINDOW       64               /* beacon sequence window per link  */
#define OBU_MAX_STRIPE_BYTES CP_FRAG_MAX_PAYLOAD
#define OBU_ESTABLISHED_BEACONS 3             /* beacons heard before a sender counts (Acks, instance) */

_Static_assert(OBU_SEQ_WINDOW == 64, "the sequence window is one uint64_t bitmap");
_Static_assert(OBU_MAX_FRAME_H / 8 <= CP_MAX_FRAGMENTS, "a frame cut into 8-row stripes fits the fragment map");

#endif
