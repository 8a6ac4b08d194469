// ramp: a static ramp, slope up, flat top, slope down (physics engines)

#include <utility>

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace yaml_read;

struct Ramp {
  Pose2 pose;  ///< centre on the floor and heading (x up the first slope)
  double width_m = 0.0;
  double height_m = 0.0;
  double run_m = 0.0;     ///< horizontal length of each slope
  double length_m = 0.0;  ///< length of the flat top (`top_m`)
  template <typename List>
  void ListValues(List& list) const {
    list("pose", pose);
    list("width_m", width_m);
    list("height_m", height_m);
    list("run_m", run_m);
    list("length_m", length_m);
  }
};

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  Ramp v;
  ReadPlacement(map, v.pose);
  RequireInto(map, "width_m", Bound::kPositive, v.width_m);
  RequireInto(map, "height_m", Bound::kPositive, v.height_m);
  RequireInto(map, "run_m", Bound::kPositive, v.run_m);
  ReadNumber(map, "top_m", v.length_m, Bound::kNonNegative);
  spec.values = v;
}

// slope up, flat top, slope down: a convex prism along x
void Build(const DisturbanceSpec& spec, DisturbancePhysics& physics) {
  const Ramp& s = spec.Values<Ramp>();
  std::vector<Eigen::Vector3d> points;
  const double foot = 0.5 * s.length_m + s.run_m, top = 0.5 * s.length_m;
  for (double y : {-0.5 * s.width_m, 0.5 * s.width_m}) {
    points.emplace_back(-foot, y, 0.0);
    points.emplace_back(foot, y, 0.0);
    points.emplace_back(-top, y, s.height_m);
    points.emplace_back(top, y, s.height_m);
  }
  physics.AddStaticHull(s.pose, points);
}

// the corners of a rectangle centred at `centre`, its x along `yaw_rad`
std::vector<Eigen::Vector2d> Rectangle(const Eigen::Vector2d& centre, double yaw_rad,
                                       double length_m, double width_m) {
  std::vector<Eigen::Vector2d> corners;
  for (const auto& [sx, sy] : {std::pair{1, 1}, {-1, 1}, {-1, -1}, {1, -1}}) {
    corners.push_back(centre +
                      Rotated(yaw_rad, Eigen::Vector2d(0.5 * sx * length_m, 0.5 * sy * width_m)));
  }
  return corners;
}

// two slope footprints and the flat top as a box
void Marks(const DisturbanceSpec& spec, double, TerrainMarks& marks) {
  const Ramp& d = spec.Values<Ramp>();
  const Eigen::Vector2d centre(d.pose.x_m, d.pose.y_m);
  const double yaw = d.pose.theta_rad;
  const double offset = 0.5 * (d.length_m + d.run_m);
  for (const double side : {1.0, -1.0}) {
    marks.regions.push_back({Rectangle(centre + Rotated(yaw, Eigen::Vector2d(side * offset, 0.0)),
                                       yaw, d.run_m, d.width_m),
                             RegionStyle::kSlope});
  }
  if (d.length_m > 0.0) {
    marks.obstacles.push_back({centre, Eigen::Vector3d(d.length_m, d.width_m, d.height_m), yaw});
  }
}

}  // namespace

const DisturbanceKind& RampKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kRamp,
      .name = "ramp",
      .keys = {"at_m", "heading_deg", "width_m", "height_m", "run_m", "top_m"},
      .physics_only = true,
      .window = WindowKeys::kTerrain,
      .read = Read,
      .values = ValuesOf<Ramp>,
      .build = Build,
      .terrain_marks = Marks,
  };
  return kind;
}

}  // namespace twistbench::disturbances
