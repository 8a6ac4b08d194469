#pragma once
/// Checks of command-line values shared by the commands (CLI11 validators): a failed check is a
/// usage error, exit 2, with the option named.

#include <cmath>
#include <string>

#include <CLI/CLI.hpp>

namespace twistbench::cli {

/// A path that must not be empty: `--out ''` used to fall back silently to the default.
inline CLI::Validator NonEmptyPath() {
  return CLI::Validator(
      [](std::string& value) {
        return value.empty() ? std::string("must not be empty") : std::string();
      },
      "PATH");
}

/// A finite number > 0: CLI11's PositiveNumber lets nan through (nan <= 0 is false).
inline CLI::Validator FinitePositive() {
  return CLI::Validator(
      [](std::string& value) {
        double x = 0.0;
        try {
          std::size_t used = 0;
          x = std::stod(value, &used);
          if (used != value.size()) return std::string("expected a number, got " + value);
        } catch (const std::exception&) {
          return std::string("expected a number, got " + value);
        }
        return std::isfinite(x) && x > 0.0 ? std::string()
                                           : std::string("must be finite and > 0, got " + value);
      },
      "NUMBER > 0");
}

/// `-j`: 0 for every core, or that many workers (CLI11's NonNegativeNumber names its range up to
/// the largest double).
inline CLI::Validator Workers() {
  return CLI::Validator(
      [](std::string& value) {
        return !value.empty() && value.front() == '-'
                   ? std::string("must be 0 (every core) or more, got " + value)
                   : std::string();
      },
      "N >= 0");
}

}  // namespace twistbench::cli
