// The `twistbench` command line: run, bench.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "sim/run/recorder.hpp"
#include "sim/run/runner.hpp"
#include "sim/scenario/scenario_loader.hpp"
#include "study_commands.hpp"

namespace tb = twistbench;

#ifdef TWISTBENCH_HAVE_BENCHMARK
int RunBenchmarks(std::vector<std::string> args);  // tools/bench.cpp
#endif

namespace {

constexpr int kExitOk = 0;
constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;

std::string Fixed(double x, int digits) {
  if (std::isnan(x)) return "never";
  return fmt::format("{:.{}f}", x, digits);
}

void PrintSummary(const tb::Scenario& sc, const tb::RunResult& r, const std::filesystem::path& dir) {
  const tb::RunMetrics& m = r.metrics;
  const char* law[] = {"stsmc", "smc", "smc_bl", "fl"};
  fmt::print("{} ({}, {} backend): {} periods of {} s, status {}{}\n", sc.name,
             law[static_cast<int>(sc.controller.type)], sc.robot.backend == tb::BackendType::kBullet ? "bullet" : "kinematic", m.periods,
             sc.controller.period_s, tb::RunStatusName(r.status),
             r.reason.empty() ? "" : " (" + r.reason + ")");
  fmt::print("  {:<30}{:>14}{:>14}\n", fmt::format("true errors, t >= {} s", sc.metrics.transient_s),
             "Lh_e [m]", "phi_e [rad]");
  auto line = [](const char* label, double a, double b, int digits) {
    fmt::print("  {:<30}{:>14}{:>14}\n", label, Fixed(a, digits), Fixed(b, digits));
  };
  line("RMS", m.channel[0].rms, m.channel[1].rms, 5);
  line("max |e|", m.channel[0].max_abs, m.channel[1].max_abs, 5);
  line("IAE [unit s]", m.channel[0].iae, m.channel[1].iae, 5);
  line("reaching time of s [s]", m.channel[0].reaching_time_s, m.channel[1].reaching_time_s, 1);
  line("settling time of e [s]", m.channel[0].settling_time_s, m.channel[1].settling_time_s, 1);
  line("sign changes of s [1/s]", m.channel[0].s_sign_changes_per_s,
       m.channel[1].s_sign_changes_per_s, 3);
  const tb::RunMetrics& fb = r.feedback_metrics;
  if (fb.channel[0].rms != m.channel[0].rms || fb.channel[1].rms != m.channel[1].rms) {
    line("RMS as the controller saw it", fb.channel[0].rms, fb.channel[1].rms, 5);
  }
  fmt::print("  chattering: TV of v_cmd {:.4f} m/s per s, TV of w_cmd {:.4f} rad/s per s\n",
             m.tv_v_mps_per_s, m.tv_w_radps_per_s);
  fmt::print("  effort: RMS v_cmd {:.3f} m/s, RMS w_cmd {:.3f} rad/s; peak |v| {:.3f} m/s, "
             "peak |w| {:.3f} rad/s; saturated {:.1f} % of periods\n",
             m.effort_v, m.effort_w, m.peak_v_mps, m.peak_w_radps, 100.0 * m.saturated_fraction);
  fmt::print("  wrote {}/{{log.csv,metrics.json,scenario.yaml}}\n",
             std::filesystem::proximate(dir).string());
}

int Run(const std::string& file, const std::string& out, const std::vector<std::string>& sets,
        bool quiet) {
  tb::LoadResult loaded = tb::LoadScenario(file, sets);
  if (!loaded.errors.empty()) {
    for (const tb::ConfigError& e : loaded.errors) fmt::print(stderr, "{}\n", e.Format());
    fmt::print(stderr, "twistbench: {} error{} in {}; nothing was run\n", loaded.errors.size(),
               loaded.errors.size() == 1 ? "" : "s", file);
    return kExitBadInput;
  }
  const tb::Scenario& sc = *loaded.scenario;
  const std::filesystem::path dir = !out.empty()                 ? std::filesystem::path(out)
                                    : !sc.output.dir.empty()     ? sc.output.dir
                                                                 : std::filesystem::path("runs") / sc.name;
  const tb::RunResult result = tb::RunScenario(sc);
  if (std::string err = tb::WriteRunOutputs(dir, sc, loaded.effective_yaml, result); !err.empty()) {
    fmt::print(stderr, "twistbench: {}\n", err);
    return kExitRunFailed;
  }
  if (!quiet) PrintSummary(sc, result, dir);
  return result.status == tb::RunStatus::kOk ? kExitOk : kExitRunFailed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"twistbench: trajectory-tracking control testbed for the Pioneer 3-DX "
               "(super-twisting vs conventional sliding-mode control)"};
  app.set_version_flag("--version", std::string("twistbench ") + TWISTBENCH_VERSION);
  app.require_subcommand(1);

  CLI::App* run = app.add_subcommand("run", "Run one scenario and write log.csv, metrics.json");
  std::string scenario_file, out_dir;
  std::vector<std::string> sets;
  bool quiet = false;
  run->add_option("SCENARIO", scenario_file, "Scenario YAML file")->required();
  run->add_option("--out", out_dir, "Output folder (default: the scenario's output.dir, else runs/NAME)");
  run->add_option("--set", sets, "Override a scalar: key.path=value (repeatable)")
      ->allow_extra_args(false);
  run->add_flag("-q,--quiet", quiet, "Print no summary");

  const auto study_commands = tb::cli::AddStudyCommands(app);

#ifdef TWISTBENCH_HAVE_BENCHMARK
  CLI::App* bench = app.add_subcommand(
      "bench", "Run the Google Benchmark cases (extra flags go to Google Benchmark)");
  bench->allow_extras();
  bench->prefix_command();
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  if (run->parsed()) return Run(scenario_file, out_dir, sets, quiet);
  if (auto code = tb::cli::RunStudyCommands(*study_commands)) return *code;
#ifdef TWISTBENCH_HAVE_BENCHMARK
  if (bench->parsed()) return RunBenchmarks(bench->remaining());
#endif
  return kExitBadInput;
}
