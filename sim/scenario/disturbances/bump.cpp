// bump: a static box on the floor, a step or a bump (bullet)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace scenario_internal;

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  ReadPlacement(map, spec);
  RequireInto(map, "length_m", Bound::kPositive, spec.length_m);
  RequireInto(map, "width_m", Bound::kPositive, spec.width_m);
  RequireInto(map, "height_m", Bound::kPositive, spec.height_m);
}

void Build(const DisturbanceSpec& s, DisturbancePhysics& physics) {
  physics.AddStaticBox(s.pose, Eigen::Vector3d(s.length_m, s.width_m, s.height_m));
}

void Marks(const DisturbanceSpec& d, double, TerrainMarks& marks) {
  marks.obstacles.push_back({Eigen::Vector2d(d.pose.x_m, d.pose.y_m),
                             Eigen::Vector3d(d.length_m, d.width_m, d.height_m), d.pose.theta_rad});
}

}  // namespace

const DisturbanceKind& BumpKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kBump,
      .name = "bump",
      .keys = {"at_m", "heading_deg", "length_m", "width_m", "height_m"},
      .physics_only = true,
      .window = WindowKeys::kTerrain,
      .read = Read,
      .build = Build,
      .terrain_marks = Marks,
  };
  return kind;
}

}  // namespace twistbench::disturbances
