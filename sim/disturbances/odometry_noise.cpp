// odometry_noise: each counted increment off by a random share, an error growing with distance
// (any backend)

#include "sim/disturbances/kinds.hpp"
#include "sim/scenario/random_stream.hpp"

namespace twistbench::disturbances {
namespace {

struct OdometryNoise {
  double std_fraction = 0.0;  ///< standard deviation of each increment's share
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need;
    a.Visit(F(std_fraction, {.key = "std_fraction",
                             .rule = Rule::kNonNegative,
                             .doc = "standard deviation of each increment's share",
                             .need = Need::kRequired}));
  }
};

const OdometryNoise& Of(const DisturbanceSpec& d) { return d.Values<OdometryNoise>(); }

bool IsNoOp(const DisturbanceSpec& d) { return Of(d).std_fraction == 0.0; }

double CountFactor(const DisturbanceSpec& d, std::mt19937_64& rng) {
  return 1.0 + Of(d).std_fraction * StandardNormal(rng);
}

}  // namespace

const DisturbanceKind& OdometryNoiseKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kOdometryNoise,
      .name = "odometry_noise",
      .wheel = true,
      .doc =
          "Each counted increment (one per read) is off by a random share: the odometry error "
          "grows as a random walk with distance.",
      .schema = SchemaOf<OdometryNoise>,
      .key_rows = KeyRowsOf<OdometryNoise>,
      .read = ReadDeclared<OdometryNoise>,
      .values = ValuesOf<OdometryNoise>,
      .is_no_op = IsNoOp,
      .count_factor = CountFactor,
  };
  return kind;
}

}  // namespace twistbench::disturbances
