// command_delay: commands reach the robot n periods late, plus jitter (any backend)

#include <climits>
#include <cstdint>

#include <fmt/format.h>

#include "sim/disturbances/kinds.hpp"
#include "sim/disturbances/reading.hpp"
#include "sim/scenario/random_stream.hpp"

namespace twistbench::disturbances {
namespace {

using namespace yaml_read;

struct CommandDelay {
  int delay_periods = 0;  ///< whole control periods
  double jitter_s = 0.0;  ///< extra delay, uniform in [0, jitter_s]
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need, schema::ReadBy;
    a.Visit(F(delay_periods, {.key = "periods",
                              .doc = "whole control periods, >= 0 and below 2^31",
                              .type = "whole number",
                              .need = Need::kRequired,
                              .read_by = ReadBy::kOwnCode}));
    a.Visit(F(jitter_s, {.key = "jitter_s",
                         .unit = "s",
                         .rule = Rule::kNonNegative,
                         .doc = "< `controller.period_s`",
                         .read_by = ReadBy::kOwnCode}));
  }
};

const CommandDelay& Of(const DisturbanceSpec& d) { return d.Values<CommandDelay>(); }

void Read(const MapReader& map, const DisturbanceContext& context, DisturbanceSpec& spec) {
  ErrorList& errors = map.errors();
  CommandDelay& v = ReadValues<CommandDelay>(map, spec);
  if (const TreeNode* node = map.Require("periods")) {
    if (const auto periods = AsSeed(errors, *node, map.Path("periods"))) {
      if (*periods > static_cast<std::uint64_t>(INT_MAX)) {
        errors.Add(node->source, map.Path("periods"),
                   fmt::format("must be below 2^31 (got {})", Describe(*node)));
      } else {
        v.delay_periods = static_cast<int>(*periods);
      }
    }
  }
  if (const TreeNode* node = map.Get("jitter_s")) {
    if (ReadNumber(map, "jitter_s", v.jitter_s, Bound::kNonNegative) && context.period_s &&
        v.jitter_s >= *context.period_s) {
      errors.Add(node->source, map.Path("jitter_s"),
                 fmt::format("must be < controller.period_s = {} s (got {})", *context.period_s,
                             Describe(*node)));
    }
  }
}

bool IsNoOp(const DisturbanceSpec& d) { return Of(d).delay_periods == 0 && Of(d).jitter_s == 0.0; }

// whole periods plus a uniform draw in [0, jitter_s]; the draw is made whatever the others drew
void Command(const DisturbanceSpec& d, double period_s, std::mt19937_64& rng, CommandFate& fate) {
  fate.delay_s += Of(d).delay_periods * period_s + Of(d).jitter_s * Uniform01(rng);
}

}  // namespace

const DisturbanceKind& CommandDelayKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kCommandDelay,
      .name = "command_delay",
      .doc =
          "Each command reaches the robot `periods` control periods late, plus a delay drawn "
          "uniformly from [0, `jitter_s`].",
      .schema = SchemaOf<CommandDelay>,
      .key_rows = KeyRowsOf<CommandDelay>,
      .read = Read,
      .values = ValuesOf<CommandDelay>,
      .is_no_op = IsNoOp,
      .command = Command,
  };
  return kind;
}

}  // namespace twistbench::disturbances
