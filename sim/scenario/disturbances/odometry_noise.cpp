// odometry_noise: each counted increment off by a random share, an error growing with distance
// (any backend)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"
#include "sim/scenario/random_stream.hpp"

namespace twistbench::disturbances {
namespace {

using namespace yaml_read;

struct OdometryNoise {
  double std_fraction = 0.0;  ///< standard deviation of each increment's share
  template <typename List>
  void ListValues(List& list) const {
    list("std_fraction", std_fraction);
  }
};

const OdometryNoise& Of(const DisturbanceSpec& d) { return d.Values<OdometryNoise>(); }

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  OdometryNoise v;
  RequireInto(map, "std_fraction", Bound::kNonNegative, v.std_fraction);
  spec.values = v;
}

bool IsNoOp(const DisturbanceSpec& d) { return Of(d).std_fraction == 0.0; }

double CountFactor(const DisturbanceSpec& d, std::mt19937_64& rng) {
  return 1.0 + Of(d).std_fraction * StandardNormal(rng);
}

}  // namespace

const DisturbanceKind& OdometryNoiseKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kOdometryNoise,
      .name = "odometry_noise",
      .keys = {"start_s", "duration_s", "wheel", "std_fraction"},
      .read = Read,
      .values = ValuesOf<OdometryNoise>,
      .is_no_op = IsNoOp,
      .count_factor = CountFactor,
  };
  return kind;
}

}  // namespace twistbench::disturbances
