// command_delay: commands reach the robot n periods late, plus jitter (any backend)

#include <fmt/format.h>

#include <climits>
#include <cstdint>

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"
#include "sim/scenario/random_stream.hpp"

namespace twistbench::disturbances {
namespace {

using namespace scenario_internal;

void Read(const MapReader& map, const DisturbanceContext& context, DisturbanceSpec& spec) {
  ErrorList& errors = map.errors();
  if (const TreeNode* node = map.Require("periods")) {
    if (const auto periods = AsSeed(errors, *node, map.Path("periods"))) {
      if (*periods > static_cast<std::uint64_t>(INT_MAX)) {
        errors.Add(node->source, map.Path("periods"),
                   fmt::format("must be below 2^31 (got {})", Describe(*node)));
      } else {
        spec.delay_periods = static_cast<int>(*periods);
      }
    }
  }
  if (const TreeNode* node = map.Get("jitter_s")) {
    if (ReadNumber(map, "jitter_s", spec.jitter_s, Bound::kNonNegative) && context.period_s &&
        spec.jitter_s >= *context.period_s) {
      errors.Add(node->source, map.Path("jitter_s"),
                 fmt::format("must be < controller.period_s = {} s (got {})", *context.period_s,
                             Describe(*node)));
    }
  }
}

bool IsNoOp(const DisturbanceSpec& spec) { return spec.delay_periods == 0 && spec.jitter_s == 0.0; }

// whole periods plus a uniform draw in [0, jitter_s]; the draw is made whatever the others drew
void Command(const DisturbanceSpec& d, double period_s, std::mt19937_64& rng, CommandFate& fate) {
  fate.delay_s += d.delay_periods * period_s + d.jitter_s * Uniform01(rng);
}

}  // namespace

const DisturbanceKind& CommandDelayKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kCommandDelay,
      .name = "command_delay",
      .keys = {"start_s", "duration_s", "periods", "jitter_s"},
      .read = Read,
      .is_no_op = IsNoOp,
      .command = Command,
  };
  return kind;
}

}  // namespace twistbench::disturbances
