#include "identify_command.hpp"

#include <cmath>
#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "cli_checks.hpp"
#include "sim/identify/identify.hpp"
#include "sim/io/atomic_file.hpp"
#include "sim/io/read_file.hpp"
#include "sim/outputs/plots.hpp"

namespace twistbench::cli {

namespace fs = std::filesystem;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;

std::string WithError(double value, double error, bool identified) {
  if (!identified) return "not excited";
  return std::isfinite(error) ? fmt::format("{:.4f} +- {:.4f}", value, error)
                              : fmt::format("{:.4f}", value);
}

}  // namespace

struct IdentifyCommand {
  CLI::App* app = nullptr;
  std::string run_dir, out_dir;
  double holdout = 0.3;
  bool quiet = false, no_plots = false;
};

std::shared_ptr<IdentifyCommand> AddIdentifyCommand(CLI::App& app) {
  auto c = std::make_shared<IdentifyCommand>();
  c->app = app.add_subcommand(
      "identify", "Fit the Pioneer's velocity model (De La Cruz-Carelli) to a run's log.csv");
  c->app->add_option("RUN_DIR", c->run_dir, "A run's output folder (its log.csv), or a log.csv")
      ->required();
  c->app
      ->add_option("--holdout", c->holdout,
                   "Share of the rows at the end held out of the fit and predicted (default 0.3)")
      ->check(CLI::Range(0.0, 0.9));
  c->app
      ->add_option("--out", c->out_dir,
                   "Folder for identify.json, identify.csv and the plot "
                   "(default: RUN_DIR)")
      ->check(NonEmptyPath());
  c->app->add_flag("-q,--quiet", c->quiet, "Print no table");
  c->app->add_flag("--no-plots", c->no_plots, "Do not draw plots/identify.png");
  return c;
}

std::optional<int> RunIdentifyCommand(const IdentifyCommand& c) {
  if (!c.app->parsed()) return std::nullopt;
  std::error_code ec;
  const fs::path given(c.run_dir);
  const fs::path log = fs::is_directory(given, ec) ? given / "log.csv" : given;
  if (std::string why = RegularFileProblem(log, kMaxLogFileBytes, "a log"); !why.empty()) {
    fmt::print(stderr, "twistbench identify: {}: {}{}\n", log.string(), why,
               why == "no such file" ? " (not a finished run?)" : "");
    return kExitBadInput;
  }
  std::string why;
  const auto samples = identify::ReadSamples(log, why);
  if (!samples) {
    fmt::print(stderr, "twistbench identify: {}\n", why);
    return kExitBadInput;
  }
  identify::Options options;
  options.holdout = c.holdout;
  const auto fit = identify::Identify(*samples, options, why);
  if (!fit) {
    fmt::print(stderr, "twistbench identify: {}: {}\n", log.string(), why);
    return kExitBadInput;
  }
  const fs::path out = c.out_dir.empty() ? log.parent_path() : fs::path(c.out_dir);
  if (std::string e = CreateFolderAbove(out / "identify.json"); !e.empty()) {
    fmt::print(stderr, "twistbench identify: {}\n", e);
    return kExitRunFailed;
  }
  for (const auto& [name, text] :
       {std::pair{"identify.csv", identify::PredictionCsv(*samples, *fit)},
        std::pair{"identify.json", identify::FitJson(*fit, log.string())}}) {
    if (std::string e = WriteFileAtomically(out / name, text); !e.empty()) {
      fmt::print(stderr, "twistbench identify: {}\n", e);
      return kExitRunFailed;
    }
  }
  if (!c.quiet) {
    fmt::print("{}: {} rows fitted, {} held out, period {:g} s\n", log.string(), fit->fit_rows,
               fit->holdout_rows, fit->period_s);
    for (std::size_t i = 0; i < 6; ++i) {
      fmt::print("  th{} = {}\n", i + 1,
                 WithError(fit->theta[i], fit->std_error[i], fit->identified[i]));
    }
    fmt::print("  v: time constant {:.3f} s, gain {:.3f}; NRMSE {:.3f} fitted, {:.3f} held out\n",
               fit->tau_v_s, fit->gain_v, fit->nrmse_v_fit, fit->nrmse_v_holdout);
    fmt::print("  w: time constant {:.3f} s, gain {:.3f}; NRMSE {:.3f} fitted, {:.3f} held out\n",
               fit->tau_w_s, fit->gain_w, fit->nrmse_w_fit, fit->nrmse_w_holdout);
    fmt::print("  {}\n", (out / "identify.json").string());
  }
  if (!c.no_plots) {
    const std::string script = plots::PlotScript("plot_identify.py", why).string();
    plots::PlotResult p;
    if (why.empty()) {
      p = plots::PlotRun(script, out);
      why = p.why;
    }
    if (!p.ok) {
      fmt::print(stderr, "no plots: {}\n", why);
    } else if (!c.quiet) {
      fmt::print("  {}\n", (p.dir / "identify.png").string());
    }
  }
  return kExitOk;
}

}  // namespace twistbench::cli
