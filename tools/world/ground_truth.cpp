/* Ground-truth records and their LCM form. The renderer
 * measures visibility while it draws each silhouette (pixels that pass the
 * depth test over all of the silhouette's pixels, on or off the image). */
#include "ground_truth.h"

#include "cp_ground_truth_t.h"

#include <algorithm>

namespace cpw {

bool clip_box(double x0, double y0, double x1, double y1, int width, int height, float out[4])
{
    double a = std::max(0.0, x0), b = std::max(0.0, y0);
    double c = std::min((double)width, x1), d = std::min((double)height, y1);
    if (c <= a || d <= b) {
        out[0] = out[1] = out[2] = out[3] = 0;
        return false;
    }
    out[0] = (float)a;
    out[1] = (float)b;
    out[2] = (float)(c - a);
    out[3] = (float)(d - b);
    return true;
}

bool gt_ignored(const GtPedestrian &g)
{
    return g.visible_fraction < kIgnoreVisible;
}

void fill_ground_truth(const std::vector<GtPedestrian> &gt, cp_ground_truth_t *msg)
{
    size_t n = std::min(gt.size(), (size_t)CP_GROUND_TRUTH_T_MAX_PEDESTRIANS);
    msg->n = (int16_t)n;
    for (size_t i = 0; i < (size_t)CP_GROUND_TRUTH_T_MAX_PEDESTRIANS; ++i) {
        cp_gt_pedestrian_t &p = msg->pedestrians[i];
        if (i >= n) {
            p = cp_gt_pedestrian_t{};
            continue;
        }
        const GtPedestrian &g = gt[i];
        p.ped_id = g.ped_id;
        p.in_view = g.in_view ? 1 : 0;
        for (int k = 0; k < 4; ++k)
            p.box[k] = g.box[k];
        p.visible_fraction = g.visible_fraction;
        p.distance_m = g.distance_m;
        for (int k = 0; k < 3; ++k)
            p.world[k] = g.world[k];
    }
}

std::vector<GtPedestrian> from_ground_truth(const cp_ground_truth_t &msg)
{
    std::vector<GtPedestrian> out;
    int n = std::clamp((int)msg.n, 0, (int)CP_GROUND_TRUTH_T_MAX_PEDESTRIANS);
    for (int i = 0; i < n; ++i) {
        const cp_gt_pedestrian_t &p = msg.pedestrians[i];
        GtPedestrian g;
        g.ped_id = p.ped_id;
        g.in_view = p.in_view != 0;
        for (int k = 0; k < 4; ++k)
            g.box[k] = p.box[k];
        g.visible_fraction = p.visible_fraction;
        g.distance_m = p.distance_m;
        for (int k = 0; k < 3; ++k)
            g.world[k] = p.world[k];
        out.push_back(g);
    }
    return out;
}

} // namespace cpw
