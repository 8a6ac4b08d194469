// bump: a static box on the floor, a step or a bump (physics engines)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace yaml_read;

struct Bump {
  Pose2 pose;  ///< centre on the floor and heading (x along the length)
  double length_m = 0.0, width_m = 0.0, height_m = 0.0;
  template <typename List>
  void ListValues(List& list) const {
    list("pose", pose);
    list("length_m", length_m);
    list("width_m", width_m);
    list("height_m", height_m);
  }
};

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  Bump v;
  ReadPlacement(map, v.pose);
  RequireInto(map, "length_m", Bound::kPositive, v.length_m);
  RequireInto(map, "width_m", Bound::kPositive, v.width_m);
  RequireInto(map, "height_m", Bound::kPositive, v.height_m);
  spec.values = v;
}

void Build(const DisturbanceSpec& s, DisturbancePhysics& physics) {
  const Bump& v = s.Values<Bump>();
  physics.AddStaticBox(v.pose, Eigen::Vector3d(v.length_m, v.width_m, v.height_m));
}

void Marks(const DisturbanceSpec& d, double, TerrainMarks& marks) {
  const Bump& v = d.Values<Bump>();
  marks.obstacles.push_back({Eigen::Vector2d(v.pose.x_m, v.pose.y_m),
                             Eigen::Vector3d(v.length_m, v.width_m, v.height_m), v.pose.theta_rad});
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
      .values = ValuesOf<Bump>,
      .build = Build,
      .terrain_marks = Marks,
  };
  return kind;
}

}  // namespace twistbench::disturbances
