/* cp-world-sprites VIDEO OUTDIR: cuts pedestrian silhouettes with masks out of
 * fixed-camera footage (run by tools/setup.d/50-world-assets.sh). */
#include "sprites.h"

#include <cstdio>
#include <exception>

int main(int argc, char **argv)
{
    if (argc != 3) {
        std::fprintf(stderr, "usage: cp-world-sprites VIDEO OUTDIR\n");
        return 2;
    }
    try {
        cpw::SpriteSet s = cpw::extract_sprites(argv[1], cpw::ExtractParams{});
        cpw::save_sprites(s, argv[2]);
        std::printf("cp-world-sprites: %zu silhouettes from %s into %s\n", s.sprites.size(), argv[1], argv[2]);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "cp-world-sprites: %s\n", e.what());
        return 1;
    }
    return 0;
}
