/* camera.h's Camera <-> the message set's cp_camera_model_t
 * (lcmtypes/cp_camera_model_t.lcm: rotation camera-to-world, row-major). */
#ifndef CP_DETECT_CAMERA_LCM_H
#define CP_DETECT_CAMERA_LCM_H

#include "camera.h"
#include "cp_camera_model_t.h"

namespace cpd {

/* The two converters; every field of the message maps to one of Camera. */
Camera camera_from_msg(const cp_camera_model_t &m);
void camera_to_msg(const Camera &c, cp_camera_model_t &m);

/* True when c is a valid camera (camera_valid) of exactly img_w x img_h
 * pixels, the image it is meant to describe. */
bool camera_fits(const Camera &c, int img_w, int img_h);

} // namespace cpd

#endif
