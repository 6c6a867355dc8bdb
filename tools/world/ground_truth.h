/* Ground truth of one camera frame: every pedestrian's box
 * clipped to the image, the fraction of its silhouette that is visible after
 * occlusion and image clipping, its distance and its world foot point. */
#ifndef CPW_GROUND_TRUTH_H
#define CPW_GROUND_TRUTH_H

#include <cstdint>
#include <vector>

struct _cp_ground_truth_t;

namespace cpw {

struct GtPedestrian {
    int32_t ped_id = 0;
    bool in_view = false;         /* visible_fraction > 0 and box not empty */
    float box[4] = {0, 0, 0, 0};  /* x, y, w, h (px), clipped to the image */
    float visible_fraction = 0;   /* 0..1 */
    float distance_m = 0;         /* ground distance camera centre -> foot point */
    double world[3] = {0, 0, 0};  /* foot point, world (m) */
};

/* Clips the box [x0,x1) x [y0,y1) to a width x height image; returns false
 * when nothing is left. */
bool clip_box(double x0, double y0, double x1, double y1, int width, int height, float out[4]);

/* COCO's `ignore` flag cp-world sets: heavily occluded or clipped people
 * (visible fraction < kIgnoreVisible) are not fair misses. */
constexpr float kIgnoreVisible = 0.25f;
bool gt_ignored(const GtPedestrian &g);

/* Fills the LCM message from the list (at most MAX_PEDESTRIANS entries). */
void fill_ground_truth(const std::vector<GtPedestrian> &gt, _cp_ground_truth_t *msg);
std::vector<GtPedestrian> from_ground_truth(const _cp_ground_truth_t &msg);

} // namespace cpw

#endif
