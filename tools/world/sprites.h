/* Pedestrian sprites: real people cut from fixed-camera footage by background
 * subtraction (pedestrians from real imagery), stored as
 * RGBA PNGs whose alpha is the segmentation mask, tight to the person. */
#ifndef CPW_SPRITES_H
#define CPW_SPRITES_H

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace cpw {

struct Sprite {
    cv::Mat rgba;          /* CV_8UC4, alpha = mask (0..255), tight to the person */
    double mask_pixels;    /* sum(alpha)/255: the silhouette's area in sprite px */
};

struct SpriteSet {
    std::vector<Sprite> sprites;
    std::string source;    /* where they came from, for logs */
};

struct ExtractParams {
    int min_height_px = 70;      /* blobs shorter than this are not whole people */
    int max_height_px = 220;
    double min_aspect = 1.9;     /* height / width of one upright walker */
    double max_aspect = 4.5;
    double min_fill = 0.40;      /* mask area / box area: rejects merged pairs, noise */
    int frame_step = 9;          /* sample every k-th frame: distinct poses */
    int max_sprites = 80;
    int diff_threshold = 32;     /* max channel |frame - background| to call foreground */
    int background_samples = 61; /* frames whose per-pixel median is the background */
};

/* Extracts sprites from a video with a fixed camera: median background over
 * sampled frames, thresholded difference, morphology, connected components
 * filtered to single upright people away from the border. Throws
 * std::runtime_error naming the problem (video unreadable, nothing found). */
SpriteSet extract_sprites(const std::string &video_path, const ExtractParams &p);

/* Writes ped_NNN.png and manifest.txt into dir (created if missing). */
void save_sprites(const SpriteSet &set, const std::string &dir);

/* Loads every ped_*.png of dir (sorted). Throws std::runtime_error when the
 * directory has none (with the hint to run tools/setup.sh). */
SpriteSet load_sprites(const std::string &dir);

/* Builds a sprite from an RGBA image (computes mask_pixels). */
Sprite make_sprite(const cv::Mat &rgba);

/* The default sprite folder: $CPOBU_HOME/world/sprites, else
 * $HOME/.cache/cpobu/world/sprites. */
std::string default_sprite_dir();

} // namespace cpw

#endif
