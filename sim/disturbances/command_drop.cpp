// command_drop: a command is lost with a probability (any backend)

#include "sim/disturbances/kinds.hpp"
#include "sim/scenario/random_stream.hpp"

namespace twistbench::disturbances {
namespace {

struct CommandDrop {
  double probability = 0.0;  ///< chance that a command is lost
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need;
    a.Visit(F(
        probability,
        {.key = "probability", .rule = Rule::kIn, .lo = 0.0, .hi = 1.0, .need = Need::kRequired}));
  }
};

const CommandDrop& Of(const DisturbanceSpec& d) { return d.Values<CommandDrop>(); }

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
      .doc = "Each command is lost with this probability; the robot keeps the last one.",
      .schema = SchemaOf<CommandDrop>,
      .key_rows = KeyRowsOf<CommandDrop>,
      .read = ReadDeclared<CommandDrop>,
      .values = ValuesOf<CommandDrop>,
      .is_no_op = IsNoOp,
      .command = Command,
  };
  return kind;
}

}  // namespace twistbench::disturbances
