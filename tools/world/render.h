/* Per-camera renderer of cp-world: ray-cast textured road
 * with lane markings, vehicles as occluding solids, real pedestrian sprites
 * standing on the ground plane, a z-depth buffer; then night lighting, fog,
 * motion blur and sensor noise; ground truth of every pedestrian. */
#ifndef CPW_RENDER_H
#define CPW_RENDER_H

#include "vehicle_camera.h"
#include "ground_truth.h"
#include "kinematics.h"
#include "sprites.h"

#include <opencv2/core.hpp>

#include <memory>
#include <vector>

namespace cpw {

/* Procedural ground textures, built once and shared by every renderer:
 * a periodic 1/f noise tile (1 cm texels, 10.24 m) with its mip levels. */
struct GroundTextures {
    std::vector<cv::Mat> mips; /* CV_32F, 1024 .. 1 px, values about 0..1 */
    double texel_m = 0.01;
};
std::shared_ptr<const GroundTextures> make_ground_textures();

struct RenderOutput {
    CameraModel cam;
    cv::Mat bgr;                       /* CV_8UC3 final image */
    std::vector<GtPedestrian> gt;      /* every pedestrian of the scene */
};

class Renderer {
public:
    Renderer(const Scenario &sc, const SpriteSet &sprites, std::shared_ptr<const GroundTextures> tex);
    /* Renders the camera of vehicle index vi of w. noise_seed drives the
     * sensor noise (derive it from the scenario seed, camera and frame). */
    void render(const World &w, size_t vi, uint64_t noise_seed, RenderOutput &out);
    /* Intermediate buffers of the last render (tests). */
    const cv::Mat &zbuf() const { return zbuf_; }

private:
    void draw_ground(const World &w, const CameraModel &cam);
    void draw_vehicles(const World &w, size_t vi, const CameraModel &cam);
    void draw_pedestrians(const World &w, const CameraModel &cam, std::vector<GtPedestrian> &gt);
    const Scenario &sc_;
    const SpriteSet &sprites_;
    std::shared_ptr<const GroundTextures> tex_;
    cv::Mat img_, zbuf_, ray_norm_, scratch_, scratch2_;
    int ray_w_ = 0, ray_h_ = 0;
    double ray_fx_ = 0;
};

} // namespace cpw

#endif
