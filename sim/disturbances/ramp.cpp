// ramp: a static ramp, slope up, flat top, slope down (physics engines)

#include <utility>

#include "sim/disturbances/kinds.hpp"

namespace twistbench::disturbances {
namespace {

struct Ramp {
  Placement placement;  ///< centre on the floor and heading
  double width_m = 0.0;
  double height_m = 0.0;
  double run_m = 0.0;     ///< horizontal length of each slope
  double length_m = 0.0;  ///< length of the flat top (`top_m`)
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need;
    placement.Serialize(a);
    a.Visit(F(width_m,
              {.key = "width_m", .unit = "m", .rule = Rule::kPositive, .need = Need::kRequired}));
    a.Visit(F(height_m,
              {.key = "height_m", .unit = "m", .rule = Rule::kPositive, .need = Need::kRequired}));
    a.Visit(F(run_m, {.key = "run_m",
                      .unit = "m",
                      .rule = Rule::kPositive,
                      .doc = "horizontal length of each slope",
                      .need = Need::kRequired}));
    a.Visit(F(length_m, {.key = "top_m",
                         .unit = "m",
                         .rule = Rule::kNonNegative,
                         .doc = "length of the flat top"}));
  }
};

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
  physics.AddStaticHull(s.placement.pose(), points);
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
  const Eigen::Vector2d centre = d.placement.at_m;
  const double yaw = d.placement.heading_rad;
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
      .physics_only = true,
      .window = WindowKeys::kTerrain,
      .doc =
          "A prism on the floor centred at `at_m`, its length along `heading_deg`: a slope up over "
          "`run_m`, a flat top `top_m` long at `height_m`, a slope down over `run_m`.",
      .schema = SchemaOf<Ramp>,
      .key_rows = KeyRowsOf<Ramp>,
      .read = ReadDeclared<Ramp>,
      .values = ValuesOf<Ramp>,
      .build = Build,
      .terrain_marks = Marks,
  };
  return kind;
}

}  // namespace twistbench::disturbances
