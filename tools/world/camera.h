/* Pinhole camera of a vehicle (Eigen): intrinsics from width and horizontal
 * field of view, pose from the vehicle pose and the mounting. World frame x
 * along the road, y left, z up; camera frame OpenCV (x right, y down, z
 * forward). The same model is published in camera_model_t. */
#ifndef CPW_CAMERA_H
#define CPW_CAMERA_H

#include "road.h"
#include "scenario.h"

#include <Eigen/Dense>

struct _cp_camera_model_t;

namespace cpw {

struct CameraModel {
    int width = 0, height = 0;
    double fx = 0, fy = 0, cx = 0, cy = 0;
    Eigen::Vector3d centre{0, 0, 0};          /* camera centre, world (m) */
    Eigen::Matrix3d R_cw = Eigen::Matrix3d::Identity(); /* camera -> world */
    double exposure_s = 0, pixel_m = 0;
};

/* Focal length in pixels of a camera width px wide with hfov degrees. */
double focal_px(int width, double hfov_deg);

CameraModel make_camera(const CameraSpec &spec, const Pose2 &vehicle);

/* Projects a world point; returns false when it is not in front of the
 * camera (z <= 1e-6). u, v in pixels (pixel centres at integers); z depth. */
bool project(const CameraModel &cam, const Eigen::Vector3d &world, double *u, double *v, double *z);

/* World point -> camera frame. */
Eigen::Vector3d to_camera(const CameraModel &cam, const Eigen::Vector3d &world);

void fill_camera_model(const CameraModel &cam, _cp_camera_model_t *out);
CameraModel from_camera_model(const _cp_camera_model_t &m);

} // namespace cpw

#endif
