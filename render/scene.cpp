#include "render/scene.hpp"

#include <algorithm>
#include <cmath>

namespace twistbench::render {

namespace {

// the radius around a robot's origin its mesh stays within, m (a Pioneer 3-DX: 0.30 m behind
// the axle, 0.21 m ahead); bounds only need to be about right
constexpr double kRobotRadius = 0.35;

}  // namespace

Eigen::AlignedBox2d ContentBounds(const Scene& scene) {
  Eigen::AlignedBox2d box;
  for (const Polyline& line : scene.polylines) {
    for (const Eigen::Vector2d& p : line.points_m) box.extend(p);
  }
  for (const Region& r : scene.regions) {
    for (const Eigen::Vector2d& p : r.polygon_m) box.extend(p);
  }
  for (const Obstacle& o : scene.obstacles) {
    const double half_diagonal = 0.5 * o.size_m.head<2>().norm();
    box.extend(o.centre_m + Eigen::Vector2d(half_diagonal, half_diagonal));
    box.extend(o.centre_m - Eigen::Vector2d(half_diagonal, half_diagonal));
  }
  for (const RobotInstance& r : scene.robots) {
    const Eigen::Vector2d c(r.pose.x_m, r.pose.y_m);
    box.extend(c + Eigen::Vector2d(kRobotRadius, kRobotRadius));
    box.extend(c - Eigen::Vector2d(kRobotRadius, kRobotRadius));
  }
  for (const Arrow& a : scene.arrows) {
    box.extend(a.origin_m.head<2>());
    if (a.direction.norm() > 0.0) {
      box.extend((a.origin_m + a.length_m * a.direction.normalized()).head<2>());
    }
  }
  return box;
}

Camera TopDownCameraForScene(const Scene& scene, double margin_m) {
  const double aspect =
      scene.height_px > 0 ? static_cast<double>(scene.width_px) / scene.height_px : 1.0;
  return TopDownCamera(ContentBounds(scene), margin_m, aspect);
}

}  // namespace twistbench::render
