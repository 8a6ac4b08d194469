// odometry_noise: each counted increment off by a random share, an error growing with distance
// (any backend)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"
#include "sim/scenario/random_stream.hpp"

namespace twistbench::disturbances {
namespace {

using namespace scenario_internal;

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  RequireInto(map, "std_fraction", Bound::kNonNegative, spec.std_fraction);
}

bool IsNoOp(const DisturbanceSpec& spec) { return spec.std_fraction == 0.0; }

double CountFactor(const DisturbanceSpec& d, std::mt19937_64& rng) {
  return 1.0 + d.std_fraction * StandardNormal(rng);
}

}  // namespace

const DisturbanceKind& OdometryNoiseKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kOdometryNoise,
      .name = "odometry_noise",
      .keys = {"start_s", "duration_s", "wheel", "std_fraction"},
      .read = Read,
      .is_no_op = IsNoOp,
      .count_factor = CountFactor,
  };
  return kind;
}

}  // namespace twistbench::disturbances
