// encoder_noise: white noise on the tick counts at each read (any backend)

#include "sim/disturbances/kinds.hpp"
#include "sim/scenario/random_stream.hpp"

namespace twistbench::disturbances {
namespace {

struct EncoderNoise {
  double std_ticks = 0.0;  ///< standard deviation per read
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need;
    a.Visit(F(std_ticks, {.key = "std_ticks",
                          .unit = "ticks",
                          .rule = Rule::kNonNegative,
                          .doc = "standard deviation per read",
                          .need = Need::kRequired}));
  }
};

const EncoderNoise& Of(const DisturbanceSpec& d) { return d.Values<EncoderNoise>(); }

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
      .wheel = true,
      .doc = "White noise on the counts at each read; it does not accumulate.",
      .schema = SchemaOf<EncoderNoise>,
      .key_rows = KeyRowsOf<EncoderNoise>,
      .read = ReadDeclared<EncoderNoise>,
      .values = ValuesOf<EncoderNoise>,
      .is_no_op = IsNoOp,
      .reading = Reading,
  };
  return kind;
}

}  // namespace twistbench::disturbances
