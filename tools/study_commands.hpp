#pragma once
// `twistbench batch`, `merge` and `compare`: their options and what they run.

#include <memory>
#include <optional>

#include <CLI/CLI.hpp>

namespace twistbench::cli {

struct StudyCommands;

/// Adds the batch, merge and compare subcommands to `app`.
std::shared_ptr<StudyCommands> AddStudyCommands(CLI::App& app);

/// Runs the one that was parsed; nullopt when none was.
std::optional<int> RunStudyCommands(const StudyCommands& commands);

}  // namespace twistbench::cli
