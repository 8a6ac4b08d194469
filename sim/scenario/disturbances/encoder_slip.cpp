// encoder_slip: a fraction of a wheel's rotation is not counted (any backend)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace yaml_read;

struct EncoderSlip {
  double slip_fraction = 0.0;  ///< share of rotation not counted, [0, 1)
  template <typename List>
  void ListValues(List& list) const {
    list("slip_fraction", slip_fraction);
  }
};

const EncoderSlip& Of(const DisturbanceSpec& d) { return d.Values<EncoderSlip>(); }

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  EncoderSlip v;
  RequireInRange(map, "fraction", 0.0, 1.0, true, v.slip_fraction);
  spec.values = v;
}

bool IsNoOp(const DisturbanceSpec& d) { return Of(d).slip_fraction == 0.0; }

double CountFactor(const DisturbanceSpec& d, std::mt19937_64&) { return 1.0 - Of(d).slip_fraction; }

}  // namespace

const DisturbanceKind& EncoderSlipKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kEncoderSlip,
      .name = "encoder_slip",
      .keys = {"start_s", "duration_s", "wheel", "fraction"},
      .read = Read,
      .values = ValuesOf<EncoderSlip>,
      .is_no_op = IsNoOp,
      .count_factor = CountFactor,
  };
  return kind;
}

}  // namespace twistbench::disturbances
