// gyro_bias: a constant gyro bias (any backend)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace yaml_read;

struct GyroBias {
  double bias_radps = 0.0;
  template <typename List>
  void ListValues(List& list) const {
    list("bias_radps", bias_radps);
  }
};

const GyroBias& Of(const DisturbanceSpec& d) { return d.Values<GyroBias>(); }

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  GyroBias v;
  RequireInto(map, "bias_radps", Bound::kAny, v.bias_radps);
  spec.values = v;
}

bool IsNoOp(const DisturbanceSpec& d) { return Of(d).bias_radps == 0.0; }

void Reading(const DisturbanceSpec& d, double, std::mt19937_64&, std::array<double, 2>&,
             double& gyro_z_radps) {
  gyro_z_radps += Of(d).bias_radps;
}

double GyroAngle(const DisturbanceSpec& d, double, double dt_s) { return Of(d).bias_radps * dt_s; }

}  // namespace

const DisturbanceKind& GyroBiasKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kGyroBias,
      .name = "gyro_bias",
      .keys = {"start_s", "duration_s", "bias_radps"},
      .read = Read,
      .values = ValuesOf<GyroBias>,
      .is_no_op = IsNoOp,
      .reading = Reading,
      .gyro_angle = GyroAngle,
  };
  return kind;
}

}  // namespace twistbench::disturbances
