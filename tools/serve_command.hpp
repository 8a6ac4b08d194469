#pragma once
// `twistbench serve`: the scenario's simulated robot behind the robot side of ARCOS on TCP, so
// ARIA programs (and the arcos backend) drive the physics Pioneer. Added to the CLI like the
// study commands.

#include <memory>
#include <optional>

#include <CLI/CLI.hpp>

namespace twistbench::cli {

struct ServeCommand;

/// Adds the serve subcommand to `app`.
std::shared_ptr<ServeCommand> AddServeCommand(CLI::App& app);

/// Runs it when it was parsed; nullopt when it was not.
std::optional<int> RunServeCommand(const ServeCommand& command);

}  // namespace twistbench::cli
