// command_drop: a command is lost with a probability (any backend)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"
#include "sim/scenario/random_stream.hpp"

namespace twistbench::disturbances {
namespace {

using namespace yaml_read;

struct CommandDrop {
  double probability = 0.0;  ///< chance that a command is lost
  template <typename List>
  void ListValues(List& list) const {
    list("probability", probability);
  }
};

const CommandDrop& Of(const DisturbanceSpec& d) { return d.Values<CommandDrop>(); }

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  CommandDrop v;
  RequireInRange(map, "probability", 0.0, 1.0, false, v.probability);
  spec.values = v;
}

bool IsNoOp(const DisturbanceSpec& d) { return Of(d).probability == 0.0; }

// one draw per command, whatever the others drew
void Command(const DisturbanceSpec& d, double, std::mt19937_64& rng, CommandFate& fate) {
  fate.dropped |= Uniform01(rng) < Of(d).probability;
}

}  // namespace

const DisturbanceKind& CommandDropKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kCommandDrop,
      .name = "command_drop",
      .keys = {"start_s", "duration_s", "probability"},
      .read = Read,
      .values = ValuesOf<CommandDrop>,
      .is_no_op = IsNoOp,
      .command = Command,
  };
  return kind;
}

}  // namespace twistbench::disturbances
