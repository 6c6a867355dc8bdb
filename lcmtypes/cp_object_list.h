/* The object list message (cp_object_list_t.lcm) for every reader and
 * writer, C and C++: what a list costs on the air, the checks a list passes
 * before it is used (it comes from the air or a bus: anything may be in
 * it), and moving its objects to another reference position and heading
 * (a helper's cp-detect references its perception to the camera; the list
 * on the air references the vehicle, as a CPM does). Pure. */
#ifndef CP_OBJECT_LIST_H
#define CP_OBJECT_LIST_H

#include <stdint.h>

#include "cp_object_list_t.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    OBJL_OK = 0,
    OBJL_COUNT,          /* n outside [0, CP_MAX_LIST_OBJECTS] */
    OBJL_NOT_FINITE,     /* a number is NaN or infinite */
    OBJL_REFERENCE,      /* reference position, heading or speed out of range */
    OBJL_SENSOR,         /* sensor pose, opening angle or range out of range */
    OBJL_OBJECT,         /* an object's position, sigma, speed, score or times out of range */
    OBJL_N_REASONS
} objl_reason_t;

#define OBJL_MAX_POSITION_M  1e6     /* world frame, metres from the origin */
#define OBJL_MAX_VEHICLE_MPS 70.0    /* the reference vehicle's speed */
#define OBJL_MAX_RANGE_M     500.0   /* no camera reports pedestrians further away */
#define OBJL_MAX_SENSOR_M    10.0    /* sensor offset from the reference position */
#define OBJL_MAX_SPEED_MPS   15.0    /* no pedestrian runs faster */
#define OBJL_MAX_SIGMA_M     100.0
#define OBJL_MIN_DELTA_MS    (-2047) /* the CPM's measurementDeltaTime floor */

/* Air bytes of a list with n objects: the fixed part and n objects of the
 * LCM encoding (the array's unused tail is not sent; docs/object_lists.md). */
int objl_air_bytes(int n);
/* The air encoding: the LCM encoding of l cut after its n valid objects
 * (objects is the last field, so the cut drops only padding; the fixed
 * array keeps decoding free of allocation). Returns the bytes written
 * (objl_air_bytes(n)), or -1 when n is out of range or cap is too small. */
int objl_encode_air(const cp_object_list_t *l, void *buf, int cap);
/* Decodes an air encoding: -1 unless len is exactly objl_air_bytes(n) for
 * the n it holds and the generated decoder accepts it (fingerprint, field
 * sizes); the objects beyond n are zero. Returns len. A list that decodes
 * still needs objl_check before it is used. */
int objl_decode_air(const void *buf, int len, cp_object_list_t *l);
/* The checks every list passes before it is used, from the air or the bus. */
objl_reason_t objl_check(const cp_object_list_t *l);
const char *objl_reason_name(objl_reason_t r);
/* Re-references l to (x, y, heading): object positions, velocities and the
 * sensor offset become relative to the new reference, in its frame. */
void objl_rereference(cp_object_list_t *l, double x, double y, double heading_rad);
/* World position (m) of object k. */
void objl_world(const cp_object_list_t *l, int k, double *wx, double *wy);

#ifdef __cplusplus
}
#endif

#endif
