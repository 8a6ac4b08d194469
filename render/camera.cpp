#include "render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/LU>

namespace twistbench::render {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
// height of a top-down camera's eye above the ground, m (orthographic: only the clip range
// depends on it)
constexpr double kTopDownEyeHeight = 50.0;

}  // namespace

Camera TopDownCamera(const Eigen::AlignedBox2d& bounds, double margin_m, double aspect) {
  Eigen::AlignedBox2d box = bounds;
  if (box.isEmpty()) box = Eigen::AlignedBox2d(Eigen::Vector2d(-5, -5), Eigen::Vector2d(5, 5));
  const Eigen::Vector2d centre = box.center();
  const Eigen::Vector2d size = box.sizes().array() + 2.0 * std::max(margin_m, 0.0);
  const double a = aspect > 0.0 ? aspect : 1.0;
  Camera c;
  c.projection = Camera::Projection::kOrthographic;
  c.eye_m = {centre.x(), centre.y(), kTopDownEyeHeight};
  c.target_m = {centre.x(), centre.y(), 0.0};
  c.up = Eigen::Vector3d::UnitY();
  // the taller of the two fits: the box's height, or its width at this aspect
  c.ortho_height_m = std::max({size.y(), size.x() / a, 1e-3});
  c.near_m = 1.0;
  c.far_m = 2.0 * kTopDownEyeHeight;
  return c;
}

Camera TopDownCamera(const std::vector<std::vector<Eigen::Vector2d>>& polylines, double margin_m,
                     double aspect) {
  Eigen::AlignedBox2d box;
  for (const auto& line : polylines) {
    for (const Eigen::Vector2d& p : line) box.extend(p);
  }
  return TopDownCamera(box, margin_m, aspect);
}

Camera ChaseCamera(const PlanarPose& pose, const ChaseOptions& o) {
  const Eigen::Vector3d forward(std::cos(pose.theta_rad), std::sin(pose.theta_rad), 0.0);
  const Eigen::Vector3d base(pose.x_m, pose.y_m, 0.0);
  Camera c;
  c.projection = Camera::Projection::kPerspective;
  c.eye_m = base - o.distance_m * forward + Eigen::Vector3d(0, 0, o.height_m);
  c.target_m = base + o.look_ahead_m * forward + Eigen::Vector3d(0, 0, o.target_height_m);
  c.up = Eigen::Vector3d::UnitZ();
  c.fov_y_deg = o.fov_y_deg;
  return c;
}

Camera FreeCamera(const Eigen::Vector3d& eye_m, const Eigen::Vector3d& target_m,
                  const Eigen::Vector3d& up, double fov_y_deg) {
  Camera c;
  c.projection = Camera::Projection::kPerspective;
  c.eye_m = eye_m;
  c.target_m = target_m;
  c.up = up;
  c.fov_y_deg = fov_y_deg;
  return c;
}

std::string CameraProblem(const Camera& c) {
  if (!c.eye_m.allFinite() || !c.target_m.allFinite() || !c.up.allFinite()) {
    return "camera: non-finite eye, target or up";
  }
  const Eigen::Vector3d view = c.target_m - c.eye_m;
  if (view.norm() < 1e-9) return "camera: eye and target coincide";
  if (view.normalized().cross(c.up).norm() < 1e-6 * c.up.norm() || c.up.norm() < 1e-12) {
    return "camera: up is zero or parallel to the view direction";
  }
  if (!(c.near_m > 0.0) || !(c.far_m > c.near_m)) return "camera: need 0 < near_m < far_m";
  if (c.projection == Camera::Projection::kPerspective &&
      !(c.fov_y_deg > 0.0 && c.fov_y_deg < 180.0)) {
    return "camera: fov_y_deg must be in (0, 180)";
  }
  if (c.projection == Camera::Projection::kOrthographic && !(c.ortho_height_m > 0.0)) {
    return "camera: ortho_height_m must be > 0";
  }
  return {};
}

Eigen::Matrix4d ViewMatrix(const Camera& c) {
  // eye basis: z points back from the target, x to the right, y up
  const Eigen::Vector3d z = (c.eye_m - c.target_m).normalized();
  const Eigen::Vector3d x = c.up.cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = x.transpose();
  m.block<1, 3>(1, 0) = y.transpose();
  m.block<1, 3>(2, 0) = z.transpose();
  m(0, 3) = -x.dot(c.eye_m);
  m(1, 3) = -y.dot(c.eye_m);
  m(2, 3) = -z.dot(c.eye_m);
  return m;
}

Eigen::Matrix4d ProjectionMatrix(const Camera& c, double aspect) {
  const double n = c.near_m;
  const double f = c.far_m;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  if (c.projection == Camera::Projection::kOrthographic) {
    // glOrtho(-w/2, w/2, -h/2, h/2, n, f)
    const double h = c.ortho_height_m;
    const double w = h * aspect;
    p(0, 0) = 2.0 / w;
    p(1, 1) = 2.0 / h;
    p(2, 2) = -2.0 / (f - n);
    p(2, 3) = -(f + n) / (f - n);
    p(3, 3) = 1.0;
  } else {
    // gluPerspective(fov_y, aspect, n, f)
    const double t = 1.0 / std::tan(0.5 * c.fov_y_deg * kDegToRad);
    p(0, 0) = t / aspect;
    p(1, 1) = t;
    p(2, 2) = -(f + n) / (f - n);
    p(2, 3) = -2.0 * f * n / (f - n);
    p(3, 2) = -1.0;
  }
  return p;
}

Eigen::Vector2d ProjectToPixel(const Camera& c, int width_px, int height_px,
                               const Eigen::Vector3d& p_W) {
  const double aspect = static_cast<double>(width_px) / height_px;
  const Eigen::Vector4d clip =
      ProjectionMatrix(c, aspect) * ViewMatrix(c) * Eigen::Vector4d(p_W.x(), p_W.y(), p_W.z(), 1);
  const double ndc_x = clip.x() / clip.w();
  const double ndc_y = clip.y() / clip.w();
  return {0.5 * (ndc_x + 1.0) * width_px, 0.5 * (1.0 - ndc_y) * height_px};
}

std::optional<Eigen::Vector3d> PixelToGround(const Camera& c, int width_px, int height_px,
                                             const Eigen::Vector2d& pixel) {
  const double aspect = static_cast<double>(width_px) / height_px;
  const Eigen::Matrix4d inverse = (ProjectionMatrix(c, aspect) * ViewMatrix(c)).inverse();
  const double ndc_x = 2.0 * pixel.x() / width_px - 1.0;
  const double ndc_y = 1.0 - 2.0 * pixel.y() / height_px;
  // the ray from the near plane to the far plane through the pixel
  const Eigen::Vector4d a = inverse * Eigen::Vector4d(ndc_x, ndc_y, -1.0, 1.0);
  const Eigen::Vector4d b = inverse * Eigen::Vector4d(ndc_x, ndc_y, 1.0, 1.0);
  const Eigen::Vector3d p0 = a.head<3>() / a.w();
  const Eigen::Vector3d p1 = b.head<3>() / b.w();
  const double dz = p1.z() - p0.z();
  if (std::abs(dz) < 1e-12) return std::nullopt;
  const double t = -p0.z() / dz;
  if (t < 0.0) return std::nullopt;
  Eigen::Vector3d g = p0 + t * (p1 - p0);
  g.z() = 0.0;
  return g;
}

double MetresPerPixelAtTarget(const Camera& c, int height_px) {
  if (c.projection == Camera::Projection::kOrthographic) return c.ortho_height_m / height_px;
  const double d = (c.target_m - c.eye_m).norm();
  return 2.0 * d * std::tan(0.5 * c.fov_y_deg * kDegToRad) / height_px;
}

}  // namespace twistbench::render
