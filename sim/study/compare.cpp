#include "sim/study/compare.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <thread>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "sim/config/yaml_reader.hpp"
#include "sim/io/atomic_file.hpp"
#include "sim/loader/yaml_tree.hpp"
#include "sim/run/runner.hpp"
#include "sim/study/batch.hpp"
#include "sim/study/journal.hpp"
#include "sim/study/paired_stats.hpp"
#include "sim/study/pool.hpp"
#include "sim/study/study.hpp"

namespace twistbench {

namespace {

using yaml_read::ErrorList;
using yaml_read::MapReader;
using yaml_read::TreeNode;

constexpr const char* kStatistics[] = {"mean", "median", "iqm", "p95", "max"};

// a check's atoms: controller.metric (whether the controller and the metric exist is the
// suite's to say, with the names it knows); with `statistics`, also STATISTIC(controller.metric)
ExpressionLanguage CheckLanguage(bool statistics) {
  return {.term = "a number or controller.metric",
          .check = [statistics](const Atom& a) -> std::optional<AtomProblem> {
            const std::size_t dot = a.name.find('.');
            const bool named = dot != std::string::npos && dot > 0 && dot + 1 < a.name.size();
            if (!a.function.empty()) {
              if (!statistics) return AtomProblem{"expected a number or controller.metric"};
              if (std::find_if(std::begin(kStatistics), std::end(kStatistics), [&](const char* f) {
                    return a.function == f;
                  }) == std::end(kStatistics)) {
                return AtomProblem{fmt::format("unknown statistic {}: expected one of {}",
                                               a.function, fmt::join(kStatistics, ", "))};
              }
              if (!named)
                return AtomProblem{fmt::format("expected {}(controller.metric)", a.function), true};
              return std::nullopt;
            }
            if (!named) return AtomProblem{"expected a number or controller.metric"};
            return std::nullopt;
          }};
}

// every (controller, metric) a comparison reads, left side first, as written
std::vector<std::pair<std::string, std::string>> Named(const Comparison& c) {
  std::vector<std::pair<std::string, std::string>> named;
  for (const Expression* e : {&c.lhs, &c.rhs}) {
    for (const Atom& a : e->atoms()) named.push_back(ControllerMetricOf(a));
  }
  return named;
}

// an expression's value over one scenario's (or draw's) metrics: NaN when a value is missing or
// not finite
double Value(const Expression& e, const ControllerMetrics& metrics) {
  return e.Evaluate([&](const Atom& a) -> double {
    const auto [controller, metric] = ControllerMetricOf(a);
    const auto c = metrics.find(controller);
    if (c == metrics.end()) return NAN;
    const auto m = c->second.find(metric);
    return m == c->second.end() || !std::isfinite(m->second) ? NAN : m->second;
  });
}

// a file a suite names: absolute, or relative to the suite's folder
std::filesystem::path NextTo(const std::filesystem::path& suite_file, const std::string& name) {
  const std::filesystem::path written(name);
  return (written.is_absolute() ? written : suite_file.parent_path() / written).lexically_normal();
}

// where `word` starts inside the string a node holds (a quoted string starts one later)
yaml_read::Source Inside(const TreeNode& n, std::size_t offset) {
  yaml_read::Source at = n.source;
  at.column += static_cast<int>(offset) + (n.plain ? 0 : 1);
  return at;
}

// study: the study whose draws the distribution_checks are judged over; each check's
// controllers must be the study's, its metrics the table's
void ReadDistributionChecks(ErrorList& errors, const MapReader& top,
                            const std::filesystem::path& file, CompareSuite& suite,
                            const std::vector<std::string>& metric_names) {
  const TreeNode* study_node = top.Get("study");
  const TreeNode* checks_node = top.Get("distribution_checks");
  if ((study_node == nullptr) != (checks_node == nullptr)) {
    const TreeNode* given = study_node != nullptr ? study_node : checks_node;
    errors.Add(given->source, study_node != nullptr ? "study" : "distribution_checks",
               study_node != nullptr ? "a study without distribution_checks judges nothing"
                                     : "distribution_checks need a study: the draws they are "
                                       "judged over");
    return;
  }
  if (study_node == nullptr) return;
  std::optional<StudySpec> study;
  if (auto name = yaml_read::AsString(errors, *study_node, "study")) {
    const std::filesystem::path p = NextTo(file, *name);
    StudyLoadResult loaded = LoadStudy(p);
    if (!loaded.study) {
      errors.Add(study_node->source, "study",
                 fmt::format("the study does not load: {} (got {})", loaded.errors.front().Format(),
                             study_node->text));
      return;
    }
    if (loaded.study->controllers.empty()) {
      errors.Add(
          study_node->source, "study",
          fmt::format("the study names no controllers to compare (got {})", study_node->text));
      return;
    }
    study = std::move(loaded.study);
    suite.study = std::filesystem::absolute(p).lexically_normal();
  }
  yaml_read::ForEachItem(
      errors, *checks_node, "distribution_checks", [&](const TreeNode& n, const std::string& path) {
        auto s = yaml_read::AsString(errors, n, path);
        if (!s) return;
        std::string why;
        std::size_t offset = 0;
        auto check = ParseDistributionCheck(*s, why, offset);
        if (!check) {
          errors.Add(Inside(n, offset), path, fmt::format("{} (got {})", why, *s));
          return;
        }
        std::vector<std::pair<std::string, std::string>> named = Named(check->paired);
        if (!check->function.empty()) named.emplace_back(check->controller, check->metric);
        bool ok = true;
        for (const auto& [controller, metric] : named) {
          const yaml_read::Source at = Inside(n, s->find(controller + "." + metric));
          if (study && std::find(study->controllers.begin(), study->controllers.end(),
                                 controller) == study->controllers.end()) {
            errors.Add(at, path,
                       fmt::format("controller {} is not one of the study's controllers, "
                                   "{} (got {})",
                                   controller, fmt::join(study->controllers, ", "), *s));
            ok = false;
          }
          if (FindMetric(metric) == nullptr) {
            errors.Add(at, path,
                       fmt::format("unknown metric {}; the metrics are {} (got {})", metric,
                                   fmt::join(metric_names, ", "), *s));
            ok = false;
          }
        }
        if (ok) suite.distribution_checks.push_back(std::move(*check));
      });
}

}  // namespace

std::optional<Check> ParseCheck(const std::string& text, std::string& why, std::size_t& offset) {
  return ParseComparison(text, CheckLanguage(false), AllComparators(), why, offset);
}

std::pair<std::string, std::string> ControllerMetricOf(const Atom& atom) {
  const std::size_t dot = atom.name.find('.');
  if (dot == std::string::npos) return {atom.name, ""};
  return {atom.name.substr(0, dot), atom.name.substr(dot + 1)};
}

std::optional<DistributionCheck> ParseDistributionCheck(const std::string& text, std::string& why,
                                                        std::size_t& offset) {
  auto c = ParseComparison(text, CheckLanguage(true), AllComparators(), why, offset);
  if (!c) return std::nullopt;
  DistributionCheck d;
  d.text = text;
  d.op = c->op;
  const auto has_statistic = [](const Expression& e) {
    return std::any_of(e.atoms().begin(), e.atoms().end(),
                       [](const Atom& a) { return !a.function.empty(); });
  };
  if (has_statistic(c->lhs) || has_statistic(c->rhs)) {
    // a statistic of one controller's metric, compared with a number
    if (!c->lhs.IsAtom() || c->lhs.atoms()[0].function.empty()) {
      why = "a statistic stands alone on the left: STATISTIC(controller.metric) OP number";
      offset = text.find_first_not_of(" \t");
      return std::nullopt;
    }
    if (!c->rhs.atoms().empty()) {
      why = "expected a number after the operator";
      offset = text.find(c->rhs.text(), text.find(ComparatorText(c->op)));
      return std::nullopt;
    }
    d.function = c->lhs.atoms()[0].function;
    std::tie(d.controller, d.metric) = ControllerMetricOf(c->lhs.atoms()[0]);
    d.threshold = c->rhs.Evaluate([](const Atom&) { return NAN; });
  } else {
    if (c->lhs.atoms().empty() && c->rhs.atoms().empty()) {
      why = "a distribution check names a controller.metric";
      offset = 0;
      return std::nullopt;
    }
    d.paired = std::move(*c);
  }
  if (d.op == Comparator::kEqual) {
    why = "a distribution check compares with <, <=, > or >= (an interval never equals)";
    offset = text.find("==");
    return std::nullopt;
  }
  return d;
}

bool EvaluateCheck(const Check& check, const ControllerMetrics& metrics, double& lhs, double& rhs) {
  lhs = Value(check.lhs, metrics);
  rhs = Value(check.rhs, metrics);
  return Holds(check.op, lhs, rhs);
}

namespace {

// A suite as it is read: the suite so far and where each of its entries was written.
struct SuiteReading {
  const std::filesystem::path& file;
  ErrorList& errors;
  CompareSuite suite{};
  std::vector<yaml_read::Source> scenario_sources{}, controller_sources{};
  std::vector<yaml_read::PlacedOverride> placed_overrides{};
  std::vector<std::string> metric_names{};
};

// `key`'s list, each item through `item`; an error when it is missing
template <typename Item>
void ForEachListed(const MapReader& top, ErrorList& errors, const char* key, Item item) {
  if (const TreeNode* node = top.Require(key)) yaml_read::ForEachItem(errors, *node, key, item);
}

// scenarios: each one that loads, once
void ReadSuiteScenarios(const MapReader& top, SuiteReading& r) {
  ErrorList& errors = r.errors;
  CompareSuite& suite = r.suite;
  const std::filesystem::path& file = r.file;
  std::vector<yaml_read::Source>& scenario_sources = r.scenario_sources;
  ForEachListed(top, errors, "scenarios", [&](const TreeNode& n, const std::string& path) {
    auto name = yaml_read::AsString(errors, n, path);
    if (!name) return;
    const std::filesystem::path p = NextTo(file, *name);
    LoadResult loaded = LoadScenario(p);
    if (!loaded.scenario) {
      errors.Add(n.source, path,
                 fmt::format("the scenario does not load: {} (got {})",
                             loaded.errors.front().Format(), n.text));
      return;
    }
    const std::filesystem::path absolute = std::filesystem::absolute(p).lexically_normal();
    for (std::size_t i = 0; i < suite.scenarios.size(); ++i) {
      if (suite.scenarios[i] == absolute) {
        errors.Add(
            n.source, path,
            fmt::format("duplicate of scenarios[{}] at {}:{} (got {})", i, scenario_sources[i].line,
                        scenario_sources[i].column, yaml_read::Describe(n)));
        return;
      }
    }
    suite.scenarios.push_back(absolute);
    scenario_sources.push_back(n.source);
  });
}

// controllers: laws of the registry, once each, two or more
void ReadSuiteControllers(const MapReader& top, SuiteReading& r) {
  ErrorList& errors = r.errors;
  CompareSuite& suite = r.suite;
  std::vector<yaml_read::Source>& controller_sources = r.controller_sources;
  ForEachListed(top, errors, "controllers", [&](const TreeNode& n, const std::string& path) {
    auto c = yaml_read::AsControlLaw(errors, n, path);
    if (!c) return;
    for (std::size_t i = 0; i < suite.controllers.size(); ++i) {
      if (suite.controllers[i] == *c) {
        errors.Add(n.source, path,
                   fmt::format("duplicate of controllers[{}] at {}:{} (got {})", i,
                               controller_sources[i].line, controller_sources[i].column,
                               yaml_read::Describe(n)));
        return;
      }
    }
    suite.controllers.push_back(*c);
    controller_sources.push_back(n.source);
  });
  if (const TreeNode* node = top.Get("controllers");
      node && node->kind == TreeNode::Kind::kList && node->children.size() == 1) {
    errors.Add(node->source, "controllers", "expected two or more controllers (got 1 item)");
  }
}

// overrides: --set's strings, each remembered where it was written
void ReadSuiteOverrides(const MapReader& top, SuiteReading& r) {
  ErrorList& errors = r.errors;
  if (const TreeNode* node = top.Get("overrides")) {
    if (node->kind == TreeNode::Kind::kList) {
      for (std::size_t i = 0; i < node->children.size(); ++i) {
        auto o =
            yaml_read::AsString(errors, node->children[i], yaml_read::IndexPath("overrides", i));
        if (!o) continue;
        r.suite.overrides.push_back(*o);
        r.placed_overrides.push_back(yaml_read::PlaceOverrideString(node->children[i]));
      }
    } else {
      errors.Add(node->source, "overrides",
                 fmt::format("expected a list (got {})", yaml_read::Describe(*node)));
    }
  }
}

// the metric a check names, or an error at it (with what a renamed metric is called now)
void CheckNamedMetric(ErrorList& errors, const yaml_read::Source& at, const std::string& path,
                      const std::string& metric, const std::vector<std::string>& metric_names,
                      const std::string& text) {
  if (FindMetric(metric) != nullptr) return;
  // the names this table replaced say what they became
  static const std::pair<const char*, const char*> kRenamed[] = {
      {"chattering_v_mps2", "tv_v_cmd_mps_per_s"},
      {"chattering_w_radps2", "tv_w_cmd_radps_per_s"},
      {"effort_v_mps", "rms_v_cmd_mps"},
      {"effort_w_radps", "rms_w_cmd_radps"},
      {"peak_v_mps", "peak_v_cmd_mps"},
      {"peak_w_radps", "peak_w_cmd_radps"}};
  std::string renamed;
  for (const auto& [old_name, new_name] : kRenamed) {
    if (metric == old_name) renamed = fmt::format(" ({} is now {})", old_name, new_name);
  }
  errors.Add(at, path,
             fmt::format("unknown metric {}{}; the metrics are {} (got {})", metric, renamed,
                         fmt::join(metric_names, ", "), text));
}

// checks of single runs: each a comparison of the suite's controllers' metrics
void ReadSuiteChecks(const MapReader& top, SuiteReading& r) {
  ErrorList& errors = r.errors;
  CompareSuite& suite = r.suite;
  // required, unless the suite judges distributions instead
  if (top.Get("checks") == nullptr && top.Get("distribution_checks") != nullptr) return;
  ForEachListed(top, errors, "checks", [&](const TreeNode& n, const std::string& path) {
    auto s = yaml_read::AsString(errors, n, path);
    if (!s) return;
    std::string why_check;
    std::size_t offset = 0;
    auto check = ParseCheck(*s, why_check, offset);
    // the column of the problem inside the string (a quoted string starts one later)
    yaml_read::Source at = n.source;
    at.column += static_cast<int>(offset) + (n.plain ? 0 : 1);
    if (!check) {
      errors.Add(at, path, fmt::format("{} (got {})", why_check, *s));
      return;
    }
    for (const auto& [controller, metric] : Named(*check)) {
      const std::size_t where = s->find(controller + "." + metric);
      yaml_read::Source m = n.source;
      m.column += static_cast<int>(where) + (n.plain ? 0 : 1);
      if (std::find(suite.controllers.begin(), suite.controllers.end(), controller) ==
          suite.controllers.end()) {
        errors.Add(m, path,
                   fmt::format("controller {} is not in controllers (got {})", controller, *s));
      }
      CheckNamedMetric(errors, m, path, metric, r.metric_names, *s);
    }
    suite.checks.push_back(std::move(*check));
  });
}

// the overrides must give a valid scenario with every controller: each problem once, where
// the suite wrote it (or where the scenario has it, with the controller named)
void CheckEveryScenarioLoads(SuiteReading& r) {
  ErrorList& errors = r.errors;
  const CompareSuite& suite = r.suite;
  const std::filesystem::path& file = r.file;
  if (!errors.empty()) return;
  std::set<std::tuple<std::string, int, int, std::string, std::string>> seen;
  for (const auto& p : suite.scenarios) {
    std::string why;
    const auto text = yaml_read::ReadTextFile(p, why);
    if (!text) {
      errors.Add({file.string(), 1, 1}, "scenarios",
                 fmt::format("cannot read {}: {}", p.string(), why));
      continue;
    }
    for (std::size_t c = 0; c < suite.controllers.size(); ++c) {
      std::vector<yaml_read::PlacedOverride> o = r.placed_overrides;
      o.push_back({"controller.type=" + suite.controllers[c], r.controller_sources[c],
                   r.controller_sources[c]});
      LoadResult loaded = yaml_read::LoadScenarioWithPlacedOverrides(*text, p, o);
      for (ConfigError& e : loaded.errors) {
        // once per place, key and what is wrong, whatever the value
        const std::string what = e.message.substr(0, e.message.rfind(" (got "));
        if (!seen.emplace(e.file, e.line, e.column, e.key_path, what).second) continue;
        if (e.file != file.string()) {
          e.message +=
              fmt::format("; with controller {} of {}", suite.controllers[c], file.string());
        }
        errors.errors().push_back(std::move(e));
      }
    }
  }
}

}  // namespace

CompareLoadResult LoadCompareSuite(const std::filesystem::path& file) {
  ErrorList errors;
  SuiteReading r{.file = file, .errors = errors};
  r.suite.file = std::filesystem::absolute(file).lexically_normal();
  for (const auto& [name, value] : MetricValues(RunMetrics{})) r.metric_names.push_back(name);
  if (const auto tree = yaml_read::LoadYamlFile(file, errors)) {
    const MapReader top(errors, *tree, "",
                        {"name", "scenarios", "controllers", "overrides", "checks", "study",
                         "distribution_checks"});
    if (top.ok()) {
      if (const TreeNode* node = top.Require("name")) {
        if (auto n = yaml_read::AsString(errors, *node, "name")) r.suite.name = *n;
      }
      ReadSuiteScenarios(top, r);
      ReadSuiteControllers(top, r);
      ReadSuiteOverrides(top, r);
      ReadSuiteChecks(top, r);
      ReadDistributionChecks(errors, top, file, r.suite, r.metric_names);
    }
  }
  CheckEveryScenarioLoads(r);
  CompareLoadResult result;
  result.errors = std::move(errors.errors());
  if (result.errors.empty()) result.suite = std::move(r.suite);
  return result;
}

namespace {

// an earlier comparison's draws folder emptied of what a batch writes, or why it cannot be
std::string ClearDrawsFolder(const std::filesystem::path& dir) {
  static const std::set<std::string> kBatchFiles = {
      "journal.csv",  "fingerprint.txt", ".lock",           "results.csv",
      "summary.json", "summary.md",      "journal.csv.tmp", kFolderKindFile};
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec)) return "";
  if (!std::filesystem::is_directory(dir, ec)) {
    return fmt::format("{}: not a folder; a comparison writes its draws there", dir.string());
  }
  // not while another comparison's batch holds it (the lock is released when this returns,
  // before this comparison's batch takes it)
  FolderLock lock;
  if (std::string why; !lock.Take(dir, why)) return why;
  std::vector<std::filesystem::path> ours;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!kBatchFiles.count(name) || !entry.is_regular_file()) {
      return fmt::format(
          "{} holds {}, which a comparison's draws do not write: choose another --out",
          dir.string(), name);
    }
    ours.push_back(entry.path());
  }
  for (const auto& p : ours) {
    if (p.filename() != ".lock") std::filesystem::remove(p, ec);
  }
  return "";
}

Statistic StatisticNamed(const std::string& name) {
  if (name == "median") return Statistic::kMedian;
  if (name == "iqm") return Statistic::kIqm;
  if (name == "p95") return Statistic::kP95;
  if (name == "max") return Statistic::kMax;
  return Statistic::kMean;
}

// every distribution check over the study's draws
CompareDraws JudgeDraws(const CompareSuite& suite, const StudySpec& study,
                        const std::map<int, std::string>& rows) {
  CompareDraws out;
  out.study = study.name;
  out.runs = static_cast<int>(rows.size());
  out.level = study.statistics.level;
  const std::vector<StudyDraw> draws = StudyDraws(study, rows);
  for (const StudyDraw& d : draws) {
    for (const auto& [controller, run] : d.runs) out.not_ok += run.ok ? 0 : 1;
  }
  for (const DistributionCheck& check : suite.distribution_checks) {
    CompareDistributionResult r;
    r.text = check.text;
    r.op = std::string(ComparatorText(check.op));
    BootstrapConfig config = study.statistics;
    config.seed = ComparisonSeed(study.seed, "distribution", check.text, "");
    const bool below = IsBelow(check.op);
    const auto holds = [&](double bound, double threshold) {
      return Holds(check.op, bound, threshold);
    };
    if (check.function.empty()) {
      // per draw both sides; the interval of their mean difference against zero
      std::vector<PairedDraw> paired;
      for (const StudyDraw& d : draws) {
        ControllerMetrics metrics;
        bool all = true, ok = true;
        for (const auto& [controller, metric] : Named(check.paired)) {
          const auto run = d.runs.find(controller);
          if (run == d.runs.end()) {
            all = false;
            continue;
          }
          ok = ok && run->second.ok;
          metrics[controller] = run->second.metrics;
        }
        if (!all) continue;
        ++r.draws;
        paired.push_back({Value(check.paired.lhs, metrics), Value(check.paired.rhs, metrics), ok,
                          ok, d.stratum});
      }
      const PairedComparison p = ComparePaired(paired, config);
      r.used = p.pairs;
      r.strata = p.strata;
      r.interval = p.mean_diff;
      const int enough = MinPairsForVerdict(config.level);
      const double bound = below ? p.mean_diff.hi : p.mean_diff.lo;
      r.pass = p.pairs >= enough && p.pairs == r.draws && holds(bound, 0.0);
      r.why =
          p.pairs < r.draws ? fmt::format(
                                  "{} of {} draws have no value of a side (a run not ok, a time "
                                  "never reached)",
                                  r.draws - p.pairs, r.draws)
          : p.pairs < enough ? fmt::format("{} pairs; a verdict needs {} or more", p.pairs, enough)
                             : fmt::format(
                                   "mean(left - right) = {:.4g}, {:g} % interval [{:.4g}, {:.4g}]: "
                                   "{} {} 0 {}",
                                   p.mean_diff.estimate, 100.0 * config.level, p.mean_diff.lo,
                                   p.mean_diff.hi, below ? "its upper bound" : "its lower bound",
                                   ComparatorText(check.op), r.pass ? "holds" : "does not hold");
    } else {
      // the statistic of one controller's metric over the draws, by stratum
      std::map<int, std::vector<double>> by_stratum;
      for (const StudyDraw& d : draws) {
        const auto run = d.runs.find(check.controller);
        if (run == d.runs.end()) continue;
        ++r.draws;
        const double v = run->second.metrics.at(check.metric);
        if (!run->second.ok || !std::isfinite(v)) continue;
        by_stratum[d.stratum].push_back(v);
        ++r.used;
      }
      std::vector<std::vector<double>> strata;
      for (auto& [id, v] : by_stratum) strata.push_back(std::move(v));
      r.strata = static_cast<int>(PoolThinStrata(strata).size());
      r.interval = BootstrapInterval(strata, StatisticNamed(check.function), config);
      r.threshold = check.threshold;
      const double bound = below ? r.interval.hi : r.interval.lo;
      r.pass = r.used > 0 && r.used == r.draws && holds(bound, check.threshold);
      r.why = r.used < r.draws
                  ? fmt::format("{} of {} runs of {} have no value (not ok or never reached)",
                                r.draws - r.used, r.draws, check.controller)
                  : fmt::format(
                        "{}({}.{}) = {:.4g}, {:g} % interval [{:.4g}, {:.4g}]: {} {} "
                        "{:g} {}",
                        check.function, check.controller, check.metric, r.interval.estimate,
                        100.0 * config.level, r.interval.lo, r.interval.hi,
                        below ? "its upper bound" : "its lower bound", ComparatorText(check.op),
                        check.threshold, r.pass ? "holds" : "does not hold");
    }
    out.checks.push_back(std::move(r));
  }
  return out;
}

}  // namespace

const std::vector<std::string>& CompareFolderEntries() {
  static const std::vector<std::string> kEntries = {"compare.md", "compare.json", "draws",
                                                    "report.html", "plots"};
  return kEntries;
}

CompareResult RunCompare(const CompareSuite& suite, const std::filesystem::path& out_dir, int jobs,
                         const std::atomic<bool>* cancel) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point started = Clock::now();
  CompareResult result;
  // a comparison's folder, or a new one, held while it is written: refused before any run
  FolderLock lock;
  if (std::string why; !lock.MakeAndTake(out_dir, "compare", CompareFolderEntries(), why)) {
    result.outcome = StudyOutcome::kBadInput;
    result.messages.push_back(std::move(why));
    return result;
  }
  // every (scenario, controller) on the workers
  struct Job {
    std::size_t scenario;
    std::string controller;
    RunResult result;
    double wall_time_s = 0.0;
  };
  std::vector<Job> work;
  for (std::size_t s = 0; s < suite.scenarios.size(); ++s) {
    for (const std::string& c : suite.controllers) work.push_back(Job{s, c, {}});
  }
  ReferenceCache references;  // the runs share the paths they plan
  ParallelFor(work.size(), jobs, cancel, [&](std::size_t i) {
    const Clock::time_point t0 = Clock::now();
    std::vector<std::string> o = suite.overrides;
    o.push_back("controller.type=" + work[i].controller);
    // a run that cannot load or throws is recorded as failed, and fails every check using it
    try {
      LoadResult loaded = LoadScenario(suite.scenarios[work[i].scenario], o);
      if (loaded.scenario) {
        work[i].result = RunScenario(*loaded.scenario, references);
      } else {
        work[i].result.status = RunStatus::kFailed;
        work[i].result.reason = loaded.errors.front().Format();
      }
    } catch (const std::exception& e) {
      work[i].result.status = RunStatus::kFailed;
      work[i].result.reason = fmt::format("exception: {}", e.what());
    }
    work[i].wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  });
  if (cancel != nullptr && cancel->load()) {
    result.outcome = StudyOutcome::kCancelled;
    result.messages.push_back("interrupted; nothing was compared");
    return result;
  }

  // per scenario: its runs, the metrics of those that ended ok, each check
  CompareReport& report = result.report;
  report.suite = suite.name;
  report.controllers = suite.controllers;
  for (std::size_t s = 0; s < suite.scenarios.size(); ++s) {
    CompareScenarioResult sr;
    sr.name = suite.scenarios[s].lexically_relative(suite.file.parent_path()).string();
    for (const Job& j : work) {
      if (j.scenario != s) continue;
      sr.runs.push_back(CompareRun{j.controller, j.result.status, j.result.reason, j.wall_time_s});
      // a run that did not finish fails every check that uses it
      if (j.result.status != RunStatus::kOk) continue;
      for (const auto& [name, value] : MetricValues(j.result.metrics)) {
        sr.metrics[j.controller][name] = value;
      }
    }
    for (const Check& check : suite.checks) {
      CompareCheckResult cr;
      cr.text = check.text;
      cr.op = std::string(ComparatorText(check.op));
      cr.pass = EvaluateCheck(check, sr.metrics, cr.lhs, cr.rhs);
      for (const auto& [controller, metric] : Named(check)) {
        if (std::find(cr.metrics.begin(), cr.metrics.end(), metric) == cr.metrics.end()) {
          cr.metrics.push_back(metric);
        }
        const bool ok = sr.metrics.count(controller) != 0;
        if (!ok && std::find(cr.not_ok.begin(), cr.not_ok.end(), controller) == cr.not_ok.end()) {
          cr.not_ok.push_back(controller);
        }
      }
      sr.checks.push_back(std::move(cr));
    }
    report.scenarios.push_back(std::move(sr));
  }
  // the draws of the distribution checks: the study as a batch into out_dir/draws
  if (!suite.study.empty()) {
    StudyLoadResult loaded = LoadStudy(suite.study);
    if (!loaded.study) {
      result.outcome = StudyOutcome::kBadInput;
      for (const ConfigError& e : loaded.errors) result.messages.push_back(e.Format());
      return result;
    }
    BatchOptions options;
    options.jobs = jobs;
    options.out_dir = out_dir / "draws";
    options.cancel = cancel;
    // a fresh batch: an earlier comparison's draws are run again (its files, the ones a batch
    // writes, are removed first); a folder holding anything else is not taken over
    if (std::string why = ClearDrawsFolder(options.out_dir); !why.empty()) {
      result.outcome = StudyOutcome::kBadInput;
      result.messages.push_back(std::move(why));
      return result;
    }
    const StudyResult batch = RunBatch(*loaded.study, options);
    if (batch.outcome == StudyOutcome::kCancelled) {
      result.outcome = StudyOutcome::kCancelled;
      result.messages.push_back("interrupted; nothing was compared");
      return result;
    }
    if (batch.outcome == StudyOutcome::kBadInput || batch.outcome == StudyOutcome::kWriteError) {
      result.outcome = batch.outcome;
      result.messages = batch.messages;
      return result;
    }
    std::map<int, std::string> rows;
    std::string why;
    const auto text = yaml_read::ReadTextFile(options.out_dir / "results.csv", why);
    if (!text || !ReadRows(*loaded.study, EnumerateRuns(*loaded.study), *text, 0, 1, rows, why)) {
      result.outcome = StudyOutcome::kWriteError;
      result.messages.push_back(
          fmt::format("{}: {}", (options.out_dir / "results.csv").string(), why));
      return result;
    }
    report.draws = JudgeDraws(suite, *loaded.study, rows);
    report.draws.folder = "draws";
  }
  report.wall_time_s = std::chrono::duration<double>(Clock::now() - started).count();

  result.markdown = CompareMarkdown(report);
  result.outcome = ComparePasses(report) ? StudyOutcome::kOk : StudyOutcome::kRunsFailed;
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  for (const auto& [name, text] :
       {std::pair<const char*, std::string>{"compare.md", result.markdown},
        {"compare.json", CompareJson(report)}}) {
    if (std::string err = WriteFileAtomically(out_dir / name, text); !err.empty()) {
      result.outcome = StudyOutcome::kWriteError;
      result.messages.push_back(err);
      break;
    }
  }
  return result;
}

bool ComparePasses(const CompareReport& report) {
  for (const CompareScenarioResult& s : report.scenarios) {
    for (const CompareRun& r : s.runs) {
      if (r.status != RunStatus::kOk) return false;
    }
    for (const CompareCheckResult& c : s.checks) {
      if (!c.pass) return false;
    }
  }
  if (report.draws.not_ok > 0) return false;
  for (const CompareDistributionResult& c : report.draws.checks) {
    if (!c.pass) return false;
  }
  return true;
}

std::string CompareJson(const CompareReport& report) {
  const auto number = [](double x) -> nlohmann::ordered_json {
    return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
  };
  nlohmann::ordered_json j;
  j["suite"] = report.suite;
  j["controllers"] = report.controllers;
  j["passes"] = ComparePasses(report);
  j["wall_time_s"] = report.wall_time_s;
  nlohmann::ordered_json scenarios = nlohmann::ordered_json::array();
  for (const CompareScenarioResult& s : report.scenarios) {
    nlohmann::ordered_json js;
    js["name"] = s.name;
    js["runs"] = nlohmann::ordered_json::array();
    for (const CompareRun& r : s.runs) {
      js["runs"].push_back({{"controller", r.controller},
                            {"status", RunStatusName(r.status)},
                            {"reason", r.reason},
                            {"wall_time_s", r.wall_time_s}});
    }
    // per controller of the suite, in its order: every metric, in the metric table's order
    js["metrics"] = nlohmann::ordered_json::object();
    for (const std::string& c : report.controllers) {
      const auto found = s.metrics.find(c);
      if (found == s.metrics.end()) continue;
      nlohmann::ordered_json values = nlohmann::ordered_json::object();
      for (const MetricInfo& m : MetricTable()) {
        const auto v = found->second.find(m.name);
        if (v != found->second.end()) values[m.name] = number(v->second);
      }
      js["metrics"][c] = values;
    }
    js["checks"] = nlohmann::ordered_json::array();
    for (const CompareCheckResult& c : s.checks) {
      js["checks"].push_back({{"text", c.text},
                              {"op", c.op},
                              {"lhs", number(c.lhs)},
                              {"rhs", number(c.rhs)},
                              {"pass", c.pass},
                              {"metrics", c.metrics},
                              {"not_ok", c.not_ok}});
    }
    scenarios.push_back(js);
  }
  j["scenarios"] = scenarios;
  if (!report.draws.study.empty()) {
    nlohmann::ordered_json d;
    d["study"] = report.draws.study;
    d["folder"] = report.draws.folder;
    d["runs"] = report.draws.runs;
    d["not_ok"] = report.draws.not_ok;
    d["level"] = report.draws.level;
    d["checks"] = nlohmann::ordered_json::array();
    for (const CompareDistributionResult& c : report.draws.checks) {
      d["checks"].push_back({{"text", c.text},
                             {"op", c.op},
                             {"draws", c.draws},
                             {"used", c.used},
                             {"strata", c.strata},
                             {"estimate", number(c.interval.estimate)},
                             {"lo", number(c.interval.lo)},
                             {"hi", number(c.interval.hi)},
                             {"threshold", c.threshold},
                             {"pass", c.pass},
                             {"why", c.why}});
    }
    j["draws"] = d;
  }
  return j.dump(2) + "\n";
}

namespace {

// the side-by-side table's rows: the metric table's kInCompare
const std::vector<std::string>& TableRows() {
  static const std::vector<std::string> rows = MetricsShownIn(kInCompare);
  return rows;
}

const CompareRun* FindRun(const CompareScenarioResult& s, const std::string& controller) {
  for (const CompareRun& r : s.runs) {
    if (r.controller == controller) return &r;
  }
  return nullptr;
}

// "stsmc lost (why); smc failed (why)" for the runs that did not end ok, else ""
std::string NotOkRuns(const CompareScenarioResult& s) {
  std::string text;
  for (const CompareRun& r : s.runs) {
    if (r.status == RunStatus::kOk) continue;
    if (!text.empty()) text += "; ";
    text += fmt::format("{} {} ({})", r.controller, RunStatusName(r.status), r.reason);
  }
  return text;
}

// a controller's values of the metrics a check names, or its run's status when it did not end ok
std::string ControllerValues(const CompareScenarioResult& s, const CompareCheckResult& c,
                             const std::string& controller, const char* format,
                             const char* separator) {
  const auto m = s.metrics.find(controller);
  if (m == s.metrics.end()) {
    const CompareRun* run = FindRun(s, controller);
    return run != nullptr ? RunStatusName(run->status) : "-";
  }
  std::string text;
  for (const std::string& metric : c.metrics) {
    if (!text.empty()) text += separator;
    const auto v = m->second.find(metric);
    text += v == m->second.end() ? std::string("-") : fmt::format(fmt::runtime(format), v->second);
  }
  return text;
}

}  // namespace

std::string CompareMarkdown(const CompareReport& report) {
  std::string md = fmt::format("# compare: {}\n\n", MarkdownCell(report.suite));
  const std::string heads = [&] {
    std::string h;
    for (const std::string& c : report.controllers) h += fmt::format(" {} |", MarkdownCell(c));
    return h;
  }();
  const std::string rules = [&] {
    std::string r;
    for (std::size_t i = 0; i < report.controllers.size(); ++i) r += "---|";
    return r;
  }();
  // per scenario, the side-by-side table of the metrics
  for (const CompareScenarioResult& s : report.scenarios) {
    const std::string not_ok = NotOkRuns(s);
    md += fmt::format("## {}\n\n", MarkdownCell(s.name));
    if (!not_ok.empty()) md += fmt::format("Not ok: {}\n\n", MarkdownCell(not_ok));
    md += fmt::format("| metric |{}\n|---|{}\n", heads, rules);
    for (const std::string& r : TableRows()) {
      md += "| " + r + " |";
      for (const std::string& c : report.controllers) {
        const auto it = s.metrics.find(c);
        const auto v = it == s.metrics.end() ? std::map<std::string, double>::const_iterator()
                                             : it->second.find(r);
        md += it == s.metrics.end() || v == it->second.end() ? " - |"
                                                             : fmt::format(" {:.4g} |", v->second);
      }
      md += "\n";
    }
    md += "\n";
  }
  // the verdict: every run ok, then each check, per scenario
  md += fmt::format(
      "## Verdict\n\n| check | scenario |{} left | right | result |\n|---|---|{}---|---|---|\n",
      heads, rules);
  for (const CompareScenarioResult& s : report.scenarios) {
    const std::string not_ok = NotOkRuns(s);
    md += fmt::format("| every run ok | {} |", MarkdownCell(s.name));
    for (const std::string& c : report.controllers) {
      const CompareRun* run = FindRun(s, c);
      md += fmt::format(" {} |", run != nullptr ? RunStatusName(run->status) : "-");
    }
    md += not_ok.empty() ? std::string(" - | - | pass |\n")
                         : fmt::format(" - | - | **FAIL** ({}) |\n", MarkdownCell(not_ok));
    for (const CompareCheckResult& c : s.checks) {
      md += fmt::format("| `{}` | {} |", c.text, MarkdownCell(s.name));
      for (const std::string& controller : report.controllers) {
        md +=
            fmt::format(" {} |", MarkdownCell(ControllerValues(s, c, controller, "{:.4g}", ", ")));
      }
      md += fmt::format(" {:.4g} | {:.4g} | {} |\n", c.lhs, c.rhs, c.pass ? "pass" : "**FAIL**");
    }
  }
  if (!report.draws.study.empty()) {
    const CompareDraws& d = report.draws;
    md += fmt::format(
        "\n## Distribution checks\n\nOver the draws of study {} ({} runs in `{}/`; {} not ok), "
        "{:g} % bootstrap intervals: a paired check holds when the interval of mean(left - "
        "right) lies on its side of zero, a statistic's when its far bound holds.\n\n"
        "| check | draws | used | strata | estimate [interval] | threshold | result |\n"
        "|---|---|---|---|---|---|---|\n",
        MarkdownCell(d.study), d.runs, MarkdownCell(d.folder), d.not_ok, 100.0 * d.level);
    for (const CompareDistributionResult& c : d.checks) {
      md +=
          fmt::format("| `{}` | {} | {} | {} | {:.4g} [{:.4g}, {:.4g}] | {:g} | {} |\n", c.text,
                      c.draws, c.used, c.strata, c.interval.estimate, c.interval.lo, c.interval.hi,
                      c.threshold, c.pass ? "pass" : "**FAIL** (" + MarkdownCell(c.why) + ")");
    }
    if (d.not_ok > 0)
      md += fmt::format("\n**FAIL**: {} runs of the draws did not end ok.\n", d.not_ok);
  }
  md += fmt::format("\n{}\n", ComparePasses(report) ? "All checks pass." : "Some checks FAIL.");
  return md;
}

std::string CompareJunitXml(const CompareReport& report) {
  const auto attr = [](std::string_view v) { return XmlEscape(v, true); };
  const auto text = [](std::string_view v) { return XmlEscape(v, false); };
  std::string suites;
  std::size_t all_tests = 0, all_failures = 0, all_errors = 0;
  for (const CompareScenarioResult& s : report.scenarios) {
    // the class: the suite and the scenario's path without .yaml and leading ../
    std::string scenario = std::filesystem::path(s.name).replace_extension().generic_string();
    while (scenario.rfind("../", 0) == 0) scenario.erase(0, 3);
    std::replace(scenario.begin(), scenario.end(), '/', '.');
    const std::string classname = report.suite + "." + scenario;
    std::string cases;
    std::size_t failures = 0, errors = 0;
    double time_s = 0.0;
    // a testcase per run: lost or diverged is the controller's failure, failed an error
    for (const CompareRun& r : s.runs) {
      time_s += r.wall_time_s;
      cases += fmt::format("    <testcase name=\"{}\" classname=\"{}\" time=\"{:.3f}\"",
                           attr("run " + r.controller), attr(classname), r.wall_time_s);
      if (r.status == RunStatus::kOk) {
        cases += "/>\n";
        continue;
      }
      const bool error = r.status == RunStatus::kFailed;
      (error ? errors : failures) += 1;
      const std::string what =
          fmt::format("{} {}: {}", r.controller, RunStatusName(r.status), r.reason);
      cases +=
          fmt::format(">\n      <{0} message=\"{1}\" type=\"{2}\">{3}</{0}>\n    </testcase>\n",
                      error ? "error" : "failure", attr(what), RunStatusName(r.status),
                      text(fmt::format("scenario: {}\n{}\n", s.name, what)));
    }
    // a testcase per check: every controller's value of its metrics, and both sides
    for (const CompareCheckResult& c : s.checks) {
      cases += fmt::format("    <testcase name=\"{}\" classname=\"{}\" time=\"0.000\"",
                           attr(c.text), attr(classname));
      if (c.pass) {
        cases += "/>\n";
        continue;
      }
      // the message, one line as CI pages show it, to 6 digits; the body with every digit
      const auto values = [&](const char* format) {
        std::string v;
        for (const std::string& controller : report.controllers) {
          if (!v.empty()) v += ", ";
          v += controller + " " + ControllerValues(s, c, controller, format, " / ");
        }
        return v;
      };
      const std::string metrics = fmt::format("{}", fmt::join(c.metrics, " / "));
      std::string why, why_exact;
      if (c.not_ok.empty()) {
        why = fmt::format("{:.6g} {} {:.6g} does not hold", c.lhs, c.op, c.rhs);
        why_exact = fmt::format("{} {} {} does not hold", c.lhs, c.op, c.rhs);
      } else {
        why = fmt::format("not evaluated: the run{} of {} did not end ok",
                          c.not_ok.size() == 1 ? "" : "s", fmt::join(c.not_ok, " and "));
        why_exact = "not evaluated:";
        for (const std::string& controller : c.not_ok) {
          const CompareRun* run = FindRun(s, controller);
          if (run == nullptr) continue;
          why_exact +=
              fmt::format("\n  {} {} ({})", controller, RunStatusName(run->status), run->reason);
        }
      }
      const std::string message = fmt::format("{}; {}: {}", why, metrics, values("{:.6g}"));
      const std::string body = fmt::format(
          "check: {}\nscenario: {}\n{}: {}\nleft side: {}\nright side (the threshold): {}\n{}\n",
          c.text, s.name, metrics, values("{}"), c.lhs, c.rhs, why_exact);
      const bool error = !c.not_ok.empty();
      (error ? errors : failures) += 1;
      cases += fmt::format(
          ">\n      <{0} message=\"{1}\" type=\"{2}\">{3}</{0}>\n    </testcase>\n",
          error ? "error" : "failure", attr(message), error ? "run not ok" : "check", text(body));
    }
    const std::size_t tests = s.runs.size() + s.checks.size();
    suites += fmt::format(
        "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"{}\" skipped=\"0\" "
        "time=\"{:.3f}\">\n{}  </testsuite>\n",
        attr(report.suite + ": " + s.name), tests, failures, errors, time_s, cases);
    all_tests += tests;
    all_failures += failures;
    all_errors += errors;
  }
  // the distribution checks: a testsuite of their own, a testcase each (and one for the runs)
  if (!report.draws.study.empty()) {
    const CompareDraws& d = report.draws;
    const std::string classname = report.suite + ".draws." + d.study;
    std::string cases;
    std::size_t failures = 0;
    cases += fmt::format("    <testcase name=\"{}\" classname=\"{}\" time=\"0.000\"",
                         attr("every run of the draws ok"), attr(classname));
    if (d.not_ok == 0) {
      cases += "/>\n";
    } else {
      ++failures;
      const std::string what = fmt::format("{} of {} runs did not end ok (see {}/results.csv)",
                                           d.not_ok, d.runs, d.folder);
      cases += fmt::format(
          ">\n      <failure message=\"{}\" type=\"runs\">{}</failure>\n"
          "    </testcase>\n",
          attr(what), text(what + "\n"));
    }
    for (const CompareDistributionResult& c : d.checks) {
      cases += fmt::format("    <testcase name=\"{}\" classname=\"{}\" time=\"0.000\"",
                           attr(c.text), attr(classname));
      if (c.pass) {
        cases += "/>\n";
        continue;
      }
      ++failures;
      const std::string body = fmt::format(
          "check: {}\nstudy: {}\ndraws: {}, used: {}, strata: {}\nestimate: {}\ninterval: [{}, "
          "{}] at {:g} %\nthreshold: {}\n{}\n",
          c.text, d.study, c.draws, c.used, c.strata, c.interval.estimate, c.interval.lo,
          c.interval.hi, 100.0 * d.level, c.threshold, c.why);
      cases += fmt::format(
          ">\n      <failure message=\"{}\" type=\"distribution check\">{}"
          "</failure>\n    </testcase>\n",
          attr(c.why), text(body));
    }
    const std::size_t tests = d.checks.size() + 1;
    suites += fmt::format(
        "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"0\" skipped=\"0\" "
        "time=\"0.000\">\n{}  </testsuite>\n",
        attr(report.suite + ": draws of " + d.study), tests, failures, cases);
    all_tests += tests;
    all_failures += failures;
  }
  return fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"{}\" tests=\"{}\" "
      "failures=\"{}\" errors=\"{}\" time=\"{:.3f}\">\n{}</testsuites>\n",
      attr("twistbench compare " + report.suite), all_tests, all_failures, all_errors,
      report.wall_time_s, suites);
}

std::vector<std::string> WriteCompareReportFiles(const CompareReport& report,
                                                 const CompareReportFiles& files) {
  std::vector<std::string> errors;
  const auto write = [&](const std::filesystem::path& path, const std::string& content) {
    if (path.empty()) return;
    std::string err = CreateFolderAbove(path);
    if (err.empty()) err = WriteFileAtomically(path, content);
    if (!err.empty()) errors.push_back(std::move(err));
  };
  write(files.junit, CompareJunitXml(report));
  write(files.markdown, CompareMarkdown(report));
  return errors;
}

}  // namespace twistbench
