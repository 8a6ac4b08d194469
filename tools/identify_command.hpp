#pragma once
// `twistbench identify RUN_DIR`: De La Cruz and Carelli's velocity model fitted to a run's
// log.csv (sim/identify/). Added to the CLI like the study commands.

#include <memory>
#include <optional>

#include <CLI/CLI.hpp>

namespace twistbench::cli {

struct IdentifyCommand;

/// Adds the identify subcommand to `app`.
std::shared_ptr<IdentifyCommand> AddIdentifyCommand(CLI::App& app);

/// Runs it when it was parsed; nullopt when it was not.
std::optional<int> RunIdentifyCommand(const IdentifyCommand& command);

}  // namespace twistbench::cli
