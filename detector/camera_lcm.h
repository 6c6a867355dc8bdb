/* camera.h's Camera <-> the message set's cp_camera_model_t
 * (lcmtypes/cp_camera_model_t.lcm: rotation camera-to-world, row-major). */
#ifndef CP_DETECT_CAMERA_LCM_H
#define CP_DETECT_CAMERA_LCM_H

#include "camera.h"
#include "cp_camera_model_t.h"

namespace cpd {

/* Converts m; true when the result is a valid camera (camera_valid) of
 * exactly img_w x img_h pixels, the image it is meant to describe. */
bool camera_from_msg(const cp_camera_model_t &m, int img_w, int img_h, Camera &c);

/* Fills m from c (exposure and pixel pitch zero). */
void camera_to_msg(const Camera &c, cp_camera_model_t &m);

} // namespace cpd

#endif
