// gyro_drift: a gyro bias growing linearly with time, drift * (t - start_s) (any backend)

#include "sim/disturbances/kinds.hpp"

namespace twistbench::disturbances {
namespace {

struct GyroDrift {
  double drift_radps_per_s = 0.0;  ///< bias = drift * (t - start_s)
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need;
    a.Visit(F(drift_radps_per_s, {.key = "drift_radps_per_s",
                                  .unit = "rad/s per s",
                                  .doc = "any sign",
                                  .need = Need::kRequired}));
  }
};

const GyroDrift& Of(const DisturbanceSpec& d) { return d.Values<GyroDrift>(); }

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
      .doc = "A gyro bias growing as drift * (t - `start_s`).",
      .schema = SchemaOf<GyroDrift>,
      .key_rows = KeyRowsOf<GyroDrift>,
      .read = ReadDeclared<GyroDrift>,
      .values = ValuesOf<GyroDrift>,
      .is_no_op = IsNoOp,
      .reading = Reading,
      .gyro_angle = GyroAngle,
  };
  return kind;
}

}  // namespace twistbench::disturbances
