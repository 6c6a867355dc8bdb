/* The scene simulator's use of the project's one pinhole camera type
 * (detector/camera.h, cpd::Camera; converters to and from camera_model_t in
 * detector/camera_lcm.h): intrinsics from width and horizontal field of
 * view, pose from the vehicle pose and the mounting, projection with depth.
 * World frame x along the road, y left, z up; camera frame OpenCV (x right,
 * y down, z forward). */
#ifndef CPW_VEHICLE_CAMERA_H
#define CPW_VEHICLE_CAMERA_H

#include "camera_lcm.h"
#include "road.h"
#include "scenario.h"

#include <Eigen/Dense>

namespace cpw {

using CameraModel = cpd::Camera;

/* Focal length in pixels of a camera width px wide with hfov degrees. */
double focal_px(int width, double hfov_deg);

/* The camera of spec mounted on a vehicle at pose (principal point at the
 * centre of the pixel grid, (w - 1) / 2). */
CameraModel make_camera(const CameraSpec &spec, const Pose2 &vehicle);

/* Projects a world point; returns false when it is not in front of the
 * camera (z <= 1e-6). u, v in pixels (pixel centres at integers); z depth. */
bool project(const CameraModel &cam, const Eigen::Vector3d &world, double *u, double *v, double *z);

/* World point -> camera frame. */
Eigen::Vector3d to_camera(const CameraModel &cam, const Eigen::Vector3d &world);

} // namespace cpw

#endif
