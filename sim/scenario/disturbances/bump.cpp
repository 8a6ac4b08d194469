// bump: a static box on the floor, a step or a bump (physics engines)

#include "sim/scenario/disturbances/kinds.hpp"

namespace twistbench::disturbances {
namespace {

struct Bump {
  Eigen::Vector2d at_m = Eigen::Vector2d::Zero();  ///< centre on the floor
  double heading_rad = 0.0;                        ///< the length's direction
  double length_m = 0.0, width_m = 0.0, height_m = 0.0;
  Pose2 pose() const { return {at_m.x(), at_m.y(), heading_rad}; }
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule;
    a.Visit(F(
        at_m,
        {.key = "at_m", .unit = "m", .doc = "centre on the floor (world x, y)", .required = true}));
    a.Visit(F(
        heading_rad,
        {.key = "heading_deg", .unit = "deg", .doc = "direction of its length", .degrees = true}));
    a.Visit(
        F(length_m, {.key = "length_m", .unit = "m", .rule = Rule::kPositive, .required = true}));
    a.Visit(F(width_m, {.key = "width_m", .unit = "m", .rule = Rule::kPositive, .required = true}));
    a.Visit(
        F(height_m, {.key = "height_m", .unit = "m", .rule = Rule::kPositive, .required = true}));
  }
};

void Build(const DisturbanceSpec& s, DisturbancePhysics& physics) {
  const Bump& v = s.Values<Bump>();
  physics.AddStaticBox(v.pose(), Eigen::Vector3d(v.length_m, v.width_m, v.height_m));
}

void Marks(const DisturbanceSpec& d, double, TerrainMarks& marks) {
  const Bump& v = d.Values<Bump>();
  marks.obstacles.push_back(
      {v.at_m, Eigen::Vector3d(v.length_m, v.width_m, v.height_m), v.heading_rad});
}

}  // namespace

const DisturbanceKind& BumpKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kBump,
      .name = "bump",
      .physics_only = true,
      .window = WindowKeys::kTerrain,
      .doc = "A box on the floor centred at `at_m`: a step or a bump to drive over.",
      .schema = SchemaOf<Bump>,
      .key_rows = KeyRowsOf<Bump>,
      .read = ReadDeclared<Bump>,
      .values = ValuesOf<Bump>,
      .build = Build,
      .terrain_marks = Marks,
  };
  return kind;
}

}  // namespace twistbench::disturbances
