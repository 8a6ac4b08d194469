// gyro_drift: a gyro bias growing linearly with time, drift * (t - start_s) (any backend)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace yaml_read;

struct GyroDrift {
  double drift_radps_per_s = 0.0;  ///< bias = drift * (t - start_s)
  template <typename List>
  void ListValues(List& list) const {
    list("drift_radps_per_s", drift_radps_per_s);
  }
};

const GyroDrift& Of(const DisturbanceSpec& d) { return d.Values<GyroDrift>(); }

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  GyroDrift v;
  RequireInto(map, "drift_radps_per_s", Bound::kAny, v.drift_radps_per_s);
  spec.values = v;
}

bool IsNoOp(const DisturbanceSpec& d) { return Of(d).drift_radps_per_s == 0.0; }

void Reading(const DisturbanceSpec& d, double t_s, std::mt19937_64&, std::array<double, 2>&,
             double& gyro_z_radps) {
  gyro_z_radps += Of(d).drift_radps_per_s * (t_s - d.start_s);
}

double GyroAngle(const DisturbanceSpec& d, double t_s, double dt_s) {
  return Of(d).drift_radps_per_s * (t_s - d.start_s) * dt_s;
}

}  // namespace

const DisturbanceKind& GyroDriftKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kGyroDrift,
      .name = "gyro_drift",
      .keys = {"start_s", "duration_s", "drift_radps_per_s"},
      .read = Read,
      .values = ValuesOf<GyroDrift>,
      .is_no_op = IsNoOp,
      .reading = Reading,
      .gyro_angle = GyroAngle,
  };
  return kind;
}

}  // namespace twistbench::disturbances
