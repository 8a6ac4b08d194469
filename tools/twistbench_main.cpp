// The `twistbench` command line: run, render, report, schema, batch, merge, compare, serve, bench.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli_checks.hpp"
#include "controller/control_law.hpp"
#include "identify_command.hpp"
#include "render/renderer.hpp"
#include "serve_command.hpp"
#include "sim/io/atomic_file.hpp"
#include "sim/io/escape.hpp"
#include "sim/loader/scenario_loader.hpp"
#include "sim/outputs/plots.hpp"
#include "sim/outputs/report.hpp"
#include "sim/outputs/snapshots.hpp"
#include "sim/run/recorder.hpp"
#include "sim/run/runner.hpp"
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

void PrintSummary(const tb::Scenario& sc, const tb::RunResult& r,
                  const std::filesystem::path& dir) {
  const tb::RunMetrics& m = r.metrics;
  fmt::print("{} ({}, {} backend): {} periods of {} s, status {}{}\n", sc.name, sc.controller.type,
             tb::BackendName(sc.robot.backend), m.periods, sc.controller.period_s,
             tb::RunStatusName(r.status), r.reason.empty() ? "" : " (" + r.reason + ")");
  for (const std::string& w : r.warnings) fmt::print("  warning: {}\n", w);
  fmt::print("  {:<30}{:>14}{:>14}\n",
             fmt::format("true errors, t >= {} s", sc.metrics.transient_s), "Lh_e [m]",
             "phi_e [rad]");
  auto line = [](const char* label, double a, double b, int digits) {
    fmt::print("  {:<30}{:>14}{:>14}\n", label, Fixed(a, digits), Fixed(b, digits));
  };
  line("RMS", m.channel[0].rms, m.channel[1].rms, 5);
  line("max |e|", m.channel[0].max_abs, m.channel[1].max_abs, 5);
  line("IAE [unit s]", m.channel[0].iae, m.channel[1].iae, 5);
  line("reaching time of s [s]", m.channel[0].reaching_time_s, m.channel[1].reaching_time_s, 1);
  line("settling time of e [s]", m.channel[0].settling_time_s, m.channel[1].settling_time_s, 1);
  line("last exit of s [s]", m.channel[0].s_last_exit_s, m.channel[1].s_last_exit_s, 1);
  line("sign changes of s [1/s]", m.channel[0].s_sign_changes_per_s,
       m.channel[1].s_sign_changes_per_s, 3);
  const tb::RunMetrics& fb = r.feedback_metrics;
  if (fb.channel[0].rms != m.channel[0].rms || fb.channel[1].rms != m.channel[1].rms) {
    line("RMS as the controller saw it", fb.channel[0].rms, fb.channel[1].rms, 5);
  }
  fmt::print("  chattering: TV of v_cmd {:.4f} m/s per s, TV of w_cmd {:.4f} rad/s per s\n",
             m.tv_v_cmd_mps_per_s, m.tv_w_cmd_radps_per_s);
  fmt::print(
      "  effort: RMS v_cmd {:.3f} m/s, RMS w_cmd {:.3f} rad/s; peak |v| {:.3f} m/s, "
      "peak |w| {:.3f} rad/s; saturated {:.1f} % of periods\n",
      m.rms_v_cmd_mps, m.rms_w_cmd_radps, m.peak_v_cmd_mps, m.peak_w_cmd_radps,
      100.0 * m.saturated_fraction);
  fmt::print("  wrote {}/{{log.csv,metrics.json,scenario.yaml}}\n",
             std::filesystem::proximate(dir).string());
}

// The snapshots, plots and page of a run, made in its staged folder `staged` before that takes
// `dir`'s place: each returns "" or why the set cannot be complete (a file that could not be
// written). What cannot be made on this machine (no GL or mesh, no matplotlib) is said and
// skipped. Paths are printed as they will be, under `dir`.
std::string TakeSnapshots(const tb::Scenario& sc, const tb::RunResult& result,
                          const std::filesystem::path& staged, const std::filesystem::path& dir,
                          bool quiet) {
  if (!sc.snapshots) return {};
  tb::render::Renderer renderer;
  const tb::snapshots::SnapshotsResult shots =
      tb::snapshots::WriteSnapshots(sc, tb::snapshots::TrackFromRun(result), staged, renderer);
  for (const std::string& skipped : shots.skipped) {
    fmt::print(stderr, "twistbench: no snapshot at {}\n", skipped);
  }
  if (!shots.error.empty()) {
    if (shots.write_failed) return fmt::format("snapshots: {}", shots.error);
    fmt::print(stderr, "no snapshots: {}\n", shots.error);
    if (shots.files.empty()) return {};
  }
  if (!quiet) {
    fmt::print("  snapshots: {}/ ({} image{}, camera {}, {}x{})\n",
               std::filesystem::proximate(dir / "snapshots").string(), shots.files.size(),
               shots.files.size() == 1 ? "" : "s", tb::snapshots::CameraName(sc.snapshots->camera),
               sc.snapshots->size_px[0], sc.snapshots->size_px[1]);
  }
  return {};
}

// the run's plots (tools/plot_run.py)
std::string MakePlots(const std::filesystem::path& staged, const std::filesystem::path& dir,
                      bool quiet) {
  std::string why;
  const std::filesystem::path script = tb::plots::PlotScript("plot_run.py", why);
  tb::plots::PlotResult plots;
  plots.unavailable = true;
  if (why.empty()) {
    plots = tb::plots::PlotRun(script, staged);
    why = plots.why;
  }
  if (!plots.ok) {
    if (!plots.unavailable) return fmt::format("plots: {}", why);
    fmt::print(stderr, "no plots: {}\n", why);
    return {};
  }
  if (!quiet) {
    fmt::print("  plots: {}/ ({} files)\n", std::filesystem::proximate(dir / "plots").string(),
               plots.files);
  }
  return {};
}

// the run's page (report.html, after its plots and snapshots)
std::string MakeReport(const std::filesystem::path& staged, const std::filesystem::path& dir,
                       bool quiet) {
  const tb::report::ReportResult r = tb::report::WriteReport(staged);
  // a page that cannot be made of this run is said and skipped; one that cannot be written is
  // the set's failure
  if (!r.error.empty() && r.bad_input) {
    fmt::print(stderr, "no report: {}\n", r.error);
    return {};
  }
  if (!r.error.empty()) return fmt::format("report: {}", r.error);
  if (!quiet)
    fmt::print("  report: {}\n", std::filesystem::proximate(dir / "report.html").string());
  return {};
}

int Run(const std::string& file, const std::string& out, const std::vector<std::string>& sets,
        bool quiet, bool no_plots, bool no_report) {
  tb::LoadResult loaded = tb::LoadScenario(file, sets);
  if (!loaded.errors.empty()) {
    for (const tb::ConfigError& e : loaded.errors) fmt::print(stderr, "{}\n", e.Format());
    fmt::print(stderr, "twistbench: {} error{} in {}; nothing was run\n", loaded.errors.size(),
               loaded.errors.size() == 1 ? "" : "s", file);
    return kExitBadInput;
  }
  const tb::Scenario& sc = *loaded.scenario;
  const std::filesystem::path dir = !out.empty() ? std::filesystem::path(out)
                                    : !sc.output.dir.empty()
                                        ? sc.output.dir
                                        : std::filesystem::path("runs") / sc.name;
  // the folder is replaced as a whole by the run's outputs: refuse one that is not a run's, or
  // one that cannot be written, before running, not after
  if (std::string why = tb::CheckWritableFolder(dir, tb::RunFolderEntries()); !why.empty()) {
    fmt::print(stderr, "twistbench: {}: {}\n", out.empty() ? "output.dir" : "--out", why);
    return kExitBadInput;
  }
  // the loop does not throw; building it may (out of memory): a failed run, not a crash
  tb::RunResult result;
  try {
    result = tb::RunScenario(sc);
  } catch (const std::exception& e) {
    result.status = tb::RunStatus::kFailed;
    result.reason = fmt::format("exception: {}", e.what());
  }
  // every output is made in a staged folder that takes dir's place only once all are there: a
  // run that cannot write one of them (a full disk) leaves the earlier run's folder as it was
  tb::StagedFolder staged;
  std::string err = staged.Open(dir, tb::RunFolderEntries());
  if (err.empty()) err = tb::WriteRunFiles(staged.path(), sc, loaded.effective_yaml, result);
  if (!err.empty()) {
    fmt::print(stderr, "twistbench: {}\n", err);
    return kExitRunFailed;
  }
  if (!quiet) PrintSummary(sc, result, dir);
  if (err.empty()) err = TakeSnapshots(sc, result, staged.path(), dir, quiet);
  if (err.empty() && !no_plots) err = MakePlots(staged.path(), dir, quiet);
  if (err.empty() && !no_report) err = MakeReport(staged.path(), dir, quiet);
  if (err.empty()) err = staged.Commit();
  if (!err.empty()) {
    fmt::print(stderr, "twistbench: {}; nothing was written, {} is as it was\n", err, dir.string());
    return kExitRunFailed;
  }
  return result.status == tb::RunStatus::kOk ? kExitOk : kExitRunFailed;
}

struct RenderArgs {
  std::string run_dir;
  double at_s = 0.0;
  std::string camera;     // empty: the scenario's snapshot camera, else top
  std::vector<int> size;  // empty: the scenario's snapshot size, else 1280 x 720
  std::string out;        // empty: RUN_DIR/snapshots/t..._CAMERA.png
};

// re-renders a finished run at one time from RUN_DIR/scenario.yaml and RUN_DIR/log.csv
int Render(const RenderArgs& args) {
  namespace fs = std::filesystem;
  const fs::path dir(args.run_dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    fmt::print(stderr, "twistbench render: {}: no such run folder\n", args.run_dir);
    return kExitBadInput;
  }
  for (const char* name : {"scenario.yaml", "log.csv"}) {
    if (!fs::is_regular_file(dir / name, ec)) {
      fmt::print(stderr, "twistbench render: {}: no such file (not a finished run?)\n",
                 (dir / name).string());
      return kExitBadInput;
    }
  }
  tb::LoadResult loaded = tb::LoadScenario(dir / "scenario.yaml");
  if (!loaded.errors.empty()) {
    for (const tb::ConfigError& e : loaded.errors) fmt::print(stderr, "{}\n", e.Format());
    fmt::print(stderr, "twistbench render: {} error{} in {}\n", loaded.errors.size(),
               loaded.errors.size() == 1 ? "" : "s", (dir / "scenario.yaml").string());
    return kExitBadInput;
  }
  const tb::Scenario& sc = *loaded.scenario;
  const tb::snapshots::TrackReadResult track = tb::snapshots::ReadTrack(dir / "log.csv");
  if (!track.ok()) {
    fmt::print(stderr, "twistbench render: {}\n", track.error);
    return kExitBadInput;
  }
  const std::optional<std::size_t> row =
      tb::snapshots::NearestRow(track.rows, args.at_s, sc.controller.period_s);
  if (!row) {
    fmt::print(stderr, "twistbench render: --at {} is outside the log ({} .. {} s)\n", args.at_s,
               track.rows.front().t_s, track.rows.back().t_s);
    return kExitBadInput;
  }
  // the view: the scenario's snapshot settings, with the command line's on top
  tb::SnapshotSpec view = sc.snapshots.value_or(tb::SnapshotSpec{});
  if (args.camera == "top") view.camera = tb::SnapshotCamera::kTop;
  if (args.camera == "chase") view.camera = tb::SnapshotCamera::kChase;
  if (args.size.size() == 2) view.size_px = {args.size[0], args.size[1]};
  const fs::path png =
      !args.out.empty()
          ? fs::path(args.out)
          : dir / "snapshots" / tb::snapshots::SnapshotFileName(args.at_s, view.camera);
  tb::render::Renderer renderer;
  const std::string error = tb::snapshots::RenderSnapshot(
      sc, tb::snapshots::DesiredPath(sc), track.rows, args.at_s, view, png, renderer);
  if (!error.empty()) {
    fmt::print(stderr, "twistbench render: {}\n", error);
    return kExitRunFailed;
  }
  fmt::print("wrote {} (t = {} s, camera {}, {}x{})\n", png.string(), track.rows[*row].t_s,
             tb::snapshots::CameraName(view.camera), view.size_px[0], view.size_px[1]);
  return kExitOk;
}

// `twistbench report DIR`: the page of a run, study or comparison folder
int Report(const std::string& dir, const std::string& out) {
  const tb::report::ReportResult r = tb::report::WriteReport(dir, out);
  if (!r.error.empty()) {
    fmt::print(stderr, "twistbench report: {}\n", r.error);
    return r.bad_input ? kExitBadInput : kExitRunFailed;
  }
  fmt::print("wrote {} ({} page, {} image{})\n", r.file.string(),
             tb::report::FolderKindName(r.kind), r.images, r.images == 1 ? "" : "s");
  return kExitOk;
}

// the output vocabulary from its tables: JSON for programs (plot scripts, notebooks), or the
// Markdown tables that docs/metrics.md holds (a test checks the doc against them)
int Schema(const std::string& markdown) {
  const auto cell = [](std::string_view text) { return tb::MarkdownCell(text); };
  if (markdown == "metrics") {
    fmt::print("| metric | unit | definition | window |\n|---|---|---|---|\n");
    for (const tb::MetricInfo& m : tb::MetricTable()) {
      fmt::print("| `{}` | {} | {} | {} |\n", m.name, m.unit, cell(m.doc), m.window);
    }
    return kExitOk;
  }
  if (markdown == "scenario") {
    fmt::print("{}", tb::ScenarioKeysMarkdown());
    return kExitOk;
  }
  if (markdown == "model") {
    fmt::print("{}", tb::ModelKeysMarkdown());
    return kExitOk;
  }
  if (markdown == "disturbances") {
    fmt::print("{}", tb::DisturbanceKeysMarkdown());
    return kExitOk;
  }
  if (markdown == "laws") {
    fmt::print("| `controller.type` | u1 |\n|---|---|\n");
    for (const tb::ControlLawInfo& law : tb::ControlLaws()) {
      fmt::print("| `{}` | {} |\n", law.name, cell(law.doc));
    }
    return kExitOk;
  }
  if (markdown == "log") {
    fmt::print("| column | unit | meaning |\n|---|---|---|\n");
    for (const tb::LogColumn& c : tb::LogColumns()) {
      fmt::print("| `{}` | {} | {} |\n", c.name, c.unit, cell(c.doc));
    }
    return kExitOk;
  }
  nlohmann::ordered_json j;
  j["metrics"] = nlohmann::ordered_json::array();
  for (const tb::MetricInfo& m : tb::MetricTable()) {
    j["metrics"].push_back({{"name", m.name},
                            {"unit", m.unit},
                            {"window", m.window},
                            {"doc", m.doc},
                            {"feedback_view", m.of_errors}});
  }
  j["log_columns"] = nlohmann::ordered_json::array();
  for (const tb::LogColumn& c : tb::LogColumns()) {
    j["log_columns"].push_back({{"name", c.name}, {"unit", c.unit}, {"doc", c.doc}});
  }
  j["backends"] = nlohmann::ordered_json::array();
  for (const tb::BackendTraits& b : tb::kBackendTraits) {
    j["backends"].push_back({{"name", b.name},
                             {"simulated", tb::IsSimulated(b.type)},
                             {"engine", tb::IsPhysicsEngine(b.type)},
                             {"doc", b.doc}});
  }
  j["control_laws"] = nlohmann::ordered_json::array();
  for (const tb::ControlLawInfo& law : tb::ControlLaws()) {
    j["control_laws"].push_back({{"name", law.name}, {"doc", law.doc}});
  }
  fmt::print("{}\n", j.dump(2));
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "twistbench: trajectory-tracking control testbed for the Pioneer 3-DX "
      "(super-twisting vs conventional sliding-mode control)"};
  app.set_version_flag("--version", std::string("twistbench ") + TWISTBENCH_VERSION);
  app.require_subcommand(1);

  CLI::App* run = app.add_subcommand("run", "Run one scenario and write log.csv, metrics.json");
  std::string scenario_file, out_dir;
  std::vector<std::string> sets;
  bool quiet = false;
  bool no_plots = false;
  bool no_report = false;
  run->add_option("SCENARIO", scenario_file, "Scenario YAML file")->required();
  run->add_option("--out", out_dir,
                  "Output folder (default: the scenario's output.dir, else runs/NAME)")
      ->check(tb::cli::NonEmptyPath());
  run->add_option("--set", sets, "Override a scalar: key.path=value (repeatable)")
      ->allow_extra_args(false);
  run->add_flag("-q,--quiet", quiet, "Print no summary");
  run->add_flag("--no-plots", no_plots, "Do not run tools/plot_run.py on the run's folder");
  run->add_flag("--no-report", no_report, "Do not write the run's page (report.html)");

  CLI::App* report = app.add_subcommand(
      "report",
      "Write one static HTML page (report.html) of a run, study, comparison or tune folder");
  std::string report_dir, report_out;
  report->add_option("DIR", report_dir, "A folder written by run, batch, merge, compare or tune")
      ->required();
  report->add_option("--out", report_out, "HTML file (default DIR/report.html)")
      ->check(tb::cli::NonEmptyPath());

  CLI::App* render = app.add_subcommand(
      "render", "Re-render a finished run at one time from RUN_DIR/scenario.yaml and log.csv");
  RenderArgs render_args;
  render->add_option("RUN_DIR", render_args.run_dir, "A run's output folder")->required();
  render->add_option("--at", render_args.at_s, "Time of the snapshot, s (the nearest period)")
      ->required();
  render
      ->add_option("--camera", render_args.camera,
                   "top or chase (default: the scenario's snapshots.camera, else top)")
      ->check(CLI::IsMember({"top", "chase"}));
  render
      ->add_option("--size", render_args.size,
                   "Image width and height in pixels (default: the scenario's, else 1280 720)")
      ->expected(2)
      ->check(CLI::Range(16, 8192));
  render
      ->add_option("--out", render_args.out,
                   "PNG file (default RUN_DIR/snapshots/tTTT.Ts_CAMERA.png)")
      ->check(tb::cli::NonEmptyPath());

  CLI::App* schema = app.add_subcommand("schema",
                                        "Print the metrics, log.csv columns, control laws and "
                                        "backends (JSON), or their Markdown tables");
  std::string schema_markdown;
  schema
      ->add_option("--markdown", schema_markdown,
                   "metrics, log (docs/metrics.md), scenario, laws, model (docs/scenario.md) or "
                   "disturbances (docs/disturbances.md): a generated table")
      ->check(CLI::IsMember({"metrics", "log", "scenario", "laws", "model", "disturbances"}));

  const auto study_commands = tb::cli::AddStudyCommands(app);
  const auto serve_command = tb::cli::AddServeCommand(app);
  const auto identify_command = tb::cli::AddIdentifyCommand(app);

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
  const auto dispatch = [&]() -> int {
    if (run->parsed()) return Run(scenario_file, out_dir, sets, quiet, no_plots, no_report);
    if (report->parsed()) return Report(report_dir, report_out);
    if (render->parsed()) return Render(render_args);
    if (schema->parsed()) return Schema(schema_markdown);
    if (auto code = tb::cli::RunStudyCommands(*study_commands)) return *code;
    if (auto code = tb::cli::RunServeCommand(*serve_command)) return *code;
    if (auto code = tb::cli::RunIdentifyCommand(*identify_command)) return *code;
#ifdef TWISTBENCH_HAVE_BENCHMARK
    if (bench->parsed()) return RunBenchmarks(bench->remaining());
#endif
    return kExitBadInput;
  };
  // no exception escapes: one line and exit 1 (an unreadable journal, a full disk, ...)
  try {
    return dispatch();
  } catch (const std::exception& e) {
    fmt::print(stderr, "twistbench: {}\n", e.what());
    return kExitRunFailed;
  }
}
