#pragma once
/// Cameras: a plain description (eye, target, up, projection), presets that make one (top-down
/// orthographic, chase, free) and the matrices and pixel projection built from it with Eigen.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "render/types.hpp"

namespace twistbench::render {

/// A camera in the world frame W (x east, y north, z up, metres).
struct Camera {
  enum class Projection { kPerspective, kOrthographic };
  Projection projection = Projection::kPerspective;
  Eigen::Vector3d eye_m{-3.0, -3.0, 3.0};   ///< camera position in W
  Eigen::Vector3d target_m{0.0, 0.0, 0.0};  ///< point at the image centre, W
  Eigen::Vector3d up{0.0, 0.0, 1.0};        ///< image-up direction (not parallel to the view)
  double fov_y_deg = 45.0;                  ///< perspective: vertical field of view, in (0, 180)
  double ortho_height_m = 10.0;             ///< orthographic: the height of ground the image shows
  double near_m = 0.05;                     ///< near clipping distance from the eye, > 0
  double far_m = 500.0;                     ///< far clipping distance from the eye, > near_m
};

/// Top-down orthographic camera looking down W's -z, image-up along W's +y, centred on the
/// bounds of `polylines` grown by `margin_m`, and wide enough for an image of
/// `aspect` = width / height. Empty input frames a 10 m square at the origin.
Camera TopDownCamera(const std::vector<std::vector<Eigen::Vector2d>>& polylines, double margin_m,
                     double aspect);

/// Top-down orthographic camera framing `bounds` (W's xy) grown by `margin_m`.
Camera TopDownCamera(const Eigen::AlignedBox2d& bounds, double margin_m, double aspect);

/// Where a chase camera sits relative to the robot it follows.
struct ChaseOptions {
  double distance_m = 1.6;       ///< behind the robot, along its heading
  double height_m = 1.1;         ///< eye height above the ground
  double look_ahead_m = 0.6;     ///< the target is this far ahead of the robot ...
  double target_height_m = 0.1;  ///< ... at this height
  double fov_y_deg = 50.0;
};

/// Perspective camera behind and above `pose`, looking ahead along its heading.
Camera ChaseCamera(const PlanarPose& pose, const ChaseOptions& options = {});

/// Perspective camera at `eye_m` looking at `target_m` (W), with `fov_y_deg` vertical field of
/// view.
Camera FreeCamera(const Eigen::Vector3d& eye_m, const Eigen::Vector3d& target_m,
                  const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ(), double fov_y_deg = 45.0);

/// Empty if the camera can be used, else what is wrong with it.
std::string CameraProblem(const Camera& camera);

/// World-to-eye transform (OpenGL convention: the eye looks down its -z, y up).
Eigen::Matrix4d ViewMatrix(const Camera& camera);

/// Eye-to-clip transform for an image of `aspect` = width / height (OpenGL convention,
/// normalised device depth in [-1, 1]).
Eigen::Matrix4d ProjectionMatrix(const Camera& camera, double aspect);

/// Pixel coordinates of the W point `p_W` in a `width_px` x `height_px` image: x to the right
/// from the left edge, y down from the top edge, so pixel (i, j) covers [i, i+1) x [j, j+1).
/// Meaningful for points in front of the camera.
Eigen::Vector2d ProjectToPixel(const Camera& camera, int width_px, int height_px,
                               const Eigen::Vector3d& p_W);

/// Where the ray through pixel coordinates `pixel` (as ProjectToPixel gives them) meets the
/// ground z = 0 in front of the camera; nothing if it does not (a pixel on the sky).
std::optional<Eigen::Vector3d> PixelToGround(const Camera& camera, int width_px, int height_px,
                                             const Eigen::Vector2d& pixel);

/// Ground metres per pixel at the camera target (orthographic: everywhere).
double MetresPerPixelAtTarget(const Camera& camera, int height_px);

}  // namespace twistbench::render
