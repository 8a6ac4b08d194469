#include "sim/study/compare.hpp"

#include "sim/study/pool.hpp"

#include <atomic>
#include <cctype>
#include <cmath>
#include <mutex>
#include <set>
#include <thread>
#include <tuple>

#include <fmt/format.h>

#include "sim/io/atomic_file.hpp"
#include "sim/run/runner.hpp"
#include "sim/scenario/loader_helpers.hpp"
#include "sim/scenario/yaml_tree.hpp"
#include "sim/study/batch.hpp"

namespace twistbench {

namespace {

using scenario_internal::ErrorList;
using scenario_internal::MapReader;
using scenario_internal::TreeNode;

// a tiny recursive-descent reader over one check
class CheckParser {
 public:
  explicit CheckParser(const std::string& s) : s_(s) {}
  std::optional<Check> Parse(std::string& why, std::size_t& offset) {
    Check c;
    c.text = s_;
    if (!Term(c.lhs)) return Fail(why, offset);
    Skip();
    for (const char* op : {"<=", ">=", "==", "<", ">"}) {
      if (s_.compare(i_, std::string(op).size(), op) == 0) {
        c.op = op;
        i_ += c.op.size();
        break;
      }
    }
    if (c.op.empty()) {
      why_ = "expected one of <=, <, >=, >, ==";
      return Fail(why, offset);
    }
    if (!Term(c.rhs)) return Fail(why, offset);
    Skip();
    if (i_ != s_.size()) {
      why_ = "unexpected text after the check";
      return Fail(why, offset);
    }
    return c;
  }

 private:
  std::optional<Check> Fail(std::string& why, std::size_t& offset) {
    why = why_;
    offset = i_;
    return std::nullopt;
  }
  void Skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool Factor(CheckTerm& t, bool divide) {
    Skip();
    if (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) || s_[i_] == '.' ||
                           s_[i_] == '-' || s_[i_] == '+')) {
      std::size_t used = 0;
      double x = 0.0;
      try {
        x = std::stod(s_.substr(i_), &used);
      } catch (...) {
        why_ = "expected a number or controller.metric";
        return false;
      }
      i_ += used;
      t.number = divide ? t.number / x : t.number * x;
      return true;
    }
    const std::size_t start = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_' ||
                              s_[i_] == '.')) {
      ++i_;
    }
    const std::string word = s_.substr(start, i_ - start);
    const std::size_t dot = word.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == word.size()) {
      i_ = start;
      why_ = "expected a number or controller.metric";
      return false;
    }
    t.metrics.emplace_back(word.substr(0, dot), word.substr(dot + 1));
    t.divide.push_back(divide);
    return true;
  }
  bool Term(CheckTerm& t) {
    if (!Factor(t, false)) return false;
    for (;;) {
      Skip();
      if (i_ < s_.size() && (s_[i_] == '*' || s_[i_] == '/')) {
        const bool divide = s_[i_] == '/';
        ++i_;
        if (!Factor(t, divide)) return false;
      } else {
        return true;
      }
    }
  }
  const std::string& s_;
  std::size_t i_ = 0;
  std::string why_;
};

std::optional<double> Value(const CheckTerm& t, const ControllerMetrics& metrics) {
  double v = t.number;
  for (std::size_t k = 0; k < t.metrics.size(); ++k) {
    const auto c = metrics.find(t.metrics[k].first);
    if (c == metrics.end()) return std::nullopt;
    const auto m = c->second.find(t.metrics[k].second);
    if (m == c->second.end() || !std::isfinite(m->second)) return std::nullopt;
    v = t.divide[k] ? v / m->second : v * m->second;
  }
  return v;
}

}  // namespace

std::optional<Check> ParseCheck(const std::string& text, std::string& why, std::size_t& offset) {
  return CheckParser(text).Parse(why, offset);
}

bool EvaluateCheck(const Check& check, const ControllerMetrics& metrics, double& lhs, double& rhs) {
  const auto l = Value(check.lhs, metrics), r = Value(check.rhs, metrics);
  lhs = l.value_or(NAN);
  rhs = r.value_or(NAN);
  if (!l || !r) return false;
  if (check.op == "<=") return *l <= *r;
  if (check.op == "<") return *l < *r;
  if (check.op == ">=") return *l >= *r;
  if (check.op == ">") return *l > *r;
  return *l == *r;
}

CompareLoadResult LoadCompareSuite(const std::filesystem::path& file) {
  CompareLoadResult result;
  ErrorList errors;
  CompareSuite suite;
  std::vector<scenario_internal::Source> scenario_sources, controller_sources;
  std::vector<scenario_internal::PlacedOverride> placed_overrides;
  suite.file = std::filesystem::absolute(file).lexically_normal();
  std::vector<std::string> metric_names;
  for (const auto& [name, value] : MetricValues(RunMetrics{})) metric_names.push_back(name);
  if (const auto tree = scenario_internal::LoadYamlFile(file, errors)) {
    const MapReader top(errors, *tree, "", {"name", "scenarios", "controllers", "overrides", "checks"});
    auto list = [&](const char* key, auto item) {
      if (const TreeNode* node = top.Require(key)) {
        scenario_internal::ForEachItem(errors, *node, key, item);
      }
    };
    if (top.ok()) {
      if (const TreeNode* node = top.Require("name")) {
        if (auto n = scenario_internal::AsString(errors, *node, "name")) suite.name = *n;
      }
      list("scenarios", [&](const TreeNode& n, const std::string& path) {
        auto name = scenario_internal::AsString(errors, n, path);
        if (!name) return;
        const std::filesystem::path p =
            (std::filesystem::path(*name).is_absolute() ? std::filesystem::path(*name)
                                                        : file.parent_path() / *name)
                .lexically_normal();
        LoadResult loaded = LoadScenario(p);
        if (!loaded.scenario) {
          errors.Add(n.source, path, fmt::format("the scenario does not load: {} (got {})",
                                                 loaded.errors.front().Format(), n.text));
          return;
        }
        const std::filesystem::path absolute = std::filesystem::absolute(p).lexically_normal();
        for (std::size_t i = 0; i < suite.scenarios.size(); ++i) {
          if (suite.scenarios[i] == absolute) {
            errors.Add(n.source, path,
                       fmt::format("duplicate of scenarios[{}] at {}:{} (got {})", i,
                                   scenario_sources[i].line, scenario_sources[i].column,
                                   scenario_internal::Describe(n)));
            return;
          }
        }
        suite.scenarios.push_back(absolute);
        scenario_sources.push_back(n.source);
      });
      list("controllers", [&](const TreeNode& n, const std::string& path) {
        auto c = scenario_internal::AsControlLaw(errors, n, path);
        if (!c) return;
        for (std::size_t i = 0; i < suite.controllers.size(); ++i) {
          if (suite.controllers[i] == *c) {
            errors.Add(n.source, path,
                       fmt::format("duplicate of controllers[{}] at {}:{} (got {})", i,
                                   controller_sources[i].line, controller_sources[i].column,
                                   scenario_internal::Describe(n)));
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
      if (const TreeNode* node = top.Get("overrides")) {
        if (node->kind == TreeNode::Kind::kList) {
          for (std::size_t i = 0; i < node->children.size(); ++i) {
            auto o = scenario_internal::AsString(errors, node->children[i],
                                                 scenario_internal::IndexPath("overrides", i));
            if (!o) continue;
            suite.overrides.push_back(*o);
            placed_overrides.push_back(scenario_internal::PlaceOverrideString(node->children[i]));
          }
        } else {
          errors.Add(node->source, "overrides", fmt::format("expected a list (got {})",
                                                            scenario_internal::Describe(*node)));
        }
      }
      list("checks", [&](const TreeNode& n, const std::string& path) {
        auto s = scenario_internal::AsString(errors, n, path);
        if (!s) return;
        std::string why_check;
        std::size_t offset = 0;
        auto check = ParseCheck(*s, why_check, offset);
        // the column of the problem inside the string (a quoted string starts one later)
        scenario_internal::Source at = n.source;
        at.column += static_cast<int>(offset) + (n.plain ? 0 : 1);
        if (!check) {
          errors.Add(at, path, fmt::format("{} (got {})", why_check, *s));
          return;
        }
        for (const CheckTerm* t : {&check->lhs, &check->rhs}) {
          for (const auto& [controller, metric] : t->metrics) {
            const std::size_t where = s->find(controller + "." + metric);
            scenario_internal::Source m = n.source;
            m.column += static_cast<int>(where) + (n.plain ? 0 : 1);
            if (std::find(suite.controllers.begin(), suite.controllers.end(), controller) ==
                suite.controllers.end()) {
              errors.Add(m, path, fmt::format("controller {} is not in controllers (got {})",
                                              controller, *s));
            }
            if (FindMetric(metric) == nullptr) {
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
              errors.Add(m, path, fmt::format("unknown metric {}{}; the metrics are {} (got {})",
                                              metric, renamed, fmt::join(metric_names, ", "), *s));
            }
          }
        }
        suite.checks.push_back(std::move(*check));
      });
    }
  }
  // the overrides must give a valid scenario with every controller: each problem once, where
  // the suite wrote it (or where the scenario has it, with the controller named)
  if (errors.empty()) {
    std::set<std::tuple<std::string, int, int, std::string, std::string>> seen;
    for (const auto& p : suite.scenarios) {
      std::string why;
      const auto text = scenario_internal::ReadTextFile(p, why);
      if (!text) {
        errors.Add({file.string(), 1, 1}, "scenarios",
                   fmt::format("cannot read {}: {}", p.string(), why));
        continue;
      }
      for (std::size_t c = 0; c < suite.controllers.size(); ++c) {
        std::vector<scenario_internal::PlacedOverride> o = placed_overrides;
        o.push_back({"controller.type=" + suite.controllers[c], controller_sources[c],
                     controller_sources[c]});
        LoadResult loaded = scenario_internal::LoadScenarioWithPlacedOverrides(*text, p, o);
        for (ConfigError& e : loaded.errors) {
          // once per place, key and what is wrong, whatever the value
          const std::string what = e.message.substr(0, e.message.rfind(" (got "));
          if (!seen.emplace(e.file, e.line, e.column, e.key_path, what).second) continue;
          if (e.file != file.string()) {
            e.message += fmt::format("; with controller {} of {}", suite.controllers[c],
                                     file.string());
          }
          errors.errors().push_back(std::move(e));
        }
      }
    }
  }
  result.errors = std::move(errors.errors());
  if (result.errors.empty()) result.suite = std::move(suite);
  return result;
}

CompareResult RunCompare(const CompareSuite& suite, const std::filesystem::path& out_dir, int jobs,
                         const std::atomic<bool>* cancel) {
  CompareResult result;
  // every (scenario, controller) on the workers
  struct Job {
    std::size_t scenario;
    std::string controller;
    RunResult result;
  };
  std::vector<Job> work;
  for (std::size_t s = 0; s < suite.scenarios.size(); ++s) {
    for (const std::string& c : suite.controllers) work.push_back(Job{s, c, {}});
  }
  ParallelFor(work.size(), jobs, cancel, [&](std::size_t i) {
    std::vector<std::string> o = suite.overrides;
    o.push_back("controller.type=" + work[i].controller);
    // a run that cannot load or throws is recorded as failed, and fails every check using it
    try {
      LoadResult loaded = LoadScenario(suite.scenarios[work[i].scenario], o);
      if (loaded.scenario) {
        work[i].result = RunScenario(*loaded.scenario);
      } else {
        work[i].result.status = RunStatus::kFailed;
        work[i].result.reason = loaded.errors.front().Format();
      }
    } catch (const std::exception& e) {
      work[i].result.status = RunStatus::kFailed;
      work[i].result.reason = fmt::format("exception: {}", e.what());
    }
  });
  if (cancel != nullptr && cancel->load()) {
    result.outcome = StudyOutcome::kCancelled;
    result.messages.push_back("interrupted; nothing was compared");
    return result;
  }

  // the side-by-side table, then the verdict
  std::string md = fmt::format("# compare: {}\n\n", suite.name);
  const std::vector<std::string> rows = {
      "reaching_time_s1_s", "reaching_time_s2_s", "settling_time_Lh_e_s", "settling_time_phi_e_s",
      "rms_Lh_e_m",         "max_Lh_e_m",         "rms_phi_e_rad",        "max_phi_e_rad",
      "tv_v_cmd_mps_per_s", "tv_w_cmd_radps_per_s", "sign_changes_s2_per_s", "rms_v_cmd_mps",
      "rms_w_cmd_radps",    "saturated_fraction"};
  bool all_pass = true;
  std::string verdict = "## Verdict\n\n| check | scenario | left | right | result |\n|---|---|---|---|---|\n";
  for (std::size_t s = 0; s < suite.scenarios.size(); ++s) {
    ControllerMetrics metrics;
    std::string status_line;
    for (const Job& j : work) {
      if (j.scenario != s) continue;
      for (const auto& [name, value] : MetricValues(j.result.metrics)) metrics[j.controller][name] = value;
      if (j.result.status != RunStatus::kOk) {
        status_line += fmt::format("{} {} ({}); ", j.controller, RunStatusName(j.result.status), j.result.reason);
        metrics.erase(j.controller);  // a run that did not finish fails every check that uses it
      }
    }
    const std::string name = suite.scenarios[s].lexically_relative(suite.file.parent_path()).string();
    md += fmt::format("## {}\n\n{}| metric |", name, status_line.empty() ? "" : "Not ok: " + status_line + "\n\n");
    for (const std::string& c : suite.controllers) md += " " + c + " |";
    md += "\n|---|";
    for (std::size_t i = 0; i < suite.controllers.size(); ++i) md += "---|";
    md += "\n";
    for (const std::string& r : rows) {
      md += "| " + r + " |";
      for (const std::string& c : suite.controllers) {
        const auto it = metrics.find(c);
        md += it == metrics.end() ? " - |" : fmt::format(" {:.4g} |", it->second.at(r));
      }
      md += "\n";
    }
    md += "\n";
    // a run that lost the robot, diverged or failed fails the comparison, checks or not
    if (!status_line.empty()) {
      all_pass = false;
      verdict += fmt::format("| every run ok | {} | - | - | **FAIL** ({}) |\n", name,
                             status_line.substr(0, status_line.size() - 2));
    }
    for (const Check& check : suite.checks) {
      double l = 0.0, r = 0.0;
      const bool pass = EvaluateCheck(check, metrics, l, r);
      all_pass = all_pass && pass;
      verdict += fmt::format("| `{}` | {} | {:.4g} | {:.4g} | {} |\n", check.text, name, l, r,
                             pass ? "pass" : "**FAIL**");
    }
  }
  md += verdict + fmt::format("\n{}\n", all_pass ? "All checks pass." : "Some checks FAIL.");
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  result.markdown = md;
  result.outcome = all_pass ? StudyOutcome::kOk : StudyOutcome::kRunsFailed;
  if (std::string err = WriteFileAtomically(out_dir / "compare.md", md); !err.empty()) {
    result.outcome = StudyOutcome::kWriteError;
    result.messages.push_back(err);
  }
  return result;
}

}  // namespace twistbench
