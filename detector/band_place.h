/* Where a camera's horizon band lies: pedestrians of a forward road camera
 * stand on the ground between the horizon and the bottom of the frame, their
 * heads a little above the horizon (a person of height H seen from a camera
 * at height h has its head (H - h) / H of its box above the horizon). The
 * band of band_h rows puts the horizon that fraction (0.05..0.5) of the band
 * below its top, plus a margin of 3 % of the band, and stays inside the
 * frame. The horizon row is the image of a point far ahead at camera height. */
#ifndef CP_DETECT_BAND_PLACE_H
#define CP_DETECT_BAND_PLACE_H

#include "camera.h"

namespace cpd {

/* Horizon row of camera c (px); false when the camera looks too far up or
 * down to see it. */
bool horizon_row(const Camera &c, double &row);

/* Top row of the band for camera c in a frame of frame_h rows; a camera
 * without a visible horizon gets the band centred. */
int band_top_row(const Camera &c, int frame_h, int band_h, double ped_height_m);

} // namespace cpd

#endif
