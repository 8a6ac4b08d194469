#include "study_commands.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_checks.hpp"
#include "sim/io/atomic_file.hpp"
#include "sim/outputs/plots.hpp"
#include "sim/outputs/report.hpp"
#include "sim/study/batch.hpp"
#include "sim/study/compare.hpp"
#include "sim/study/tune.hpp"
#include "stop_signal.hpp"

namespace twistbench::cli {

namespace {
constexpr int kBadInput = 2;

// a finished study's or tune's plots (tools/plot_study.py, plot_tune.py); a missing matplotlib
// is not a failure
void PlotFolder(const std::filesystem::path& dir, const char* script_name = "plot_study.py") {
  std::string why;
  const std::filesystem::path script = plots::PlotScript(script_name, why);
  plots::PlotResult r;
  r.why = why;
  if (why.empty()) r = plots::PlotRun(script, dir);
  if (r.ok) {
    fmt::print(stderr, "twistbench: plots in {}\n", r.dir.string());
  } else {
    fmt::print(stderr, "twistbench: no plots: {}\n", r.why);
  }
}

// a finished study's or comparison's page (report.html); a failure is said, not an exit code
void WriteStudyReport(const std::filesystem::path& dir, const char* command) {
  const report::ReportResult r = report::WriteReport(dir);
  if (r.error.empty()) {
    fmt::print(stderr, "twistbench {}: report in {}\n", command, r.file.string());
  } else {
    fmt::print(stderr, "twistbench {}: no report: {}\n", command, r.error);
  }
}

// the exit code of a study command's outcome
int ExitCode(StudyOutcome outcome) {
  switch (outcome) {
    case StudyOutcome::kOk:
      return 0;
    case StudyOutcome::kRunsFailed:
    case StudyOutcome::kWriteError:
      return 1;
    case StudyOutcome::kBadInput:
      return kBadInput;
    case StudyOutcome::kCancelled:
      return 130;
  }
  return 1;
}

void PrintMessages(const std::vector<std::string>& messages, const char* command) {
  for (const std::string& m : messages) fmt::print(stderr, "twistbench {}: {}\n", command, m);
}

// the batch's progress on stderr: a bar on a terminal, a line per tenth otherwise
void PrintProgress(const BatchProgress& p) {
  static const bool tty = ::isatty(STDERR_FILENO) != 0;
  if (tty) {
    const int width = 30;
    const int fill =
        p.total ? static_cast<int>(width * p.finished / static_cast<double>(p.total)) : width;
    fmt::print(stderr, "\r[{:<{}}] {}/{} runs, {} failed, ETA {:.0f} s   {}",
               std::string(fill, '#'), width, p.finished, p.total, p.failed, p.eta_s,
               p.last ? "\n" : "");
  } else if (p.last || p.total < 20 ||
             p.finished % static_cast<int>(std::max<std::size_t>(1, p.total / 10)) == 0) {
    fmt::print(stderr, "twistbench batch: {}/{} runs, {} failed, ETA {:.0f} s\n", p.finished,
               p.total, p.failed, p.eta_s);
  }
}

// what makes --junit or --markdown unusable, naming the option, or "": two options naming one
// file, or compare.md, would leave one of them overwritten by the other
std::string ReportFileProblem(const CompareReportFiles& files, const std::filesystem::path& out) {
  const std::pair<const char*, std::filesystem::path> options[] = {{"--junit", files.junit},
                                                                   {"--markdown", files.markdown}};
  std::error_code ec;
  const auto same = [&](const std::filesystem::path& a, const std::filesystem::path& b) {
    return std::filesystem::weakly_canonical(std::filesystem::absolute(a, ec), ec) ==
           std::filesystem::weakly_canonical(std::filesystem::absolute(b, ec), ec);
  };
  for (const auto& [option, path] : options) {
    if (path.empty()) continue;
    if (std::string why = CheckWritableFile(path); !why.empty()) {
      return fmt::format("{}: {}", option, why);
    }
    if (same(path, out / "compare.md")) {
      return fmt::format("{}: {} is the compare.md of --out; choose another file", option,
                         path.string());
    }
  }
  if (!files.junit.empty() && !files.markdown.empty() && same(files.junit, files.markdown)) {
    return fmt::format("--junit and --markdown name one file ({}); choose two",
                       files.junit.string());
  }
  return {};
}

void PrintErrors(const std::vector<ConfigError>& errors, const std::string& file) {
  for (const ConfigError& e : errors) fmt::print(stderr, "{}\n", e.Format());
  fmt::print(stderr, "twistbench: {} error{} in {}; nothing was run\n", errors.size(),
             errors.size() == 1 ? "" : "s", file);
}
}  // namespace

struct StudyCommands {
  CLI::App* batch = nullptr;
  CLI::App* merge = nullptr;
  CLI::App* compare = nullptr;
  std::string study_file, out_dir, shard;
  int jobs = 0;
  bool resume = false, quiet = false;
  std::vector<std::string> shard_dirs;
  std::string suite_file, compare_out, junit, markdown;
  CLI::App* tune = nullptr;
  std::string tune_file, tune_out;
};

std::shared_ptr<StudyCommands> AddStudyCommands(CLI::App& app) {
  auto c = std::make_shared<StudyCommands>();
  c->batch =
      app.add_subcommand("batch", "Run a study (sweeps, Monte-Carlo, controllers) on every core");
  c->batch->add_option("STUDY", c->study_file, "Study YAML file")->required();
  c->batch->add_option("-j,--jobs", c->jobs, "Workers (default: every core)")->check(Workers());
  c->batch->add_option("--out", c->out_dir, "Output folder (default: runs/studies/NAME)")
      ->check(NonEmptyPath());
  c->batch->add_option("--shard", c->shard, "Run slice i/N of the study (run id % N == i)");
  c->batch->add_flag("--resume", c->resume, "Continue an interrupted run from its journal");
  c->batch->add_flag("-q,--quiet", c->quiet, "No progress output");

  c->merge = app.add_subcommand("merge", "Combine shard folders into what an unsharded run writes");
  c->merge->add_option("STUDY", c->study_file, "Study YAML file")->required();
  c->merge->add_option("SHARD_DIRS", c->shard_dirs, "Shard output folders")->required();
  c->merge->add_option("--out", c->out_dir, "Output folder")->required()->check(NonEmptyPath());

  c->compare = app.add_subcommand(
      "compare", "Run a suite with two or more controllers; exit 1 when a check fails");
  c->compare->add_option("SUITE", c->suite_file, "Suite YAML file")->required();
  c->compare->add_option("-j,--jobs", c->jobs, "Workers (default: every core)")->check(Workers());
  c->compare->add_option("--out", c->compare_out, "Output folder (default: runs/compare/NAME)")
      ->check(NonEmptyPath());
  c->compare
      ->add_option("--junit", c->junit,
                   "Also write JUnit XML (a testsuite per scenario, a testcase per run and "
                   "per check) to FILE")
      ->type_name("FILE")
      ->check(NonEmptyPath());
  c->compare
      ->add_option("--markdown", c->markdown,
                   "Also write the side-by-side table and verdict (compare.md) to FILE, "
                   "for a pull request or a job summary")
      ->type_name("FILE")
      ->check(NonEmptyPath());
  c->tune = app.add_subcommand(
      "tune", "Tune key paths to minimise an objective over a study's runs (NLopt)");
  c->tune->add_option("TUNE", c->tune_file, "Tune YAML file")->required();
  c->tune
      ->add_option("-j,--jobs", c->jobs, "Workers for each candidate's runs (default: every core)")
      ->check(Workers());
  c->tune->add_option("--out", c->tune_out, "Output folder (default: runs/tune/NAME)")
      ->check(NonEmptyPath());
  c->tune->add_flag("--resume", c->resume, "Continue an interrupted tune from its history.csv");
  c->tune->add_flag("-q,--quiet", c->quiet, "No progress output");
  return c;
}

namespace {

std::string Objective(const std::optional<TuneEvaluation>& e) {
  if (!e) return "-";
  if (!e->feasible) {
    return fmt::format("{:.6g}, infeasible ({} of {} runs not ok, constraints violated by {:.4g})",
                       e->objective, e->not_ok, e->runs, e->violation);
  }
  return fmt::format("{:.6g}", e->objective);
}

int Tune(const StudyCommands& c) {
  TuneLoadResult loaded = LoadTune(c.tune_file);
  if (!loaded.tune) {
    PrintErrors(loaded.errors, c.tune_file);
    return kBadInput;
  }
  const TuneSpec& tune = *loaded.tune;
  TuneOptions options;
  options.jobs = c.jobs;
  options.resume = c.resume;
  options.out_dir = c.tune_out.empty() ? std::filesystem::path("runs") / "tune" / tune.name
                                       : std::filesystem::path(c.tune_out);
  if (!c.quiet) {
    options.progress = [](const TuneProgress& p) {
      fmt::print(
          stderr, "twistbench tune: {}/{} {}{}: objective {}; best {}\n", p.evaluations, p.budget,
          p.last->phase, p.replayed ? " (from history.csv)" : "",
          p.last->feasible ? fmt::format("{:.6g}", p.last->objective) : "infeasible",
          p.best ? fmt::format("{:.6g} at {}", p.best->objective, p.best->index) : "none yet");
    };
  }
  TuneResult result;
  {
    const StopOnSignal signals;
    options.cancel = signals.stop();
    result = RunTune(tune, options);
  }
  PrintMessages(result.messages, "tune");
  if (result.outcome != StudyOutcome::kOk) return ExitCode(result.outcome);
  fmt::print("{}: best of {} evaluations is evaluation {}\n", tune.name, result.history.size(),
             result.best->index);
  for (const std::string& o : TuneOverrides(tune, result.best->x)) fmt::print("  --set {}\n", o);
  fmt::print("  objective on {}: {} (untuned {})\n", tune.study.file.filename().string(),
             Objective(result.best), Objective(result.baseline));
  if (tune.holdout) {
    fmt::print("  objective on the holdout {}: {} (untuned {})\n",
               tune.holdout->file.filename().string(), Objective(result.holdout),
               Objective(result.baseline_holdout));
  }
  fmt::print("  wrote {}\n", (options.out_dir / "best.yaml").string());
  PlotFolder(options.out_dir, "plot_tune.py");
  WriteStudyReport(options.out_dir, "tune");
  return 0;
}

}  // namespace

std::optional<int> RunStudyCommands(const StudyCommands& c) {
  if (c.tune->parsed()) return Tune(c);
  if (c.batch->parsed() || c.merge->parsed()) {
    StudyLoadResult loaded = LoadStudy(c.study_file);
    if (!loaded.study) {
      PrintErrors(loaded.errors, c.study_file);
      return kBadInput;
    }
    const StudySpec& study = *loaded.study;
    if (c.merge->parsed()) {
      std::vector<std::filesystem::path> dirs(c.shard_dirs.begin(), c.shard_dirs.end());
      const StudyResult merged = MergeShards(study, c.out_dir, dirs);
      PrintMessages(merged.messages, "merge");
      if (merged.outcome == StudyOutcome::kOk) {
        PlotFolder(c.out_dir);
        WriteStudyReport(c.out_dir, "merge");
      }
      return ExitCode(merged.outcome);
    }
    BatchOptions options;
    options.jobs = c.jobs;
    options.resume = c.resume;
    if (!c.quiet) options.progress = PrintProgress;
    options.out_dir = c.out_dir.empty() ? std::filesystem::path("runs") / "studies" / study.name
                                        : std::filesystem::path(c.out_dir);
    if (!c.shard.empty()) {
      // exactly i/N: digits, a slash, digits, nothing after; N at most 1,000,000
      int i = -1, n = -1, used = 0;
      char slash = 0;
      const bool parsed = std::sscanf(c.shard.c_str(), "%7d%c%7d%n", &i, &slash, &n, &used) == 3 &&
                          used == static_cast<int>(c.shard.size()) &&
                          c.shard.find_first_not_of("0123456789/") == std::string::npos;
      if (!parsed || slash != '/' || n < 1 || n > 1000000 || i < 0 || i >= n) {
        fmt::print(stderr, "twistbench batch: --shard expects i/N with 0 <= i < N (got {})\n",
                   c.shard);
        return kBadInput;
      }
      options.shard_index = i;
      options.shard_count = n;
    }
    StudyResult result;
    {
      const StopOnSignal signals;
      options.cancel = signals.stop();
      result = RunBatch(study, options);
    }
    PrintMessages(result.messages, "batch");
    // a whole study (not a shard) gets its plots; shards are plotted once merged
    const bool finished =
        result.outcome == StudyOutcome::kOk || result.outcome == StudyOutcome::kRunsFailed;
    if (finished && options.shard_count == 1) {
      PlotFolder(options.out_dir);
      WriteStudyReport(options.out_dir, "batch");
    }
    return ExitCode(result.outcome);
  }
  if (c.compare->parsed()) {
    CompareLoadResult loaded = LoadCompareSuite(c.suite_file);
    if (!loaded.suite) {
      PrintErrors(loaded.errors, c.suite_file);
      return kBadInput;
    }
    const std::filesystem::path out =
        c.compare_out.empty() ? std::filesystem::path("runs") / "compare" / loaded.suite->name
                              : std::filesystem::path(c.compare_out);
    // the CI files are written after every run: refuse a path they cannot go to before running
    const CompareReportFiles files{c.junit, c.markdown};
    if (std::string why = ReportFileProblem(files, out); !why.empty()) {
      fmt::print(stderr, "twistbench compare: {}; nothing was run\n", why);
      return kBadInput;
    }
    CompareResult result;
    {
      const StopOnSignal signals;
      result = RunCompare(*loaded.suite, out, c.jobs, signals.stop());
    }
    fmt::print("{}", result.markdown);
    PrintMessages(result.messages, "compare");
    // cancelled, or the folder refused before anything ran: no page, no CI files
    if (result.outcome == StudyOutcome::kCancelled || result.outcome == StudyOutcome::kBadInput) {
      return ExitCode(result.outcome);
    }
    if (result.outcome != StudyOutcome::kWriteError) WriteStudyReport(out, "compare");
    const std::vector<std::string> errors = WriteCompareReportFiles(result.report, files);
    PrintMessages(errors, "compare");
    if (!errors.empty()) return ExitCode(StudyOutcome::kWriteError);
    if (!c.junit.empty()) fmt::print(stderr, "twistbench compare: JUnit XML in {}\n", c.junit);
    if (!c.markdown.empty()) fmt::print(stderr, "twistbench compare: markdown in {}\n", c.markdown);
    return ExitCode(result.outcome);
  }
  return std::nullopt;
}

}  // namespace twistbench::cli
