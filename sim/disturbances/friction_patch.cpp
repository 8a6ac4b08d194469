// friction_patch: a polygon of floor with its own friction (bullet, mujoco)

#include <cmath>

#include "sim/disturbances/kinds.hpp"
#include "sim/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace yaml_read;

struct FrictionPatch {
  std::vector<Eigen::Vector2d> polygon_m;  ///< region on the floor (>= 3 points)
  double friction = 0.9;                   ///< wheel and caster friction in it
  double lateral_friction = NAN;           ///< along the axle (NaN: = friction)
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need, schema::ReadBy;
    a.Visit(F(polygon_m, {.key = "polygon_m",
                          .unit = "m",
                          .doc = "at least 3 points, consecutive ones distinct; it does not cross "
                                 "itself; area >= 1e-6 m^2; either winding",
                          .type = "list of [x, y] points",
                          .need = Need::kRequired,
                          .read_by = ReadBy::kOwnCode}));
    a.Visit(F(friction, {.key = "friction",
                         .rule = Rule::kPositive,
                         .doc = "along the rolling direction",
                         .need = Need::kRequired}));
    a.Visit(F(
        lateral_friction,
        {.key = "lateral_friction",
         .rule = Rule::kPositive,
         .doc =
             "along the axle; on `mujoco`, equal to `friction` (its contact friction is isotropic)",
         .fallback = "= `friction`",
         .read_by = ReadBy::kOwnCode}));
  }
};

void Read(const MapReader& map, const DisturbanceContext& context, DisturbanceSpec& spec) {
  const std::size_t problems = map.errors().errors().size();
  FrictionPatch& v = ReadValues<FrictionPatch>(map, spec);
  const bool friction_read = map.errors().errors().size() == problems;
  if (const TreeNode* node = map.Require("polygon_m")) {
    ReadPolygon(map.errors(), *node, map.Path("polygon_m"), v.polygon_m);
  }
  if (ReadNumber(map, "lateral_friction", v.lateral_friction, Bound::kPositive) && friction_read &&
      context.backend == BackendType::kMujoco && !std::isnan(v.lateral_friction) &&
      v.lateral_friction != v.friction) {
    // MuJoCo's contact friction is the same in every direction along the floor
    map.errors().Add(map.Get("lateral_friction")->source, map.Path("lateral_friction"),
                     fmt::format("must equal friction with robot.backend: mujoco, whose contact "
                                 "friction is isotropic (got {})",
                                 Describe(*map.Get("lateral_friction"))));
  }
}

// slippery below the model's wheel friction, grippy otherwise
void Marks(const DisturbanceSpec& spec, double wheel_friction, TerrainMarks& marks) {
  const FrictionPatch& d = spec.Values<FrictionPatch>();
  marks.regions.push_back(
      {d.polygon_m, d.friction < wheel_friction ? RegionStyle::kSlippery : RegionStyle::kGrippy});
}

// even-odd rule
bool InsidePolygon(const std::vector<Eigen::Vector2d>& poly, double x, double y) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > y) != (b.y() > y) && x < (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

// a wheel or the caster whose centre is inside the polygon gets the patch's friction
void Physics(const DisturbanceSpec& spec, double t_s, PhysicsState&, DisturbancePhysics& physics) {
  if (!spec.InWindow(t_s)) return;
  const FrictionPatch& s = spec.Values<FrictionPatch>();
  for (int part = 0; part < 3; ++part) {
    const Eigen::Vector2d p = physics.PartXY(part);
    if (InsidePolygon(s.polygon_m, p.x(), p.y())) {
      physics.SetFriction(part, s.friction,
                          std::isnan(s.lateral_friction) ? s.friction : s.lateral_friction);
    }
  }
}

}  // namespace

const DisturbanceKind& FrictionPatchKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kFrictionPatch,
      .name = "friction_patch",
      .physics_only = true,
      .doc =
          "A wheel or the caster whose centre is inside the polygon (world x, y) gets these "
          "coefficients instead of the model's.",
      .schema = SchemaOf<FrictionPatch>,
      .key_rows = KeyRowsOf<FrictionPatch>,
      .read = Read,
      .values = ValuesOf<FrictionPatch>,
      .physics = Physics,
      .terrain_marks = Marks,
  };
  return kind;
}

}  // namespace twistbench::disturbances
