// gyro_drift: a gyro bias growing linearly with time, drift * (t - start_s) (any backend)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace scenario_internal;

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  RequireInto(map, "drift_radps_per_s", Bound::kAny, spec.drift_radps_per_s);
}

bool IsNoOp(const DisturbanceSpec& spec) { return spec.drift_radps_per_s == 0.0; }

void Reading(const DisturbanceSpec& d, double t_s, std::mt19937_64&, std::array<double, 2>&,
             double& gyro_z_radps) {
  gyro_z_radps += d.drift_radps_per_s * (t_s - d.start_s);
}

double GyroAngle(const DisturbanceSpec& d, double t_s, double dt_s) {
  return d.drift_radps_per_s * (t_s - d.start_s) * dt_s;
}

}  // namespace

const DisturbanceKind& GyroDriftKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kGyroDrift,
      .name = "gyro_drift",
      .keys = {"start_s", "duration_s", "drift_radps_per_s"},
      .read = Read,
      .is_no_op = IsNoOp,
      .reading = Reading,
      .gyro_angle = GyroAngle,
  };
  return kind;
}

}  // namespace twistbench::disturbances
