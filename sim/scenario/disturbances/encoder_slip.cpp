// encoder_slip: a fraction of a wheel's rotation is not counted (any backend)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace scenario_internal;

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  RequireInRange(map, "fraction", 0.0, 1.0, true, spec.slip_fraction);
}

bool IsNoOp(const DisturbanceSpec& spec) { return spec.slip_fraction == 0.0; }

double CountFactor(const DisturbanceSpec& d, std::mt19937_64&) { return 1.0 - d.slip_fraction; }

}  // namespace

const DisturbanceKind& EncoderSlipKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kEncoderSlip,
      .name = "encoder_slip",
      .keys = {"start_s", "duration_s", "wheel", "fraction"},
      .read = Read,
      .is_no_op = IsNoOp,
      .count_factor = CountFactor,
  };
  return kind;
}

}  // namespace twistbench::disturbances
