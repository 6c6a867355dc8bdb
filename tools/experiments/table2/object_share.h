/* Object-list sharing in the experiment (docs/object_lists.md): a helper in
 * objects mode detects pedestrians in its own, undamaged camera frame and
 * sends them as one object_list_t (lcmtypes/cp_object_list.h) instead of
 * its frame's stripes.
 *
 * - The list: each person box's foot point cast to the ground with the
 *   helper's camera, referenced to the helper's vehicle (position, heading)
 *   with the camera as its sensor information; boxes whose foot ray misses
 *   the ground or lies beyond kListRangeM are left out (the ego's fusion
 *   would drop them too); at most CP_MAX_LIST_OBJECTS, highest score first.
 *   No tracker: ids are per list (0..n-1); the cameras' lists are 500 ms
 *   apart, so the generation rules (obu/core/cpm_rules.h: all pedestrians
 *   when one is new or unsent for 500 ms) send every list in full, one per
 *   frame (test_table2_share checks this against the rules).
 * - On the air: objl_encode_air's bytes A occupy n = ceil(8 A / slot_bits)
 *   slots; the list needs its cost (whole S-sub-channel resources, as a
 *   fragment) within the grant's budget for the frame interval, and is
 *   lost iff u(seed, episode, helper, tick, kListDraw) < 1 - (1 - PER(d))^n,
 *   the same common random numbers as the fragments (channel.h) on a draw
 *   index no fragment uses.
 * - At the ego: what arrives is decoded (objl_decode_air) and checked
 *   (objl_check); the camera its sensor information describes is rebuilt
 *   with cp-world's camera model, and the list joins the fusion as a source
 *   with that camera and its boxes, each placed so that its foot pixel is
 *   the object's ground point: the ground-plane fusion
 *   (detector/fusion_ground.h, which takes boxes) casts them back onto the
 *   points the list carries, and the oracle rule scores the boxes against
 *   the helper's own camera truth. */
#ifndef T2_OBJECT_SHARE_H
#define T2_OBJECT_SHARE_H

#include <cstdint>

#include "box.h"
#include "camera.h"
#include "channel.h"
#include "cp_object_list.h"
#include "evaluate.h"
#include "scene.h"

namespace t2 {

constexpr double kListRangeM = 120.0;           /* the ground fusion's max_range_m */
constexpr int kListDraw = CP_MAX_FRAGMENTS;     /* CRN index beyond every fragment's */

/* The list helper `vehicle` sends for frame f from its detections dets. */
void build_list(const Scene &sc, int f, int vehicle, const cpd::Detections &dets, cp_object_list_t &out);

/* The camera a list's sensor information describes (cp-world's model). */
cpd::Camera list_camera(const cp_object_list_t &l);

/* A list's boxes as the ego's fusion takes them: each box's size as sent,
 * placed so that its foot pixel in cam (the list's camera) is the object's
 * ground point. */
void list_detections(const cp_object_list_t &l, const cpd::Camera &cam, cpd::Detections &out);

/* What one list became on the way. */
struct ListDelivery {
    int air_bytes = 0;    /* objl_encode_air */
    int blocks = 0;       /* sub-channel slots it occupies */
    bool fits = false;    /* its cost fits the grant's budget: it went on the air */
    bool lost = false;    /* sent and lost (or refused on receipt) */
    bool arrived() const { return fits && !lost; }
};

/* Sends l from `vehicle` at `tick` over distance_m with `slots` per period;
 * on arrival, received is the list as the ego decoded it. */
ListDelivery deliver_list(const LinkModel &link, uint64_t run_seed, const EpisodeInfo &ep, int vehicle, int tick,
                          double distance_m, int slots, const cp_object_list_t &l, cp_object_list_t &received);

/* The fusion source the ego makes of a delivered list: its boxes in dets,
 * the camera of its sensor information in cam; a list that did not arrive
 * is a source without detections (nothing of that helper is fused). */
Source list_source(int vehicle, const ListDelivery &d, const cp_object_list_t &received, cpd::Detections &dets,
                   cpd::Camera &cam);

/* Bits per grant period a helper asks for in objects mode: one list of
 * n_objects per frame interval, in whole resources. */
double list_demand_bits(int n_objects);

} // namespace t2

#endif
