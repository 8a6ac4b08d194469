#include "sim/study/batch.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sim/io/atomic_file.hpp"
#include "sim/io/csv.hpp"
#include "sim/io/escape.hpp"
#include "sim/run/runner.hpp"
#include "sim/study/journal.hpp"
#include "sim/study/pool.hpp"

namespace twistbench {

namespace {

using csv::Quote;

std::string Num(double x) { return std::isfinite(x) ? fmt::format("{}", x) : "nan"; }

std::vector<std::string> MetricNames() {
  std::vector<std::string> names;
  for (const auto& [name, value] : MetricValues(RunMetrics{})) names.push_back(name);
  return names;
}

// results.csv's own columns, before and after the parameters, and their kinds
constexpr std::pair<std::string_view, ResultsColumnKind> kLeadColumns[] = {
    {"run_id", ResultsColumnKind::kInteger},
    {"base", ResultsColumnKind::kText},
    {"controller", ResultsColumnKind::kText},
    {"sample", ResultsColumnKind::kInteger}};
constexpr std::pair<std::string_view, ResultsColumnKind> kRunColumns[] = {
    {"seed", ResultsColumnKind::kInteger},
    {"status", ResultsColumnKind::kText},
    {"reason", ResultsColumnKind::kText},
    {"warnings", ResultsColumnKind::kText}};

std::string Header(const StudySpec& study) {
  std::string h;
  for (const auto& [name, kind] : kLeadColumns) h.append(h.empty() ? "" : ",").append(name);
  for (const std::string& p : ParameterNames(study)) h.append(",").append(Quote(p));
  for (const auto& [name, kind] : kRunColumns) h.append(",").append(name);
  for (const std::string& m : MetricNames()) h.append(",").append(m);
  return h;
}

// a folder's fingerprint.txt that is not the study's: what differs (FingerprintDiffers)
std::string NotThisStudys(const std::filesystem::path& file, const std::string& differs) {
  return fmt::format(
      "{}: not this study's (the study file, its bases, the files they read or a "
      "default they run with changed: {})",
      file.string(), differs);
}

std::string BaseName(const StudySpec& study, int base) {
  return study.bases[base].lexically_relative(study.file.parent_path()).string();
}

// one results row (without the newline)
std::string Row(const StudySpec& study, const RunSpec& run, const std::string& status,
                const std::string& reason, const RunMetrics* metrics,
                const std::vector<std::string>& warnings = {}) {
  std::string row = fmt::format("{},{},{},{}", run.id, Quote(BaseName(study, run.base)),
                                run.controller.empty() ? "base" : run.controller, run.sample);
  for (const std::string& v : run.parameter_values) row.append(",").append(Quote(v));
  std::string one_line = reason;
  std::replace(one_line.begin(), one_line.end(), '\n', ' ');
  // the warnings' names ("wound_up"), separated by ';'
  std::string names;
  for (const std::string& w : warnings) {
    if (!names.empty()) names += ';';
    names += w.substr(0, w.find(':'));
  }
  row += fmt::format(",{},{},{},{}", run.seed, status, Quote(one_line), Quote(names));
  const auto table = MetricValues(metrics ? *metrics : RunMetrics{});
  for (const auto& [name, value] : table) row.append(",").append(metrics ? Num(value) : "nan");
  return row;
}

// the part of a row that says which run it is: id, base, controller, sample, parameters, seed
std::vector<std::string> RowIdentity(const std::string& line, std::size_t n_params) {
  std::vector<std::string> fields = csv::SplitLineTexts(line);
  fields.resize(std::min(fields.size(), 4 + n_params + 1));
  return fields;
}

// a row read back from a journal or a shard: it must be a run of this study (of `shard`), as
// EnumerateRuns() gives it; `why` says what is wrong
bool CheckRow(const StudySpec& study, const std::vector<RunSpec>& runs, const std::string& line,
              int shard_index, int shard_count, int& id, std::string& why) {
  const std::string first = line.substr(0, line.find(','));
  if (first.empty() || first.find_first_not_of("0123456789") != std::string::npos ||
      first.size() > 9) {
    why = fmt::format("a line does not start with a run id (got {})", line.substr(0, 40));
    return false;
  }
  id = std::stoi(first);
  if (id >= static_cast<int>(runs.size()) || id % shard_count != shard_index) {
    why = fmt::format("run {} is not a run of this study{}", id,
                      shard_count > 1 ? fmt::format(" shard {}/{}", shard_index, shard_count) : "");
    return false;
  }
  const std::size_t n_params = ParameterNames(study).size();
  const std::vector<std::string> expected =
      RowIdentity(Row(study, runs[id], "", "", nullptr), n_params);
  if (RowIdentity(line, n_params) != expected) {
    why = fmt::format(
        "run {} was made by another version of the study (its base, controller, "
        "parameters or seed differ)",
        id);
    return false;
  }
  // the rest of the row as a run writes it: every field, a status, metrics that are numbers
  const std::vector<std::string> fields = csv::SplitLineTexts(line);
  const std::vector<std::string> names = MetricNames();
  const std::size_t first_metric = 4 + n_params + 4;  // after seed, status, reason, warnings
  if (fields.size() != first_metric + names.size()) {
    why = fmt::format("run {} has {} fields, not the {} of a results row", id, fields.size(),
                      first_metric + names.size());
    return false;
  }
  const std::string& status = fields[4 + n_params + 1];
  if (status != "ok" && status != "failed" && status != "diverged" && status != "lost") {
    why = fmt::format("run {}: status {} is none of ok, failed, diverged, lost", id,
                      status.substr(0, 20));
    return false;
  }
  for (std::size_t m = 0; m < names.size(); ++m) {
    const std::string& text = fields[first_metric + m];
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || std::isinf(value)) {
      why = fmt::format("run {}: {} is not a number (got {})", id, names[m], text.substr(0, 20));
      return false;
    }
  }
  return true;
}

// summary statistics of the finite values
nlohmann::ordered_json Stats(const std::vector<double>& v) {
  nlohmann::ordered_json j;
  j["n"] = std::count_if(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  if (j["n"] == 0) return j;
  for (const char* f : {"mean", "std", "median", "p95", "max"}) j[f] = AggregateValue(f, v);
  return j;
}

}  // namespace

double AggregateValue(const std::string& function, std::vector<double> values) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double x) { return !std::isfinite(x); }),
      values.end());
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double n = static_cast<double>(values.size());
  double mean = 0.0;
  for (double x : values) mean += x;
  mean /= n;
  const auto quantile = [&](double q) {
    const double pos = q * (n - 1.0);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
  };
  if (function == "mean") return mean;
  if (function == "std") {
    if (values.size() < 2) return 0.0;
    double ss = 0.0;
    for (double x : values) ss += (x - mean) * (x - mean);
    return std::sqrt(ss / (n - 1.0));
  }
  if (function == "median") return quantile(0.5);
  if (function == "p95") return quantile(0.95);
  if (function == "min") return values.front();
  if (function == "max") return values.back();
  return std::numeric_limits<double>::quiet_NaN();
}

ResultsColumnKind KindOfResultsColumn(std::string_view name) {
  for (const auto* columns : {&kLeadColumns, &kRunColumns}) {
    for (const auto& [column, kind] : *columns) {
      if (column == name) return kind;
    }
  }
  return FindMetric(name) != nullptr ? ResultsColumnKind::kMetric : ResultsColumnKind::kParameter;
}

std::string_view StudyOutcomeName(StudyOutcome outcome) {
  switch (outcome) {
    case StudyOutcome::kOk:
      return "ok";
    case StudyOutcome::kRunsFailed:
      return "runs_failed";
    case StudyOutcome::kBadInput:
      return "bad_input";
    case StudyOutcome::kCancelled:
      return "cancelled";
    case StudyOutcome::kWriteError:
      return "write_error";
  }
  return "?";
}

const std::vector<std::string>& SummaryMetrics() {
  static const std::vector<std::string> names = MetricsShownIn(kInSummary);
  return names;
}

namespace {

nlohmann::ordered_json IntervalJson(const Interval& i) {
  const auto number = [](double x) {
    return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
  };
  return {{"estimate", number(i.estimate)}, {"lo", number(i.lo)}, {"hi", number(i.hi)}};
}

nlohmann::ordered_json StatisticsJson(const BootstrapConfig& c) {
  return {{"level", c.level},
          {"resamples", c.resamples},
          {"method", c.method == BootstrapMethod::kBca ? "bca" : "percentile"},
          {"pairing", "by draw: the same base, sweep point and sample (the same seed)"},
          {"strata", "base and sweep point"}};
}

// a comparison's numbers, as summary.json and Python's compare_paired give them
nlohmann::ordered_json PairedJson(const PairedComparison& p) {
  const auto number = [](double x) {
    return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
  };
  return {{"draws", p.draws},
          {"pairs", p.pairs},
          {"strata", p.strata},
          {"a_not_ok", p.a_not_ok},
          {"b_not_ok", p.b_not_ok},
          {"undefined", p.undefined},
          {"a_mean", number(p.a_mean)},
          {"b_mean", number(p.b_mean)},
          {"mean_diff", IntervalJson(p.mean_diff)},
          {"median_diff", IntervalJson(p.median_diff)},
          {"iqm_diff", IntervalJson(p.iqm_diff)},
          {"p_better", IntervalJson(p.p_better)},
          {"effect_size", p.effect_size},
          {"verdict", std::string(VerdictName(p.verdict))},
          {"verdict_from", p.by_p_better ? "p_better" : "mean_diff"},
          {"pairs_to_settle", p.pairs_to_settle}};
}

nlohmann::ordered_json ComparisonsJson(const StudyComparisons& compared) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const ControllerComparison& c : compared.comparisons) {
    nlohmann::ordered_json j = {
        {"a", c.a}, {"b", c.b}, {"point", c.point.empty() ? "all" : c.point}, {"metric", c.metric}};
    const nlohmann::ordered_json fields = PairedJson(c.result);
    for (const auto& [key, value] : fields.items()) j[key] = value;
    list.push_back(std::move(j));
  }
  return list;
}

std::string ComparisonsMarkdown(const StudyComparisons& compared, const BootstrapConfig& c,
                                const std::vector<std::string>& shown) {
  std::string md = fmt::format(
      "## Paired comparisons\n\nA - B over the draws both met (same base, sweep point and "
      "sample), {:g} % {} bootstrap intervals ({} resamples, stratified by base and sweep "
      "point when each has two or more pairs, else pooled); lower is better. A verdict is "
      "`better` or `worse` only when the interval of the mean difference excludes zero, or, "
      "where a run is not ok or a value never reached, when P(A better)'s interval excludes "
      "one half (a run not ok ranks last).\n\n",
      100.0 * c.level, c.method == BootstrapMethod::kBca ? "BCa" : "percentile", c.resamples);
  md +=
      "| A vs B | point | metric | pairs | mean A - B [interval] | median A - B [interval] | "
      "P(A better) [interval] | d_z | verdict |\n|---|---|---|---|---|---|---|---|---|\n";
  const auto interval = [](const Interval& i) {
    if (!std::isfinite(i.estimate)) return std::string("-");
    return fmt::format("{:.4g} [{:.4g}, {:.4g}]", i.estimate, i.lo, i.hi);
  };
  for (const ControllerComparison& cc : compared.comparisons) {
    if (std::find(shown.begin(), shown.end(), cc.metric) == shown.end()) continue;
    const PairedComparison& p = cc.result;
    std::string verdict(VerdictName(p.verdict));
    if (p.verdict == Verdict::kInconclusive && p.pairs_to_settle > 0) {
      verdict += fmt::format(" (about {} pairs would settle it)", p.pairs_to_settle);
    }
    std::string pairs = fmt::format("{}", p.pairs);
    if (p.a_not_ok + p.b_not_ok > 0) {
      pairs += fmt::format(" ({} not ok: {} of A, {} of B)", p.draws - p.pairs - p.undefined,
                           p.a_not_ok, p.b_not_ok);
    }
    md += fmt::format("| {} vs {} | {} | {} | {} | {} | {} | {} | {:.2f} | {} |\n", cc.a, cc.b,
                      MarkdownCell(cc.point.empty() ? "all" : cc.point), cc.metric, pairs,
                      interval(p.mean_diff), interval(p.median_diff), interval(p.p_better),
                      p.effect_size, verdict);
  }
  return md;
}

// results.csv, summary.json and summary.md from every row (by id); the number of runs that
// failed or diverged, or nothing when a file could not be written
std::optional<int> Finish(const StudySpec& study, const std::filesystem::path& dir,
                          const std::map<int, std::string>& rows,
                          std::vector<std::string>& messages) {
  const std::string header = Header(study);
  std::string csv = header + "\n";
  for (const auto& [id, line] : rows) csv += line + "\n";
  if (std::string err = WriteFileAtomically(dir / "results.csv", csv); !err.empty()) {
    messages.push_back(err);
    return std::nullopt;
  }
  // groups: per controller, and per controller and sweep point
  const std::vector<std::string> columns = csv::SplitLineTexts(header);
  const std::vector<std::string> metrics = MetricNames();
  const std::size_t n_params = ParameterNames(study).size();
  const std::size_t n_sweep = study.sweeps.size();
  const std::size_t first_metric = 4 + n_params + 4;
  struct Group {
    std::string controller;
    std::vector<std::string> point;
    int runs = 0, ok = 0, flagged = 0;  // flagged: ok with a warning
    std::vector<std::vector<double>> values;
  };
  // groups in controller order, then in the sweep's own order of values
  auto value_index = [&](std::size_t axis, const std::string& v) {
    const auto& values = study.sweeps[axis].values;
    return static_cast<int>(std::find(values.begin(), values.end(), v) - values.begin());
  };
  auto controller_index = [&](const std::string& c) {
    const auto& list = study.controllers;
    return static_cast<int>(std::find(list.begin(), list.end(), c) - list.begin());
  };
  std::map<std::pair<int, std::vector<int>>, Group> groups;
  int failures = 0, flagged = 0;
  for (const auto& [id, line] : rows) {
    const std::vector<std::string> f = csv::SplitLineTexts(line);
    const std::string& controller = f[2];
    const bool ok = f[4 + n_params + 1] == "ok";
    failures += ok ? 0 : 1;
    flagged += ok && !f[4 + n_params + 3].empty() ? 1 : 0;
    std::vector<std::string> point(f.begin() + 4, f.begin() + 4 + static_cast<long>(n_sweep));
    std::vector<int> point_index;
    for (std::size_t i = 0; i < n_sweep; ++i) point_index.push_back(value_index(i, point[i]));
    const int c = controller_index(controller);
    std::vector<std::pair<std::pair<int, std::vector<int>>, std::vector<std::string>>> keys = {
        {{c, {}}, {}}};
    if (n_sweep > 0) keys.push_back({{c, point_index}, point});
    for (const auto& [key, values] : keys) {
      Group& g = groups[key];
      g.controller = controller;
      g.point = values;
      g.values.resize(metrics.size());
      ++g.runs;
      if (!ok) continue;
      ++g.ok;
      g.flagged += f[4 + n_params + 3].empty() ? 0 : 1;
      for (std::size_t m = 0; m < metrics.size(); ++m) {
        g.values[m].push_back(std::strtod(f[first_metric + m].c_str(), nullptr));
      }
    }
  }
  nlohmann::ordered_json summary;
  summary["study"] = study.name;
  summary["runs"] = rows.size();
  summary["failed"] = failures;
  summary["flagged"] = flagged;  // ok, with a warning
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  std::string md = fmt::format("# {}: {} runs, {} failed or diverged, {} ok with a warning\n\n",
                               MarkdownCell(study.name), rows.size(), failures, flagged);
  const std::vector<std::string>& shown = SummaryMetrics();
  md += "| controller | point | runs | success | ok with a warning |";
  for (const std::string& m : shown) md += fmt::format(" {} mean | std | median | p95 | max |", m);
  md += "\n|---|---|---|---|---|";
  for (std::size_t i = 0; i < shown.size(); ++i) md += "---|---|---|---|---|";
  md += "\n";
  for (const auto& [key, g] : groups) {
    nlohmann::ordered_json j;
    j["controller"] = g.controller;
    nlohmann::ordered_json point = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < g.point.size(); ++i) point[columns[4 + i]] = g.point[i];
    j["point"] = point;
    j["runs"] = g.runs;
    j["success_rate"] = g.runs ? static_cast<double>(g.ok) / g.runs : 0.0;
    j["flagged"] = g.flagged;
    j["clean_ok"] = g.ok - g.flagged;
    nlohmann::ordered_json ms;
    for (std::size_t m = 0; m < metrics.size(); ++m) ms[metrics[m]] = Stats(g.values[m]);
    j["metrics"] = ms;
    std::string where;
    for (std::size_t i = 0; i < g.point.size(); ++i) {
      where += fmt::format("{}{}={}", i ? ", " : "", columns[4 + i], g.point[i]);
    }
    md += fmt::format("| {} | {} | {} | {:.0f} % | {} |", MarkdownCell(g.controller),
                      MarkdownCell(where.empty() ? "all" : where), g.runs,
                      100.0 * j["success_rate"].get<double>(), g.flagged);
    for (const std::string& m : shown) {
      const auto& s = ms[m];
      if (!s.contains("mean")) {
        md += " - | - | - | - | - |";
        continue;
      }
      md += fmt::format(" {:.4g} | {:.3g} | {:.4g} | {:.4g} | {:.4g} |", s["mean"].get<double>(),
                        s["std"].get<double>(), s["median"].get<double>(), s["p95"].get<double>(),
                        s["max"].get<double>());
    }
    md += "\n";
    list.push_back(j);
  }
  summary["groups"] = list;
  // performance profiles: per summary metric, the share of each controller's runs at or under
  // each threshold (rliable's practice); a run not ok, or a value never reached, is under none
  if (!study.controllers.empty()) {
    nlohmann::ordered_json profiles = nlohmann::ordered_json::array();
    for (const std::string& metric : shown) {
      const std::size_t m = static_cast<std::size_t>(
          std::find(metrics.begin(), metrics.end(), metric) - metrics.begin());
      std::map<std::string, std::vector<double>> values;  // NaN: not ok or no value
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const auto& [id, line] : rows) {
        const std::vector<std::string> f = csv::SplitLineTexts(line);
        const bool ok = f[4 + n_params + 1] == "ok";
        const double v = ok ? std::strtod(f[first_metric + m].c_str(), nullptr) : NAN;
        values[f[2]].push_back(v);
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
      }
      if (!std::isfinite(lo)) continue;
      constexpr int kSteps = 20;
      nlohmann::ordered_json thresholds = nlohmann::ordered_json::array();
      for (int k = 0; k <= kSteps; ++k) {
        thresholds.push_back(k == kSteps ? hi : lo + (hi - lo) * k / kSteps);  // the worst, exactly
      }
      nlohmann::ordered_json shares = nlohmann::ordered_json::object();
      for (const std::string& c : study.controllers) {
        const auto& v = values[c];
        nlohmann::ordered_json share = nlohmann::ordered_json::array();
        for (const auto& t : thresholds) {
          const auto under = std::count_if(v.begin(), v.end(), [&](double x) {
            return std::isfinite(x) && x <= t.get<double>();
          });
          share.push_back(v.empty() ? 0.0
                                    : static_cast<double>(under) / static_cast<double>(v.size()));
        }
        shares[c] = share;
      }
      profiles.push_back(
          {{"metric", metric}, {"thresholds", thresholds}, {"share_at_or_under", shares}});
    }
    summary["profiles"] = profiles;
  }
  // paired comparisons between the controllers, over the draws every one of them met
  if (study.controllers.size() >= 2) {
    const StudyComparisons compared = CompareControllers(study, rows);
    summary["statistics"] = StatisticsJson(study.statistics);
    summary["comparisons"] = ComparisonsJson(compared);
    md += "\n" + ComparisonsMarkdown(compared, study.statistics, shown);
  }
  for (const auto& [name, text] :
       {std::pair<const char*, std::string>{"summary.json", summary.dump(2) + "\n"},
        {"summary.md", md}}) {
    if (std::string err = WriteFileAtomically(dir / name, text); !err.empty()) {
      messages.push_back(err);
      return std::nullopt;
    }
  }
  return failures;
}

}  // namespace

namespace {

// the study's outputs from every row, and the outcome they give
StudyResult Finished(const StudySpec& study, const std::filesystem::path& dir,
                     const std::map<int, std::string>& rows, StudyResult out) {
  const std::optional<int> failures = Finish(study, dir, rows, out.messages);
  if (!failures) {
    out.outcome = StudyOutcome::kWriteError;
    return out;
  }
  out.failed = *failures;
  out.outcome = *failures == 0 ? StudyOutcome::kOk : StudyOutcome::kRunsFailed;
  return out;
}

}  // namespace

std::vector<std::pair<std::string, double>> MetricValues(const RunMetrics& m) {
  std::vector<std::pair<std::string, double>> values;
  for (const MetricInfo& info : MetricTable()) values.emplace_back(info.name, info.get(m));
  return values;
}

std::vector<StudyDraw> StudyDraws(const StudySpec& study, const std::map<int, std::string>& rows) {
  const std::vector<std::string> metrics = MetricNames();
  const std::size_t n_params = ParameterNames(study).size();
  const std::size_t n_sweep = study.sweeps.size();
  const std::size_t first_metric = 4 + n_params + 4;
  // a draw: every field of a row but its id and controller (base, sample, parameters, seed)
  std::map<std::vector<std::string>, std::size_t> index;
  std::map<std::vector<std::string>, int> strata;  // base and sweep point
  std::vector<StudyDraw> draws;
  for (const auto& [id, line] : rows) {
    const std::vector<std::string> f = csv::SplitLineTexts(line);
    std::vector<std::string> draw = {f[1], f[3]};
    draw.insert(draw.end(), f.begin() + 4, f.begin() + static_cast<long>(4 + n_params + 1));
    std::vector<std::string> stratum = {f[1]};
    stratum.insert(stratum.end(), f.begin() + 4, f.begin() + static_cast<long>(4 + n_sweep));
    const int s = strata.emplace(stratum, static_cast<int>(strata.size())).first->second;
    const auto [at, added] = index.emplace(draw, draws.size());
    if (added) {
      std::string point;
      for (std::size_t i = 0; i < n_sweep; ++i) {
        point += fmt::format("{}{}={}", i ? ", " : "", study.sweeps[i].key, f[4 + i]);
      }
      draws.push_back(StudyDraw{s, point, {}});
    }
    StudyDraw::Run& run = draws[at->second].runs[f[2]];
    run.ok = f[4 + n_params + 1] == "ok";
    for (std::size_t m = 0; m < metrics.size(); ++m) {
      run.metrics[metrics[m]] = std::strtod(f[first_metric + m].c_str(), nullptr);
    }
  }
  return draws;
}

std::string PairedComparisonJson(const PairedComparison& comparison) {
  return PairedJson(comparison).dump();
}

StudyComparisons CompareControllers(const StudySpec& study,
                                    const std::map<int, std::string>& rows) {
  StudyComparisons out;
  const std::vector<std::string> metrics = MetricNames();
  const std::vector<StudyDraw> draws = StudyDraws(study, rows);
  // the sweep points in the order of their first draw
  std::vector<std::string> points;
  for (const StudyDraw& d : draws) {
    if (!d.point.empty() && std::find(points.begin(), points.end(), d.point) == points.end()) {
      points.push_back(d.point);
    }
  }
  const auto compare = [&](const std::string& a, const std::string& b, const std::string& metric,
                           const std::string& point) {
    std::vector<PairedDraw> paired;
    for (const StudyDraw& draw : draws) {
      if (!point.empty() && draw.point != point) continue;
      const auto ra = draw.runs.find(a), rb = draw.runs.find(b);
      if (ra == draw.runs.end() || rb == draw.runs.end()) continue;  // a shard's part
      paired.push_back({ra->second.metrics.at(metric), rb->second.metrics.at(metric), ra->second.ok,
                        rb->second.ok, draw.stratum});
    }
    BootstrapConfig config = study.statistics;
    config.seed = ComparisonSeed(study.seed, a, b, point.empty() ? metric : metric + "@" + point);
    out.comparisons.push_back({a, b, point, metric, ComparePaired(paired, config)});
  };
  for (std::size_t i = 0; i < study.controllers.size(); ++i) {
    for (std::size_t j = i + 1; j < study.controllers.size(); ++j) {
      for (const std::string& metric : metrics) {
        compare(study.controllers[i], study.controllers[j], metric, "");
      }
    }
  }
  for (const std::string& point : points) {
    for (std::size_t i = 0; i < study.controllers.size(); ++i) {
      for (std::size_t j = i + 1; j < study.controllers.size(); ++j) {
        for (const std::string& metric : SummaryMetrics()) {
          compare(study.controllers[i], study.controllers[j], metric, point);
        }
      }
    }
  }
  return out;
}

bool ReadRows(const StudySpec& study, const std::vector<RunSpec>& runs, std::string_view text,
              int shard_index, int shard_count, std::map<int, std::string>& rows,
              std::string& why) {
  if (text.empty()) return true;  // not even a header yet
  const std::string header = Header(study);
  bool ok = true;
  csv::ForEachLine(text, [&](int number, std::string_view line) {
    if (number == 1) {
      if (line != header) {
        why = "was written by another study (its header differs)";
        ok = false;
      }
      return ok;
    }
    int id = 0;
    if (!CheckRow(study, runs, std::string(line), shard_index, shard_count, id, why)) {
      why = fmt::format("line {}: {}", number, why);
      ok = false;
    } else if (!rows.emplace(id, std::string(line)).second) {
      why = fmt::format("line {}: run {} is there twice", number, id);
      ok = false;
    }
    return ok;
  });
  return ok;
}

StudyResult RunBatch(const StudySpec& study, const BatchOptions& options) {
  StudyResult out;
  const std::vector<RunSpec> all = EnumerateRuns(study);
  std::vector<const RunSpec*> mine;
  for (const RunSpec& r : all) {
    if (r.id % options.shard_count == options.shard_index) mine.push_back(&r);
  }
  out.runs = mine.size();
  const auto fail = [&](StudyOutcome outcome, std::string why) {
    out.outcome = outcome;
    out.messages.push_back(std::move(why));
    return out;
  };
  // every run is validated before anything is written
  std::vector<std::optional<Scenario>> scenarios(all.size());
  for (const RunSpec* r : mine) {
    LoadResult loaded = LoadScenario(study.bases[r->base], r->overrides);
    if (!loaded.scenario) {
      out.outcome = StudyOutcome::kBadInput;
      for (const ConfigError& e : loaded.errors) {
        out.messages.push_back(fmt::format("{}: run {} ({}): {}", study.file.string(), r->id,
                                           fmt::join(r->overrides, " "), e.Format()));
      }
      continue;
    }
    scenarios[r->id] = std::move(*loaded.scenario);
  }
  if (out.outcome == StudyOutcome::kBadInput) return out;

  FolderLock lock;
  std::string why;
  if (!lock.MakeAndTake(options.out_dir, "batch",
                        {"journal.csv", "fingerprint.txt", "results.csv", "summary.json",
                         "summary.md", "plots", "report.html"},
                        why)) {
    return fail(StudyOutcome::kBadInput, why);
  }
  Journal journal(
      [&](std::string_view text, std::map<int, std::string>& rows, std::string& reason) {
        return ReadRows(study, all, text, options.shard_index, options.shard_count, rows, reason);
      });
  // the journal is this study's only if what its runs depend on is the same (fingerprint.txt)
  const std::filesystem::path journal_file = options.out_dir / "journal.csv";
  const std::filesystem::path fingerprint_file = options.out_dir / "fingerprint.txt";
  const KeptFingerprint kept =
      KeepFingerprint(journal_file, fingerprint_file, StudyFingerprint(study), options.resume);
  if (kept.status == KeptFingerprint::Status::kDiffers) {
    return fail(StudyOutcome::kBadInput,
                NotThisStudys(fingerprint_file, kept.text) + "; choose another --out");
  }
  if (kept.status == KeptFingerprint::Status::kWriteError) {
    return fail(StudyOutcome::kWriteError, kept.text);
  }
  std::map<int, std::string> done;
  if (!journal.Open(journal_file, Header(study), options.resume, done, why)) {
    return fail(StudyOutcome::kBadInput, why);
  }
  std::vector<const RunSpec*> todo;
  for (const RunSpec* r : mine) {
    if (!done.count(r->id)) todo.push_back(r);
  }

  // the pool takes the next run until none is left or the caller cancels; the runs share the
  // paths they plan
  ReferenceCache references;
  std::mutex rows_mutex;
  bool write_error = false;
  BatchProgress progress;
  progress.total = todo.size();
  const auto started = std::chrono::steady_clock::now();
  const auto report = [&](bool last) {
    if (!options.progress) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    progress.eta_s =
        progress.finished > 0
            ? elapsed / progress.finished *
                  static_cast<double>(todo.size() - static_cast<std::size_t>(progress.finished))
            : 0.0;
    progress.last = last;
    options.progress(progress);
  };
  const PoolRun pool = ParallelFor(todo.size(), options.jobs, options.cancel, [&](std::size_t i) {
    const RunSpec& r = *todo[i];
    RunResult result;
    std::string status, reason;
    try {
      result = RunScenario(*scenarios[r.id], references);
      status = RunStatusName(result.status);
      reason = result.reason;
    } catch (const std::exception& e) {
      status = "failed";
      reason = fmt::format("exception: {}", e.what());
    }
    const bool ok = status == "ok";
    const std::string line =
        Row(study, r, status, reason, ok || !result.rows.empty() ? &result.metrics : nullptr,
            result.warnings);
    std::lock_guard<std::mutex> guard(rows_mutex);
    if (!journal.Append(line)) write_error = true;
    done.emplace(r.id, line);
    progress.failed += ok ? 0 : 1;
    ++progress.finished;
    report(false);
  });
  report(true);
  out.done = done.size();
  // fewer threads change nothing of the results, only the time they took
  if (pool.started < pool.asked) {
    out.messages.push_back(
        fmt::format("ran on {} of the {} threads -j asked for: the system "
                    "would start no more ({})",
                    pool.started, pool.asked, pool.why));
  }
  if (write_error) {
    return fail(StudyOutcome::kWriteError,
                fmt::format("cannot append to {}", (options.out_dir / "journal.csv").string()));
  }
  if (options.cancel != nullptr && options.cancel->load()) {
    return fail(StudyOutcome::kCancelled,
                fmt::format("interrupted; {} of {} runs are in {} (continue with --resume)",
                            done.size(), mine.size(), (options.out_dir / "journal.csv").string()));
  }
  return Finished(study, options.out_dir, done, out);
}

StudyResult MergeShards(const StudySpec& study, const std::filesystem::path& out_dir,
                        const std::vector<std::filesystem::path>& shard_dirs) {
  StudyResult out;
  const auto bad = [&](std::string why) {
    out.outcome = StudyOutcome::kBadInput;
    out.messages.push_back(std::move(why));
    return out;
  };
  const std::string header = Header(study);
  const std::vector<RunSpec> runs = EnumerateRuns(study);
  std::map<int, std::string> rows;
  const std::string fingerprint = StudyFingerprint(study);
  for (const std::filesystem::path& dir : shard_dirs) {
    std::ifstream in(dir / "results.csv", std::ios::binary);
    if (!in) return bad(fmt::format("no results.csv in {}", dir.string()));
    // a shard says what its runs depended on (batch writes it first): it must be what this
    // study's do; a shard that does not say (one written before fingerprints) is not merged
    const std::filesystem::path f = dir / "fingerprint.txt";
    if (!std::filesystem::exists(f)) {
      return bad(
          fmt::format("{}: missing: the shard does not say what its runs depended on "
                      "(written before fingerprints, or not by batch); run it again",
                      f.string()));
    }
    if (const std::string differs = FingerprintDiffers(f, fingerprint); !differs.empty()) {
      return bad(NotThisStudys(f, differs));
    }
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::string why;
    std::map<int, std::string> shard;
    if (!ReadRows(study, runs, text, 0, 1, shard, why)) {
      return bad(fmt::format("{}: {}", (dir / "results.csv").string(), why));
    }
    for (auto& [id, line] : shard) {
      if (!rows.emplace(id, std::move(line)).second) {
        return bad(fmt::format("run {} is in more than one shard", id));
      }
    }
  }
  const std::size_t total = runs.size();
  for (std::size_t id = 0; id < total; ++id) {
    if (!rows.count(static_cast<int>(id))) {
      return bad(fmt::format("run {} is missing", id));
    }
  }
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  // as an unsharded run
  out.runs = out.done = rows.size();
  return Finished(study, out_dir, rows, out);
}

}  // namespace twistbench
