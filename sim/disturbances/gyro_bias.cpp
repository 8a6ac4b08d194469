// gyro_bias: a constant gyro bias (any backend)

#include "sim/disturbances/kinds.hpp"

namespace twistbench::disturbances {
namespace {

struct GyroBias {
  double bias_radps = 0.0;
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need;
    a.Visit(F(bias_radps,
              {.key = "bias_radps", .unit = "rad/s", .doc = "any sign", .need = Need::kRequired}));
  }
};

const GyroBias& Of(const DisturbanceSpec& d) { return d.Values<GyroBias>(); }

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
      .doc = "A constant added to the gyro rate.",
      .schema = SchemaOf<GyroBias>,
      .key_rows = KeyRowsOf<GyroBias>,
      .read = ReadDeclared<GyroBias>,
      .values = ValuesOf<GyroBias>,
      .is_no_op = IsNoOp,
      .reading = Reading,
      .gyro_angle = GyroAngle,
  };
  return kind;
}

}  // namespace twistbench::disturbances
