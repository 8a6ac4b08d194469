#include "sim/study/tune.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <mutex>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlopt.hpp>

#include "sim/config/yaml_reader.hpp"
#include "sim/io/atomic_file.hpp"
#include "sim/io/csv.hpp"
#include "sim/loader/yaml_tree.hpp"
#include "sim/run/runner.hpp"
#include "sim/study/journal.hpp"
#include "sim/study/pool.hpp"

namespace twistbench {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// an infeasible candidate's value: above any objective a tune can mean, and growing with how
// far it is from feasible, so a derivative-free method is led back
constexpr double kPenalty = 1e6;

// a number as history.csv and the overrides write it: the shortest text that reads back as the
// same double, so a replayed evaluation is bit for bit the one journaled
std::string Exact(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, end);
}

double ReadExact(const std::string& text) {
  if (text == "nan") return kNaN;
  if (text == "inf") return std::numeric_limits<double>::infinity();
  if (text == "-inf") return -std::numeric_limits<double>::infinity();
  double x = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (ec != std::errc() || end != text.data() + text.size()) {
    throw std::runtime_error(fmt::format("not a number (got {})", text));
  }
  return x;
}

}  // namespace

// ---- expressions ----

const std::vector<std::string>& AggregateFunctions() {
  static const std::vector<std::string> names = {"mean", "std", "median", "p95", "min", "max"};
  return names;
}

namespace {

// the tune's atoms: FUNCTION(metric), an aggregate over the runs
const ExpressionLanguage& TuneLanguage() {
  static const ExpressionLanguage language{
      .term = "a number, an aggregate such as mean(rms_Lh_e_m), or (",
      .check = [](const Atom& a) -> std::optional<AtomProblem> {
        const auto& functions = AggregateFunctions();
        const bool known =
            std::find(functions.begin(), functions.end(), a.function) != functions.end();
        if (a.function.empty()) {
          if (FindMetric(a.name) != nullptr) {
            return AtomProblem{fmt::format("a metric needs an aggregate over the runs: {}({}) ({})",
                                           functions.front(), a.name, fmt::join(functions, ", "))};
          }
          if (std::find(functions.begin(), functions.end(), a.name) != functions.end()) {
            return AtomProblem{fmt::format("expected ( after {}", a.name)};
          }
          return AtomProblem{fmt::format("unknown function {}: expected one of {}", a.name,
                                         fmt::join(functions, ", "))};
        }
        if (!known) {
          return AtomProblem{fmt::format("unknown function {}: expected one of {}", a.function,
                                         fmt::join(functions, ", "))};
        }
        if (FindMetric(a.name) == nullptr) {
          return AtomProblem{
              fmt::format("unknown metric '{}' (twistbench schema lists them)", a.name), true};
        }
        return std::nullopt;
      }};
  return language;
}

}  // namespace

std::optional<Expression> ParseObjective(std::string_view text, std::string& why,
                                         std::size_t& offset) {
  return Expression::Parse(text, TuneLanguage(), why, offset);
}

double Constraint::Violation(const std::map<Aggregate, double>& values) const {
  const double a = lhs.Evaluate(values), b = rhs.Evaluate(values);
  if (std::isnan(a) || std::isnan(b)) return kNaN;
  // a strict comparison that fails on equality is broken, by the least that counts
  return Holds(op, a, b) ? 0.0 : std::max(std::abs(a - b), std::numeric_limits<double>::min());
}

std::optional<Constraint> ParseConstraint(std::string_view text, std::string& why,
                                          std::size_t& offset) {
  auto c = ParseComparison(text, TuneLanguage(), InequalityComparators(), why, offset);
  if (!c) return std::nullopt;
  Constraint constraint;
  static_cast<Comparison&>(constraint) = std::move(*c);
  return constraint;
}

// ---- the tune file ----

namespace si = yaml_read;
using si::Bound;
using si::ErrorList;
using si::MapReader;
using si::TreeNode;

namespace {

const std::vector<std::pair<std::string, std::string>>& GlobalAlgorithms() {
  static const std::vector<std::pair<std::string, std::string>> names = {
      {"crs2", "crs2"}, {"direct", "direct"}, {"isres", "isres"}, {"none", "none"}};
  return names;
}
const std::vector<std::pair<std::string, std::string>>& LocalAlgorithms() {
  static const std::vector<std::pair<std::string, std::string>> names = {
      {"bobyqa", "bobyqa"}, {"neldermead", "neldermead"}, {"sbplx", "sbplx"}, {"none", "none"}};
  return names;
}

nlopt::algorithm NloptAlgorithm(const std::string& name) {
  if (name == "crs2") return nlopt::GN_CRS2_LM;
  if (name == "direct") return nlopt::GN_DIRECT_L;
  if (name == "isres") return nlopt::GN_ISRES;
  if (name == "bobyqa") return nlopt::LN_BOBYQA;
  if (name == "neldermead") return nlopt::LN_NELDERMEAD;
  return nlopt::LN_SBPLX;
}

// the path of a file named in `file`, relative to its folder
std::filesystem::path Beside(const std::filesystem::path& file, const std::string& name) {
  const std::filesystem::path p(name);
  return (p.is_absolute() ? p : file.parent_path() / p).lexically_normal();
}

// a study named by a tune file's key, loaded; an error at the key's place when it does not load
std::optional<StudySpec> ReadStudy(ErrorList& errors, const std::filesystem::path& file,
                                   const TreeNode& node, const std::string& path) {
  const auto name = si::AsString(errors, node, path);
  if (!name) return std::nullopt;
  StudyLoadResult loaded = LoadStudy(Beside(file, *name));
  if (!loaded.study) {
    errors.Add(
        node.source, path,
        fmt::format(
            "the study does not load: {}{} (got {})", loaded.errors.front().Format(),
            loaded.errors.size() > 1 ? fmt::format(" and {} more", loaded.errors.size() - 1) : "",
            node.text));
    return std::nullopt;
  }
  return std::move(loaded.study);
}

// the key an override "key=value" sets
std::string OverrideKey(const std::string& o) { return o.substr(0, o.find('=')); }

// why `key` cannot be tuned on `study`, or ""
std::string Conflict(const StudySpec& study, const std::string& key, const char* which) {
  for (const SweepAxis& s : study.sweeps) {
    if (s.key == key) return fmt::format("the {} study sweeps it", which);
  }
  for (const McParameter& m : study.monte_carlo) {
    if (m.key == key) return fmt::format("the {} study draws it (monte_carlo)", which);
  }
  for (const std::string& o : study.overrides) {
    if (OverrideKey(o) == key) return fmt::format("the {} study overrides it ({})", which, o);
  }
  if (key == "controller.type") return "a tune tunes numbers; list controllers in the study";
  if (key == "seed") return "the seed is the study's: every candidate meets the same samples";
  return "";
}

// the first error a base gives with `key` at `value` on top of the study's own overrides
std::string LoadsAt(const StudySpec& study, const std::string& key, double value) {
  for (const std::filesystem::path& base : study.bases) {
    std::vector<std::string> overrides = study.overrides;
    overrides.push_back(key + "=" + Exact(value));
    const LoadResult loaded = LoadScenario(base, overrides);
    if (!loaded.scenario) {
      return fmt::format("{}={} does not load on {}: {}", key, Exact(value),
                         base.filename().string(), loaded.errors.front().message);
    }
  }
  return "";
}

// `name`: letters, digits, _ - . (it names the tune's folder)
void ReadTuneName(ErrorList& errors, const MapReader& top, TuneSpec& tune) {
  if (const TreeNode* n = top.Require("name")) {
    if (auto name = si::AsString(errors, *n, "name")) {
      const bool valid = !name->empty() && std::all_of(name->begin(), name->end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
      });
      if (valid) {
        tune.name = *name;
      } else {
        errors.Add(n->source, "name",
                   fmt::format("expected letters, digits, _ - . (got {})", *name));
      }
    }
  }
}

// an expression in a YAML string: its problem's column in the file
si::Source ColumnOf(const TreeNode& n, std::size_t offset) {
  si::Source at = n.source;
  at.column += static_cast<int>(offset) + (n.plain ? 0 : 1);
  return at;
}

// `objective` and `constraints`: expressions of the metrics, a problem at its column
void ReadTuneExpressions(ErrorList& errors, const MapReader& top, TuneSpec& tune) {
  if (const TreeNode* n = top.Require("objective")) {
    if (auto text = si::AsString(errors, *n, "objective")) {
      std::string why;
      std::size_t offset = 0;
      if (auto e = ParseObjective(*text, why, offset)) {
        tune.objective = std::move(*e);
      } else {
        errors.Add(ColumnOf(*n, offset), "objective", fmt::format("{} (got {})", why, *text));
      }
    }
  }
  if (const TreeNode* n = top.Get("constraints")) {
    si::ForEachItem(errors, *n, "constraints", [&](const TreeNode& item, const std::string& path) {
      auto text = si::AsString(errors, item, path);
      if (!text) return;
      std::string why;
      std::size_t offset = 0;
      if (auto c = ParseConstraint(*text, why, offset)) {
        tune.constraints.push_back(std::move(*c));
      } else {
        errors.Add(ColumnOf(item, offset), path, fmt::format("{} (got {})", why, *text));
      }
    });
  }
}

// `optimizer`: the global and the local algorithm, their budgets and the seed
void ReadOptimizer(ErrorList& errors, const TreeNode& n, TuneSpec& tune) {
  const MapReader opt(errors, n, "optimizer",
                      {"global", "global_evaluations", "local", "local_evaluations", "seed"});
  if (opt.ok()) {
    if (const TreeNode* g = opt.Get("global")) {
      if (auto a = si::AsOneOf<std::string>(errors, *g, "optimizer.global", GlobalAlgorithms())) {
        tune.global.algorithm = *a;
      }
    }
    if (const TreeNode* l = opt.Get("local")) {
      if (auto a = si::AsOneOf<std::string>(errors, *l, "optimizer.local", LocalAlgorithms())) {
        tune.local.algorithm = *a;
      }
    }
    double global = tune.global.evaluations, local = tune.local.evaluations;
    ReadNumberIn(opt, "global_evaluations", global, 1, 100000);
    ReadNumberIn(opt, "local_evaluations", local, 1, 100000);
    for (const auto& [key, value] : {std::pair<const char*, double>{"global_evaluations", global},
                                     {"local_evaluations", local}}) {
      if (const TreeNode* v = opt.Get(key); v && value != std::floor(value)) {
        errors.Add(v->source, opt.Path(key),
                   fmt::format("expected a whole number (got {})", v->text));
      }
    }
    tune.global.evaluations = static_cast<int>(global);
    tune.local.evaluations = static_cast<int>(local);
    if (const TreeNode* s = opt.Get("seed")) {
      if (auto seed = si::AsSeed(errors, *s, "optimizer.seed")) tune.seed = *seed;
    }
    if (tune.global.algorithm == "none" && tune.local.algorithm == "none") {
      errors.Add(n.source, "optimizer", "global and local are both none: nothing would be tried");
    }
  }
}

// one item of `parameters`: its key, range, scale and start, each checked, and the key checked
// against the study (and the holdout) when the study loaded
void ReadTuneParameter(ErrorList& errors, const TreeNode& item, const std::string& path,
                       bool have_study, TuneSpec& tune) {
  using si::RequireNumber;
  const MapReader p(errors, item, path, {"key", "min", "max", "scale", "start"});
  if (!p.ok()) return;
  TuneParameter param;
  const TreeNode* key = p.Require("key");
  const auto min = RequireNumber(p, "min", Bound::kAny);
  const auto max = RequireNumber(p, "max", Bound::kAny);
  if (key == nullptr || !min || !max) return;
  auto k = si::AsString(errors, *key, p.Path("key"));
  if (!k) return;
  param.key = *k;
  param.min = *min;
  param.max = *max;
  if (const TreeNode* s = p.Get("scale")) {
    auto scale = si::AsEnum<bool>(errors, *s, p.Path("scale"), {{"linear", false}, {"log", true}});
    if (!scale) return;
    param.log = *scale;
  }
  if (param.min >= param.max) {
    errors.Add(p.Get("max")->source, p.Path("max"),
               fmt::format("must be above min {} (got {})", Exact(param.min), Exact(param.max)));
    return;
  }
  if (param.log && param.min <= 0.0) {
    errors.Add(p.Get("min")->source, p.Path("min"),
               fmt::format("scale log needs min > 0 (got {})", Exact(param.min)));
    return;
  }
  if (p.Get("start") != nullptr) {
    double start = 0.0;
    if (!ReadNumberIn(p, "start", start, param.min, param.max)) return;
    param.start = start;
  }
  for (const TuneParameter& other : tune.parameters) {
    if (other.key == param.key) {
      errors.Add(key->source, p.Path("key"), fmt::format("tuned twice (got {})", param.key));
      return;
    }
  }
  if (have_study) {
    std::string why = Conflict(tune.study, param.key, "tuned");
    if (why.empty() && tune.holdout) why = Conflict(*tune.holdout, param.key, "holdout");
    if (why.empty()) why = LoadsAt(tune.study, param.key, param.min);
    if (why.empty()) why = LoadsAt(tune.study, param.key, param.max);
    if (why.empty() && tune.holdout) why = LoadsAt(*tune.holdout, param.key, param.min);
    if (why.empty() && tune.holdout) why = LoadsAt(*tune.holdout, param.key, param.max);
    if (!why.empty()) {
      errors.Add(key->source, p.Path("key"), fmt::format("{} (got {})", why, param.key));
      return;
    }
  }
  tune.parameters.push_back(std::move(param));
}

}  // namespace

TuneLoadResult LoadTune(const std::filesystem::path& file) {
  TuneLoadResult result;
  ErrorList errors;
  TuneSpec tune;
  tune.file = std::filesystem::absolute(file).lexically_normal();
  std::optional<TreeNode> tree = si::LoadYamlFile(file, errors);
  if (tree) {
    const MapReader top(
        errors, *tree, "",
        {"name", "study", "holdout", "parameters", "objective", "constraints", "optimizer"});
    if (top.ok()) {
      ReadTuneName(errors, top, tune);
      bool have_study = false;
      if (const TreeNode* n = top.Require("study")) {
        if (auto s = ReadStudy(errors, file, *n, "study")) {
          tune.study = std::move(*s);
          have_study = true;
        }
      }
      if (const TreeNode* n = top.Get("holdout"))
        tune.holdout = ReadStudy(errors, file, *n, "holdout");
      ReadTuneExpressions(errors, top, tune);
      if (const TreeNode* n = top.Get("optimizer")) ReadOptimizer(errors, *n, tune);
      if (const TreeNode* n = top.Require("parameters")) {
        si::ForEachItem(errors, *n, "parameters",
                        [&](const TreeNode& item, const std::string& path) {
                          ReadTuneParameter(errors, item, path, have_study, tune);
                        });
      }
    }
  }
  result.errors = std::move(errors.errors());
  if (result.errors.empty()) result.tune = std::move(tune);
  return result;
}

// ---- evaluating a candidate ----

namespace {

// every aggregate the objective and the constraints use, each once, in order
std::vector<Aggregate> UsedAggregates(const TuneSpec& tune) {
  std::vector<Aggregate> used = tune.objective.atoms();
  for (const Constraint& c : tune.constraints) {
    for (const Expression* side : {&c.lhs, &c.rhs}) {
      for (const Aggregate& a : side->atoms()) {
        if (std::find_if(used.begin(), used.end(),
                         [&](const Aggregate& b) { return !(a < b) && !(b < a); }) == used.end()) {
          used.push_back(a);
        }
      }
    }
  }
  return used;
}

}  // namespace

std::vector<std::string> TuneOverrides(const TuneSpec& tune, const std::vector<double>& x) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < tune.parameters.size(); ++i) {
    out.push_back(tune.parameters[i].key + "=" + Exact(x[i]));
  }
  return out;
}

TuneEvaluation EvaluateCandidate(const TuneSpec& tune, const StudySpec& study,
                                 const std::vector<std::string>& overrides, int jobs,
                                 const std::atomic<bool>* cancel) {
  const std::vector<RunSpec> runs = EnumerateRuns(study);
  std::vector<std::optional<RunResult>> results(runs.size());
  std::mutex error_mutex;
  std::string load_error;
  ReferenceCache references;  // the runs share the paths they plan
  ParallelFor(runs.size(), jobs, cancel, [&](std::size_t i) {
    // nothing escapes a worker: an exception there would end the process
    try {
      std::vector<std::string> all = runs[i].overrides;
      all.insert(all.end(), overrides.begin(), overrides.end());
      LoadResult loaded = LoadScenario(study.bases[static_cast<std::size_t>(runs[i].base)], all);
      if (!loaded.scenario) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (load_error.empty()) load_error = loaded.errors.front().Format();
        return;
      }
      RunResult r;
      try {
        r = RunScenario(*loaded.scenario, references);
      } catch (const std::exception& e) {
        r.status = RunStatus::kFailed;
        r.reason = e.what();
      }
      results[i] = std::move(r);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (load_error.empty()) load_error = fmt::format("run {}: {}", runs[i].id, e.what());
    }
  });
  if (!load_error.empty()) throw std::runtime_error(load_error);

  TuneEvaluation e;
  e.runs = static_cast<int>(runs.size());
  std::map<std::string, std::vector<double>> values;
  for (const auto& r : results) {
    if (!r) continue;  // cancelled before it ran
    if (r->status != RunStatus::kOk) {
      ++e.not_ok;
      continue;
    }
    for (const auto& [name, value] : MetricValues(r->metrics)) values[name].push_back(value);
  }
  const std::vector<Aggregate> used = UsedAggregates(tune);
  for (const Aggregate& a : used) e.aggregates[a] = AggregateValue(a.function, values[a.name]);
  e.objective = tune.objective.Evaluate(e.aggregates);
  bool constraints_known = true;
  for (const Constraint& c : tune.constraints) {
    const double v = c.Violation(e.aggregates);
    if (std::isnan(v)) {
      constraints_known = false;
      e.violation += 1.0;
    } else {
      e.violation += v;
    }
  }
  e.feasible =
      e.not_ok == 0 && std::isfinite(e.objective) && constraints_known && e.violation == 0.0;
  e.penalized = e.feasible ? e.objective
                           : kPenalty * (1.0 + e.not_ok + std::min(e.violation, 1e6) +
                                         (std::isfinite(e.objective) ? 0.0 : 1.0));
  return e;
}

// ---- the optimisation ----

namespace {

// history.csv's header: the evaluation, its parameters, then what it found
std::vector<std::string> HistoryColumns(const TuneSpec& tune, const std::vector<Aggregate>& used) {
  std::vector<std::string> c = {"evaluation", "phase"};
  for (const TuneParameter& p : tune.parameters) c.push_back(p.key);
  for (const char* name : {"runs", "not_ok", "feasible", "objective", "violation", "penalized"}) {
    c.emplace_back(name);
  }
  for (const Aggregate& a : used) c.push_back(a.Text());
  return c;
}

std::string HistoryLine(const TuneEvaluation& e, const std::vector<Aggregate>& used) {
  std::vector<std::string> f = {std::to_string(e.index), e.phase};
  for (double x : e.x) f.push_back(Exact(x));
  f.push_back(std::to_string(e.runs));
  f.push_back(std::to_string(e.not_ok));
  f.push_back(e.feasible ? "1" : "0");
  for (double v : {e.objective, e.violation, e.penalized}) f.push_back(Exact(v));
  for (const Aggregate& a : used) {
    const auto found = e.aggregates.find(a);
    f.push_back(Exact(found == e.aggregates.end() ? kNaN : found->second));
  }
  std::string line;
  for (std::size_t i = 0; i < f.size(); ++i) line += (i ? "," : "") + csv::Quote(f[i]);
  return line;
}

int ReadCount(const std::string& text) {
  int n = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (ec != std::errc() || end != text.data() + text.size() || n < 0) {
    throw std::runtime_error(fmt::format("not a whole number >= 0 (got {})", text));
  }
  return n;
}

TuneEvaluation ParseHistoryLine(const std::vector<std::string>& f, std::size_t n_params,
                                const std::vector<Aggregate>& used) {
  TuneEvaluation e;
  std::size_t i = 0;
  e.index = ReadCount(f[i++]);
  e.phase = f[i++];
  for (std::size_t p = 0; p < n_params; ++p) e.x.push_back(ReadExact(f[i++]));
  e.runs = ReadCount(f[i++]);
  e.not_ok = ReadCount(f[i++]);
  if (f[i] != "0" && f[i] != "1")
    throw std::runtime_error(fmt::format("feasible is 0 or 1 (got {})", f[i]));
  e.feasible = f[i++] == "1";
  e.objective = ReadExact(f[i++]);
  e.violation = ReadExact(f[i++]);
  e.penalized = ReadExact(f[i++]);
  for (const Aggregate& a : used) e.aggregates[a] = ReadExact(f[i++]);
  return e;
}

// a parameter's value at u in [0, 1], and back
double FromUnit(const TuneParameter& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  const double x = p.log ? std::exp(std::log(p.min) + u * (std::log(p.max) - std::log(p.min)))
                         : p.min + u * (p.max - p.min);
  return std::clamp(x, p.min, p.max);  // rounding may step an ulp past a bound
}
double ToUnit(const TuneParameter& p, double x) {
  if (p.log) return (std::log(x) - std::log(p.min)) / (std::log(p.max) - std::log(p.min));
  return (x - p.min) / (p.max - p.min);
}

// what a tune's history depends on, a line each: the tune's settings, the tuned study's runs
// (their bases, overrides and seeds) and the files they read. A resumed tune must have the same.
std::string Fingerprint(const TuneSpec& tune) {
  std::string f = fmt::format("tune {}\nobjective {}\n", tune.name, tune.objective.text());
  for (const Constraint& c : tune.constraints) f += fmt::format("constraint {}\n", c.text);
  for (const TuneParameter& p : tune.parameters) {
    f += fmt::format("parameter {} [{}, {}] {} start {}\n", p.key, Exact(p.min), Exact(p.max),
                     p.log ? "log" : "linear", p.start ? Exact(*p.start) : "none");
  }
  f +=
      fmt::format("optimizer {} {} then {} {}, seed {}\n", tune.global.algorithm,
                  tune.global.evaluations, tune.local.algorithm, tune.local.evaluations, tune.seed);
  // not the holdout: it runs once, on the best, after the history
  return f + StudyFingerprint(tune.study, "study");
}

std::string BestYaml(const TuneSpec& tune, const TuneResult& r) {
  int feasible = 0;
  for (const TuneEvaluation& e : r.history) feasible += e.feasible ? 1 : 0;
  const TuneEvaluation& b = *r.best;
  std::string y = fmt::format(
      "# twistbench tune {}: evaluation {} of {} ({} feasible) on {}; the overrides are --set's\n",
      tune.name, b.index, r.history.size(), feasible, tune.study.file.filename().string());
  y += fmt::format("name: {}\noverrides:\n", tune.name);
  for (const std::string& o : TuneOverrides(tune, b.x)) y += fmt::format("  - \"{}\"\n", o);
  y += fmt::format("objective: {}\n", Exact(b.objective));
  // an objective, with why it is infeasible where it is (its value stays: the holdout of a
  // constraint broken by a little still says how well the gains track)
  const auto number = [](const std::optional<TuneEvaluation>& e) {
    if (!e) return std::string("null");
    const std::string value = std::isfinite(e->objective) ? Exact(e->objective) : "null";
    return e->feasible ? value
                       : fmt::format(
                             "{}  # infeasible: {} of {} runs not ok, constraints violated "
                             "by {}",
                             value, e->not_ok, e->runs, Exact(e->violation));
  };
  y += fmt::format("holdout_objective: {}\n", number(r.holdout));
  y += fmt::format("baseline_objective: {}\n", number(r.baseline));
  y += fmt::format("baseline_holdout_objective: {}\n", number(r.baseline_holdout));
  y += fmt::format("best_evaluation: {}\nevaluations: {}\nfeasible_evaluations: {}\n", b.index,
                   r.history.size(), feasible);
  return y;
}

// history.csv as the journal reads it: this tune's header, then one evaluation a line, in order,
// each into `replay`
Journal::Check HistoryReader(const std::string& header, std::size_t columns, const TuneSpec& tune,
                             const std::vector<Aggregate>& used,
                             std::vector<TuneEvaluation>& replay) {
  return [&header, columns, &tune, &used, &replay](
             std::string_view text, std::map<int, std::string>& done, std::string& reason) {
    bool ok = true;
    csv::ForEachLine(text, [&](int line, std::string_view l) {
      if (line == 1) {
        if (l != header) {
          reason =
              "its header is not this tune's (the parameters or the objective changed): "
              "choose another --out";
          ok = false;
        }
        return ok;
      }
      if (l.empty()) return true;
      const std::vector<std::string> f = csv::SplitLineTexts(l);
      try {
        if (f.size() != columns) throw std::runtime_error(fmt::format("{} fields", f.size()));
        TuneEvaluation e = ParseHistoryLine(f, tune.parameters.size(), used);
        if (e.index != line - 2) throw std::runtime_error("evaluations out of order");
        done.emplace(e.index, std::string(l));
        replay.push_back(std::move(e));
      } catch (const std::exception& ex) {
        reason = fmt::format("line {}: {}", line, ex.what());
        ok = false;
      }
      return ok;
    });
    return ok;
  };
}

// why the objective stopped NLopt, and what the tune's outcome then is
struct TuneStop {
  StudyOutcome outcome = StudyOutcome::kBadInput;
  std::string why;
};

// What NLopt minimises: each call is the next evaluation, replayed from the journal while it
// has it, else run on the study and journaled. A cancel or an error stops NLopt by
// nlopt::forced_stop, the only way out of its loop, with stop() saying why.
class TuneObjective {
 public:
  TuneObjective(const TuneSpec& tune, const TuneOptions& options,
                const std::vector<Aggregate>& used, const std::vector<TuneEvaluation>& replay,
                Journal& journal, TuneResult& out)
      : tune_(tune), options_(options), used_(used), replay_(replay), journal_(journal), out_(out) {
    budget_ = (tune.global.algorithm == "none" ? 0 : tune.global.evaluations) +
              (tune.local.algorithm == "none" ? 0 : tune.local.evaluations);
  }

  void set_phase(std::string phase) { phase_ = std::move(phase); }
  const std::optional<TuneStop>& stop() const { return stop_; }
  void Stop(TuneStop stop) {
    if (!stop_) stop_ = std::move(stop);
  }

  // the best feasible evaluation so far, or nullptr
  const TuneEvaluation* BestSoFar() const {
    const TuneEvaluation* best = nullptr;
    for (const TuneEvaluation& e : out_.history) {
      if (e.feasible && (best == nullptr || e.objective < best->objective)) best = &e;
    }
    return best;
  }

  // NLopt's callback
  static double Call(const std::vector<double>& u, std::vector<double>& grad, void* data) {
    (void)grad;  // derivative-free methods only
    return static_cast<TuneObjective*>(data)->Evaluate(u);
  }

 private:
  [[noreturn]] void Halt(TuneStop stop) {
    Stop(std::move(stop));
    throw nlopt::forced_stop();
  }
  bool Cancelled() const { return options_.cancel != nullptr && options_.cancel->load(); }
  std::string HistoryFile() const { return (options_.out_dir / "history.csv").string(); }

  double Evaluate(const std::vector<double>& u) {
    const std::size_t n = tune_.parameters.size();
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = ReadExact(Exact(FromUnit(tune_.parameters[i], u[i])));
    }
    const std::size_t k = out_.history.size();
    TuneEvaluation e;
    const bool replayed = k < replay_.size();
    if (replayed) {
      e = replay_[k];
      if (e.x != x || e.phase != phase_) {
        Halt({StudyOutcome::kBadInput,
              fmt::format("{}: evaluation {} was {} at ({}), this tune asks {} at ({}): the tune "
                          "file or its studies changed; choose another --out",
                          HistoryFile(), k, e.phase, fmt::join(e.x, ", "), phase_,
                          fmt::join(x, ", "))});
      }
    } else {
      if (Cancelled()) Halt({StudyOutcome::kCancelled, ""});
      try {
        e = EvaluateCandidate(tune_, tune_.study, TuneOverrides(tune_, x), options_.jobs,
                              options_.cancel);
      } catch (const std::exception& ex) {
        Halt({StudyOutcome::kBadInput, ex.what()});
      }
      // the runs it did not finish make it no evaluation
      if (Cancelled()) Halt({StudyOutcome::kCancelled, ""});
      e.index = static_cast<int>(k);
      e.phase = phase_;
      e.x = x;
      if (!journal_.Append(HistoryLine(e, used_))) {
        Halt({StudyOutcome::kWriteError, fmt::format("cannot append to {}", HistoryFile())});
      }
    }
    out_.history.push_back(std::move(e));
    if (options_.progress) {
      TuneProgress p;
      p.evaluations = static_cast<int>(out_.history.size());
      p.budget = budget_;
      p.last = &out_.history.back();
      p.best = BestSoFar();
      p.replayed = replayed;
      options_.progress(p);
    }
    return out_.history.back().penalized;
  }

  const TuneSpec& tune_;
  const TuneOptions& options_;
  const std::vector<Aggregate>& used_;
  const std::vector<TuneEvaluation>& replay_;
  Journal& journal_;
  TuneResult& out_;
  std::string phase_;
  int budget_ = 0;
  std::optional<TuneStop> stop_;
};

// one phase of the optimisation from `start` (in the unit cube); false when it stopped before
// its end (objective.stop() says why)
bool RunPhase(const TunePhase& p, const std::vector<double>& start, std::uint64_t seed,
              TuneObjective& objective) {
  if (p.algorithm == "none") return true;
  objective.set_phase(p.algorithm);
  const std::size_t n = start.size();
  nlopt::opt opt(NloptAlgorithm(p.algorithm), static_cast<unsigned>(n));
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_maxeval(p.evaluations);
  opt.set_min_objective(&TuneObjective::Call, &objective);
  if (p.algorithm == "bobyqa" || p.algorithm == "neldermead" || p.algorithm == "sbplx") {
    opt.set_initial_step(std::vector<double>(n, 0.1));  // a tenth of each range
    opt.set_xtol_abs(std::vector<double>(n, 1e-6));
  }
  nlopt::srand(seed);
  double value = 0.0;
  std::vector<double> x = start;
  try {
    opt.optimize(x, value);
  } catch (const nlopt::forced_stop&) {
    return false;
  } catch (const nlopt::roundoff_limited&) {
    // the method cannot improve further: what it found stands
  } catch (const std::exception& e) {
    objective.Stop({StudyOutcome::kBadInput, fmt::format("NLopt {}: {}", p.algorithm, e.what())});
    return false;
  }
  return true;
}

// where the local phase starts: the best feasible point, else the least infeasible, else u0
std::vector<double> LocalStart(const TuneSpec& tune, const TuneResult& out,
                               const TuneObjective& objective, std::vector<double> u0) {
  const TuneEvaluation* from = objective.BestSoFar();
  if (from == nullptr && !out.history.empty()) {
    from = &*std::min_element(
        out.history.begin(), out.history.end(),
        [](const TuneEvaluation& a, const TuneEvaluation& b) { return a.penalized < b.penalized; });
  }
  if (from != nullptr) {
    for (std::size_t i = 0; i < u0.size(); ++i) {
      u0[i] = std::clamp(ToUnit(tune.parameters[i], from->x[i]), 0.0, 1.0);
    }
  }
  return u0;
}

}  // namespace

TuneResult RunTune(const TuneSpec& tune, const TuneOptions& options) {
  TuneResult out;
  const auto fail = [&](StudyOutcome outcome, std::string why) {
    out.outcome = outcome;
    out.messages.push_back(std::move(why));
    return out;
  };
  const std::filesystem::path history_file = options.out_dir / "history.csv";
  const auto interrupted = [&] {
    return fail(StudyOutcome::kCancelled,
                fmt::format("interrupted; {} evaluations are in {} (continue with --resume)",
                            out.history.size(), history_file.string()));
  };
  FolderLock lock;
  std::string why;
  if (!lock.MakeAndTake(options.out_dir, "tune",
                        {"history.csv", "fingerprint.txt", "best.yaml", "plots", "report.html"},
                        why)) {
    return fail(StudyOutcome::kBadInput, why);
  }

  // the history so far: this tune's only if what it depends on is the same (fingerprint.txt)
  const std::vector<Aggregate> used = UsedAggregates(tune);
  const std::vector<std::string> columns = HistoryColumns(tune, used);
  std::string header;
  for (std::size_t i = 0; i < columns.size(); ++i)
    header += (i ? "," : "") + csv::Quote(columns[i]);
  std::vector<TuneEvaluation> replay;
  Journal journal(HistoryReader(header, columns.size(), tune, used, replay));
  const std::filesystem::path fingerprint_file = options.out_dir / "fingerprint.txt";
  const KeptFingerprint kept =
      KeepFingerprint(history_file, fingerprint_file, Fingerprint(tune), options.resume);
  if (kept.status == KeptFingerprint::Status::kDiffers) {
    return fail(StudyOutcome::kBadInput,
                fmt::format("{}: not this tune's (the tune file, its studies, the files they "
                            "read or a default they run with changed: {}); choose another --out",
                            fingerprint_file.string(), kept.text));
  }
  if (kept.status == KeptFingerprint::Status::kWriteError) {
    return fail(StudyOutcome::kWriteError, kept.text);
  }
  std::map<int, std::string> done;
  if (!journal.Open(history_file, header, options.resume, done, why)) {
    return fail(StudyOutcome::kBadInput, why);
  }

  // the optimisation: the global phase from each parameter's start (else the middle of its
  // range, in its scale), then the local one from the best point
  TuneObjective objective(tune, options, used, replay, journal, out);
  std::vector<double> u0(tune.parameters.size(), 0.5);
  for (std::size_t i = 0; i < u0.size(); ++i) {
    if (tune.parameters[i].start) u0[i] = ToUnit(tune.parameters[i], *tune.parameters[i].start);
  }
  const bool finished =
      RunPhase(tune.global, u0, tune.seed, objective) &&
      RunPhase(tune.local, LocalStart(tune, out, objective, u0), tune.seed, objective);
  if (!finished) {
    const TuneStop stop = objective.stop().value_or(
        TuneStop{StudyOutcome::kBadInput, "NLopt stopped without a reason"});
    if (stop.outcome == StudyOutcome::kCancelled) return interrupted();
    return fail(stop.outcome, stop.why);
  }
  if (replay.size() > out.history.size()) {
    return fail(StudyOutcome::kBadInput,
                fmt::format("{} holds {} evaluations, this tune makes {}: choose another --out",
                            history_file.string(), replay.size(), out.history.size()));
  }
  if (const TuneEvaluation* best = objective.BestSoFar()) out.best = *best;
  if (!out.best) {
    return fail(StudyOutcome::kRunsFailed,
                fmt::format("no feasible candidate in {} evaluations (a run not ok, or a "
                            "constraint broken, in each): see {}",
                            out.history.size(), history_file.string()));
  }

  // the best and the untuned study on the holdout, for overfitting
  try {
    const std::vector<std::string> best_overrides = TuneOverrides(tune, out.best->x);
    out.baseline = EvaluateCandidate(tune, tune.study, {}, options.jobs, options.cancel);
    if (tune.holdout) {
      out.holdout =
          EvaluateCandidate(tune, *tune.holdout, best_overrides, options.jobs, options.cancel);
      out.baseline_holdout =
          EvaluateCandidate(tune, *tune.holdout, {}, options.jobs, options.cancel);
    }
  } catch (const std::exception& e) {
    return fail(StudyOutcome::kBadInput, e.what());
  }
  if (options.cancel != nullptr && options.cancel->load()) return interrupted();
  if (std::string err = WriteFileAtomically(options.out_dir / "best.yaml", BestYaml(tune, out));
      !err.empty()) {
    return fail(StudyOutcome::kWriteError, err);
  }
  return out;
}

}  // namespace twistbench
