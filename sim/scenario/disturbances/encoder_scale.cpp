// encoder_scale: a wheel's counts off by a factor, as from a worn tyre or a miscalibrated
// encoder that the odometry does not know about (any backend)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace yaml_read;

struct EncoderScale {
  double scale_error = 0.0;  ///< the selected wheels count (1 + scale_error) times their rotation
  template <typename List>
  void ListValues(List& list) const {
    list("scale_error", scale_error);
  }
};

const EncoderScale& Of(const DisturbanceSpec& d) { return d.Values<EncoderScale>(); }

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  EncoderScale v;
  RequireInRange(map, "scale_error", -0.5, 0.5, false, v.scale_error);
  spec.values = v;
}

bool IsNoOp(const DisturbanceSpec& d) { return Of(d).scale_error == 0.0; }

double CountFactor(const DisturbanceSpec& d, std::mt19937_64&) { return 1.0 + Of(d).scale_error; }

}  // namespace

const DisturbanceKind& EncoderScaleKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kEncoderScale,
      .name = "encoder_scale",
      .keys = {"start_s", "duration_s", "wheel", "scale_error"},
      .read = Read,
      .values = ValuesOf<EncoderScale>,
      .is_no_op = IsNoOp,
      .count_factor = CountFactor,
  };
  return kind;
}

}  // namespace twistbench::disturbances
