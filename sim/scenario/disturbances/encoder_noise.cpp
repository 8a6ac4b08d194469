// encoder_noise: white noise on the tick counts at each read (any backend)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"
#include "sim/scenario/random_stream.hpp"

namespace twistbench::disturbances {
namespace {

using namespace yaml_read;

struct EncoderNoise {
  double std_ticks = 0.0;  ///< standard deviation per read
  template <typename List>
  void ListValues(List& list) const {
    list("std_ticks", std_ticks);
  }
};

const EncoderNoise& Of(const DisturbanceSpec& d) { return d.Values<EncoderNoise>(); }

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  EncoderNoise v;
  RequireInto(map, "std_ticks", Bound::kNonNegative, v.std_ticks);
  spec.values = v;
}

bool IsNoOp(const DisturbanceSpec& d) { return Of(d).std_ticks == 0.0; }

// on the reading only: it does not accumulate
void Reading(const DisturbanceSpec& d, double, std::mt19937_64& rng, std::array<double, 2>& ticks,
             double&) {
  for (int i = 0; i < 2; ++i) {
    if (Selects(d.wheel, i)) ticks[i] += Of(d).std_ticks * StandardNormal(rng);
  }
}

}  // namespace

const DisturbanceKind& EncoderNoiseKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kEncoderNoise,
      .name = "encoder_noise",
      .keys = {"start_s", "duration_s", "wheel", "std_ticks"},
      .read = Read,
      .values = ValuesOf<EncoderNoise>,
      .is_no_op = IsNoOp,
      .reading = Reading,
  };
  return kind;
}

}  // namespace twistbench::disturbances
