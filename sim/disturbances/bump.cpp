// bump: a static box on the floor, a step or a bump (physics engines)

#include "sim/disturbances/kinds.hpp"

namespace twistbench::disturbances {
namespace {

struct Bump {
  Placement placement;  ///< centre on the floor and heading
  double length_m = 0.0, width_m = 0.0, height_m = 0.0;
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need;
    placement.Serialize(a);
    a.Visit(F(length_m,
              {.key = "length_m", .unit = "m", .rule = Rule::kPositive, .need = Need::kRequired}));
    a.Visit(F(width_m,
              {.key = "width_m", .unit = "m", .rule = Rule::kPositive, .need = Need::kRequired}));
    a.Visit(F(height_m,
              {.key = "height_m", .unit = "m", .rule = Rule::kPositive, .need = Need::kRequired}));
  }
};

void Build(const DisturbanceSpec& s, DisturbancePhysics& physics) {
  const Bump& v = s.Values<Bump>();
  physics.AddStaticBox(v.placement.pose(), Eigen::Vector3d(v.length_m, v.width_m, v.height_m));
}

void Marks(const DisturbanceSpec& d, double, TerrainMarks& marks) {
  const Bump& v = d.Values<Bump>();
  marks.obstacles.push_back({v.placement.at_m, Eigen::Vector3d(v.length_m, v.width_m, v.height_m),
                             v.placement.heading_rad});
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
