// command_drop: a command is lost with a probability (any backend)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"
#include "sim/scenario/random_stream.hpp"

namespace twistbench::disturbances {
namespace {

using namespace scenario_internal;

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  RequireInRange(map, "probability", 0.0, 1.0, false, spec.probability);
}

bool IsNoOp(const DisturbanceSpec& spec) { return spec.probability == 0.0; }

// one draw per command, whatever the others drew
void Command(const DisturbanceSpec& d, double, std::mt19937_64& rng, CommandFate& fate) {
  fate.dropped |= Uniform01(rng) < d.probability;
}

}  // namespace

const DisturbanceKind& CommandDropKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kCommandDrop,
      .name = "command_drop",
      .keys = {"start_s", "duration_s", "probability"},
      .read = Read,
      .is_no_op = IsNoOp,
      .command = Command,
  };
  return kind;
}

}  // namespace twistbench::disturbances
