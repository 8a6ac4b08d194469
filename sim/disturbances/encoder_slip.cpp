// encoder_slip: a fraction of a wheel's rotation is not counted (any backend)

#include "sim/disturbances/kinds.hpp"

namespace twistbench::disturbances {
namespace {

struct EncoderSlip {
  double slip_fraction = 0.0;  ///< share of rotation not counted, [0, 1)
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need;
    a.Visit(F(slip_fraction, {.key = "fraction",
                              .rule = Rule::kInOpenHigh,
                              .lo = 0.0,
                              .hi = 1.0,
                              .doc = "share of the rotation not counted",
                              .need = Need::kRequired}));
  }
};

const EncoderSlip& Of(const DisturbanceSpec& d) { return d.Values<EncoderSlip>(); }

bool IsNoOp(const DisturbanceSpec& d) { return Of(d).slip_fraction == 0.0; }

double CountFactor(const DisturbanceSpec& d, std::mt19937_64&) { return 1.0 - Of(d).slip_fraction; }

}  // namespace

const DisturbanceKind& EncoderSlipKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kEncoderSlip,
      .name = "encoder_slip",
      .wheel = true,
      .doc = "This share of the wheel's rotation is not counted.",
      .schema = SchemaOf<EncoderSlip>,
      .key_rows = KeyRowsOf<EncoderSlip>,
      .read = ReadDeclared<EncoderSlip>,
      .values = ValuesOf<EncoderSlip>,
      .is_no_op = IsNoOp,
      .count_factor = CountFactor,
  };
  return kind;
}

}  // namespace twistbench::disturbances
