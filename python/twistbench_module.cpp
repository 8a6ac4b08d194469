/// `import twistbench`: the library as a Python module (docs/python.md). Loading, one run, a
/// study's batch and a comparison, with the same validation, the same columns and metric names
/// and the same files as the CLI. C++ runs without the GIL; a batch or a comparison stops
/// cleanly on Ctrl-C (KeyboardInterrupt) through its cancel flag.

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "controller/metrics.hpp"
#include "sim/identify/identify.hpp"
#include "sim/io/atomic_file.hpp"
#include "sim/io/csv.hpp"
#include "sim/io/escape.hpp"
#include "sim/loader/scenario_loader.hpp"
#include "sim/loader/yaml_tree.hpp"
#include "sim/outputs/report.hpp"
#include "sim/run/recorder.hpp"
#include "sim/run/runner.hpp"
#include "sim/study/batch.hpp"
#include "sim/study/compare.hpp"
#include "sim/study/study.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;
namespace tb = twistbench;

namespace {

// twistbench.ScenarioError, made at import (a ValueError with .errors and .file)
PyObject* g_scenario_error = nullptr;

// raises ScenarioError: args[0] every line joined by newlines, .errors the lines
[[noreturn]] void RaiseConfigErrors(const std::vector<tb::ConfigError>& errors,
                                    const std::string& file) {
  std::vector<std::string> lines;
  for (const tb::ConfigError& e : errors) lines.push_back(e.Format());
  py::object type = py::reinterpret_borrow<py::object>(g_scenario_error);
  py::object exc = type(py::str(fmt::format("{}", fmt::join(lines, "\n"))));
  exc.attr("errors") = py::cast(lines);
  exc.attr("file") = py::str(file);
  PyErr_SetObject(g_scenario_error, exc.ptr());
  throw py::error_already_set();
}

// a Python str as UTF-8: a lone surrogate or a NUL byte (which a path or a C string would cut
// short) is refused, naming `what`, instead of being cut or failing to cast
std::string Text(const py::handle& value, std::string_view what) {
  if (!py::isinstance<py::str>(value)) {
    throw py::type_error(
        fmt::format("{}: expected a str (got {})", what,
                    py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>()));
  }
  Py_ssize_t size = 0;
  const char* data = PyUnicode_AsUTF8AndSize(value.ptr(), &size);
  if (data == nullptr) {
    PyErr_Clear();
    throw py::value_error(
        fmt::format("{}: not valid text (a lone surrogate cannot be written as UTF-8)", what));
  }
  std::string text(data, static_cast<std::size_t>(size));
  if (const auto problem = tb::TextProblem(text)) {
    throw py::value_error(fmt::format("{}: {}", what, *problem));
  }
  return text;
}

// a path argument: str or os.PathLike (bytes paths decoded as the file system does)
fs::path ToPath(const py::handle& value, std::string_view what) {
  const py::module_ os = py::module_::import("os");
  return fs::path(Text(os.attr("fsdecode")(os.attr("fspath")(value)), what));
}

// one override value as --set writes it: a single value (bool, int, float, str)
std::string OverrideItem(const py::handle& key, const py::handle& value) {
  const std::string path = Text(key, "overrides: a key");
  tb::yaml_read::OverrideScalar scalar;
  using Kind = tb::yaml_read::OverrideScalar::Kind;
  if (py::isinstance<py::bool_>(value)) {
    scalar.kind = Kind::kBool;
    scalar.flag = value.cast<bool>();
  } else if (py::isinstance<py::int_>(value)) {
    scalar.kind = Kind::kInteger;
    scalar.text = py::str(value).cast<std::string>();
  } else if (py::isinstance<py::float_>(value)) {
    scalar.kind = Kind::kReal;
    scalar.real = value.cast<double>();
  } else if (py::isinstance<py::str>(value)) {
    scalar.kind = Kind::kText;
    scalar.text = Text(value, fmt::format("overrides[{}]", path));
  } else {
    throw py::type_error(fmt::format(
        "overrides[{}]: a single value (bool, int, float or str), as --set takes, not a {}; "
        "set a list item by item ({}[0])",
        path, py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>(), path));
  }
  std::string why;
  auto text = tb::yaml_read::OverrideFromValue(path, scalar, why);
  if (!text) throw py::value_error(fmt::format("overrides: {}", why));
  return std::move(*text);
}

// overrides: None, {"key.path": value}, or ["key.path=value", ...]
std::vector<std::string> ToOverrides(const py::handle& overrides) {
  std::vector<std::string> out;
  if (overrides.is_none()) return out;
  if (py::isinstance<py::dict>(overrides)) {
    for (const auto& [key, value] : overrides.cast<py::dict>()) {
      out.push_back(OverrideItem(key, value));
    }
    return out;
  }
  if (py::isinstance<py::str>(overrides)) {
    throw py::type_error("overrides: a dict or a list of \"key=value\" strings, not a str");
  }
  for (const py::handle& item : overrides) out.push_back(Text(item, "overrides: an item"));
  return out;
}

/// A loaded, valid scenario (twistbench.Scenario).
struct PyScenario {
  tb::Scenario scenario;
  std::string effective_yaml;          ///< the scenario after overrides, as scenario.yaml has it
  fs::path file;                       ///< as the caller named it
  std::vector<std::string> overrides;  ///< "key=value", as applied
};

PyScenario Load(const fs::path& file, const std::vector<std::string>& overrides) {
  tb::LoadResult loaded = tb::LoadScenario(file, overrides);
  if (!loaded.errors.empty()) RaiseConfigErrors(loaded.errors, file.string());
  return PyScenario{std::move(*loaded.scenario), std::move(loaded.effective_yaml), file, overrides};
}

/// One finished run (twistbench.Result).
struct PyResult {
  std::shared_ptr<const PyScenario> scenario;
  std::shared_ptr<const tb::RunResult> run;
  py::dict log;  ///< column name -> numpy array (active_disturbances: list of str)
  std::optional<fs::path> out;
};

py::dict MakeLog(const tb::RunResult& run) {
  py::dict log;
  const auto n = static_cast<py::ssize_t>(run.rows.size());
  for (const tb::LogColumn& column : tb::LogColumns()) {
    if (column.get == nullptr) {
      // the text column, as log.csv writes it: indices joined by +
      py::list texts;
      for (const tb::LogRow& row : run.rows)
        texts.append(fmt::format("{}", fmt::join(row.active, "+")));
      log[column.name] = texts;
      continue;
    }
    py::array_t<double> values(n);
    auto view = values.mutable_unchecked<1>();
    for (py::ssize_t i = 0; i < n; ++i) view(i) = column.get(run.rows[static_cast<std::size_t>(i)]);
    log[column.name] = values;
  }
  return log;
}

py::dict MetricsDict(const tb::RunMetrics& metrics, bool errors_only) {
  py::dict out;
  for (const tb::MetricInfo& info : tb::MetricTable()) {
    if (!errors_only || info.of_errors) out[info.name] = info.get(metrics);
  }
  return out;
}

// runs `work` on a thread of its own without the GIL while this thread watches for Python's
// signals (Ctrl-C) and for an exception left in `py_error` by a callback: either sets `cancel`
// and is raised once `work` has returned
class Interruptible {
 public:
  std::atomic<bool> cancel{false};

  // called with the GIL held (a callback): keeps the first Python exception and cancels
  void Fail(py::error_already_set&& error) {
    if (!py_error_) py_error_.emplace(std::move(error));
    cancel = true;
  }

  void Run(const std::function<void()>& work) {
    std::exception_ptr cpp_error;
    {
      py::gil_scoped_release release;
      std::mutex mutex;
      std::condition_variable finished_cv;
      bool finished = false;
      std::thread worker([&] {
        try {
          work();
        } catch (...) {
          cpp_error = std::current_exception();
        }
        std::lock_guard<std::mutex> guard(mutex);
        finished = true;
        finished_cv.notify_all();
      });
      std::unique_lock<std::mutex> lock(mutex);
      while (!finished) {
        finished_cv.wait_for(lock, std::chrono::milliseconds(50));
        if (finished) break;
        lock.unlock();
        {
          // the signal handlers run on the main thread only, and only here while C++ runs
          py::gil_scoped_acquire acquire;
          if (!py_error_ && PyErr_CheckSignals() != 0) Fail(py::error_already_set());
        }
        lock.lock();
      }
      lock.unlock();
      worker.join();
    }
    if (py_error_) {
      py::error_already_set error = std::move(*py_error_);
      py_error_.reset();
      throw error;
    }
    if (cpp_error) std::rethrow_exception(cpp_error);
  }

 private:
  std::optional<py::error_already_set> py_error_;  // touched with the GIL held only
};

// the fields of results.csv: numbers as int or float, empty numbers as NaN, the rest as str
py::object Field(const std::string& text, bool integer) {
  if (integer) {
    unsigned long long u = 0;
    auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), u);
    if (ec == std::errc() && p == text.data() + text.size() && !text.empty()) return py::int_(u);
    long long i = 0;
    auto [q, ec2] = std::from_chars(text.data(), text.data() + text.size(), i);
    if (ec2 == std::errc() && q == text.data() + text.size() && !text.empty()) return py::int_(i);
  }
  double x = 0.0;
  auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (ec == std::errc() && p == text.data() + text.size() && !text.empty()) return py::float_(x);
  return py::str(text);
}

// results.csv as {"columns": {name: [values]}, "rows": [{name: value}]}
std::pair<py::dict, py::list> ReadResults(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const std::string all = text.str();
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> lines;
  tb::csv::ForEachLine(all, [&](int number, std::string_view line) {
    if (line.empty()) return true;
    if (number == 1) {
      header = tb::csv::SplitLineTexts(line);
    } else {
      lines.push_back(tb::csv::SplitLineTexts(line));
    }
    return true;
  });
  py::dict columns;
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string& name = header[c];
    // the kind the study library gives the column; a parameter is numeric when its values are
    const tb::ResultsColumnKind kind = tb::KindOfResultsColumn(name);
    const bool is_text = kind == tb::ResultsColumnKind::kText;
    const bool is_int = kind == tb::ResultsColumnKind::kInteger;
    // a column is numeric when every non-empty field of it is a number
    bool numeric = !is_text;
    for (const auto& fields : lines) {
      if (!numeric) break;
      const std::string& f = c < fields.size() ? fields[c] : std::string();
      if (!f.empty() && py::isinstance<py::str>(Field(f, is_int))) numeric = false;
    }
    py::list values;
    for (const auto& fields : lines) {
      const std::string f = c < fields.size() ? fields[c] : std::string();
      if (!numeric) {
        values.append(py::str(f));
      } else if (f.empty()) {
        values.append(py::float_(std::nan("")));
      } else {
        values.append(Field(f, is_int));
      }
    }
    columns[py::str(name)] = values;
  }
  py::list rows;
  for (std::size_t r = 0; r < lines.size(); ++r) {
    py::dict row;
    for (const auto& [name, values] : columns) row[name] = values.cast<py::list>()[r];
    rows.append(row);
  }
  return {columns, rows};
}

/// A finished batch (twistbench.BatchResult).
struct PyBatchResult {
  std::string study;
  std::string outcome;
  std::vector<std::string> messages;
  std::size_t runs = 0, done = 0;
  int failed = 0;
  fs::path out;
  py::dict columns;
  py::list rows;
  py::object summary;    // summary.json, parsed
  py::list comparisons;  // summary.json's paired comparisons
};

// twistbench.identify: a Result's rows, a run folder or a log.csv
py::dict IdentifyRun(const py::object& run, double holdout) {
  tb::identify::Samples samples;
  std::string name, why;
  if (py::isinstance<PyResult>(run)) {
    const PyResult& r = run.cast<const PyResult&>();
    for (const tb::LogRow& row : r.run->rows) {
      samples.t_s.push_back(row.t_s);
      samples.v_cmd_mps.push_back(row.control.command.v_mps);
      samples.w_cmd_radps.push_back(row.control.command.w_radps);
      samples.v_mps.push_back(row.robot_twist.v_mps);
      samples.w_radps.push_back(row.robot_twist.w_radps);
    }
    name = r.scenario->scenario.name;
  } else {
    fs::path path = ToPath(run, "run");
    if (fs::is_directory(path)) path /= "log.csv";
    const auto read = tb::identify::ReadSamples(path, why);
    if (!read) throw py::value_error(why);
    samples = *read;
    name = path.string();
  }
  tb::identify::Options options;
  options.holdout = holdout;
  std::optional<tb::identify::Fit> fit;
  {
    py::gil_scoped_release release;
    fit = tb::identify::Identify(samples, options, why);
  }
  if (!fit) throw py::value_error(name + ": " + why);
  py::dict d = py::module_::import("json").attr("loads")(tb::identify::FitJson(*fit, name));
  d["v_pred_mps"] = fit->v_pred_mps;
  d["w_pred_radps"] = fit->w_pred_radps;
  return d;
}

// an interval as a dict
py::dict IntervalDict(const tb::Interval& i) {
  py::dict d;
  d["estimate"] = i.estimate;
  d["lo"] = i.lo;
  d["hi"] = i.hi;
  return d;
}

// twistbench.compare_paired: the study's paired statistics over any paired values
py::dict ComparePairedValues(const std::vector<double>& a, const std::vector<double>& b,
                             const py::object& strata, const py::object& a_ok,
                             const py::object& b_ok, double level, int resamples,
                             const std::string& method, std::uint64_t seed) {
  if (a.size() != b.size()) throw py::value_error("a and b must have the same length");
  if (a.size() > tb::kMaxStudyRuns) {
    throw py::value_error(fmt::format("a and b may have at most {} values each (got {})",
                                      tb::kMaxStudyRuns, a.size()));
  }
  const auto optional_list = [&](const py::object& o, const char* name, auto fallback) {
    using T = decltype(fallback);
    std::vector<T> v(a.size(), fallback);
    if (!o.is_none()) {
      try {
        v = o.cast<std::vector<T>>();
      } catch (const py::cast_error&) {
        throw py::type_error(fmt::format("{} must be a list of {}", name,
                                         std::is_same_v<T, bool> ? "bools" : "integers"));
      }
      if (v.size() != a.size()) {
        throw py::value_error(fmt::format("{} must have the length of a ({})", name, a.size()));
      }
    }
    return v;
  };
  const std::vector<int> s = optional_list(strata, "strata", 0);
  const std::vector<bool> oka = optional_list(a_ok, "a_ok", true);
  const std::vector<bool> okb = optional_list(b_ok, "b_ok", true);
  if (!(level > 0.5 && level < 1.0)) throw py::value_error("level must be in (0.5, 1)");
  if (resamples < 200 || resamples > 1000000) {
    throw py::value_error("resamples must be from 200 to 1000000");
  }
  if (method != "bca" && method != "percentile") {
    throw py::value_error("method must be bca or percentile");
  }
  std::vector<tb::PairedDraw> draws;
  for (std::size_t i = 0; i < a.size(); ++i) draws.push_back({a[i], b[i], oka[i], okb[i], s[i]});
  tb::BootstrapConfig c;
  c.level = level;
  c.resamples = resamples;
  c.method = method == "bca" ? tb::BootstrapMethod::kBca : tb::BootstrapMethod::kPercentile;
  c.seed = seed;
  // the fields of summary.json's comparisons, from the one place that names them
  py::dict d = py::module_::import("json").attr("loads")(
      tb::PairedComparisonJson(tb::ComparePaired(draws, c)));
  d["level"] = level;
  return d;
}

// jobs as batch and compare take it: 0 for every core, else that many workers
int CheckJobs(int jobs) {
  if (jobs < 0)
    throw py::value_error(fmt::format("jobs must be 0 (every core) or more (got {})", jobs));
  return jobs;
}

PyResult Run(const py::object& scenario_or_path, const py::object& overrides,
             const py::object& out) {
  std::shared_ptr<PyScenario> scenario;
  const std::vector<std::string> extra = ToOverrides(overrides);
  if (py::isinstance<PyScenario>(scenario_or_path)) {
    const PyScenario& given = scenario_or_path.cast<const PyScenario&>();
    if (extra.empty()) {
      scenario = std::make_shared<PyScenario>(given);
    } else {
      std::vector<std::string> all = given.overrides;
      all.insert(all.end(), extra.begin(), extra.end());
      scenario = std::make_shared<PyScenario>(Load(given.file, all));
    }
  } else {
    scenario = std::make_shared<PyScenario>(Load(ToPath(scenario_or_path, "scenario"), extra));
  }
  std::optional<fs::path> dir;
  if (!out.is_none()) {
    dir = ToPath(out, "out");
    // the folder is replaced as a whole: refuse one that is not a run's, or that cannot be
    // written, before running
    if (std::string why = tb::CheckWritableFolder(*dir, tb::RunFolderEntries()); !why.empty()) {
      throw py::value_error(fmt::format("out: {}", why));
    }
  }
  auto run = std::make_shared<tb::RunResult>();
  std::string write_error;
  {
    py::gil_scoped_release release;
    // the loop does not throw; building it may: a failed run, as the CLI records it
    try {
      *run = tb::RunScenario(scenario->scenario);
    } catch (const std::exception& e) {
      run->status = tb::RunStatus::kFailed;
      run->reason = fmt::format("exception: {}", e.what());
    }
    if (dir)
      write_error = tb::WriteRunOutputs(*dir, scenario->scenario, scenario->effective_yaml, *run);
  }
  if (!write_error.empty()) {
    PyErr_SetString(PyExc_OSError, write_error.c_str());
    throw py::error_already_set();
  }
  PyResult result{scenario, run, MakeLog(*run), dir};
  return result;
}

PyBatchResult Batch(const py::object& study_path, int jobs, const py::object& out,
                    const py::object& progress, bool resume) {
  const fs::path file = ToPath(study_path, "study");
  tb::StudyLoadResult loaded = tb::LoadStudy(file);
  if (!loaded.study) RaiseConfigErrors(loaded.errors, file.string());
  const tb::StudySpec& study = *loaded.study;
  tb::BatchOptions options;
  options.jobs = CheckJobs(jobs);
  options.resume = resume;
  options.out_dir = out.is_none() ? fs::path("runs") / "studies" / study.name : ToPath(out, "out");
  Interruptible watch;
  options.cancel = &watch.cancel;
  if (!progress.is_none()) {
    options.progress = [&](const tb::BatchProgress& p) {
      py::gil_scoped_acquire acquire;
      if (watch.cancel) return;
      try {
        py::dict info;
        info["finished"] = p.finished;
        info["failed"] = p.failed;
        info["total"] = p.total;
        info["eta_s"] = p.eta_s;
        info["last"] = p.last;
        progress(info);
      } catch (py::error_already_set& e) {
        watch.Fail(std::move(e));
      }
    };
  }
  tb::StudyResult result;
  try {
    watch.Run([&] { result = tb::RunBatch(study, options); });
  } catch (py::error_already_set& e) {
    // Ctrl-C: the KeyboardInterrupt says what the CLI says (what is kept, how to resume)
    if (!e.matches(PyExc_KeyboardInterrupt) || result.outcome != tb::StudyOutcome::kCancelled)
      throw;
    const std::string text = fmt::format("{}", fmt::join(result.messages, "\n"));
    PyErr_SetString(PyExc_KeyboardInterrupt, text.c_str());
    throw py::error_already_set();
  }
  PyBatchResult r;
  r.study = study.name;
  r.outcome = std::string(tb::StudyOutcomeName(result.outcome));
  r.messages = result.messages;
  r.runs = result.runs;
  r.done = result.done;
  r.failed = result.failed;
  r.out = options.out_dir;
  const std::string joined = fmt::format("{}", fmt::join(result.messages, "\n"));
  if (result.outcome == tb::StudyOutcome::kBadInput) throw py::value_error(joined);
  if (result.outcome == tb::StudyOutcome::kWriteError) {
    PyErr_SetString(PyExc_OSError, joined.c_str());
    throw py::error_already_set();
  }
  if (result.outcome == tb::StudyOutcome::kCancelled) {
    // cancelled by nobody but us: only a signal or a callback's exception sets the flag
    PyErr_SetString(PyExc_KeyboardInterrupt, joined.c_str());
    throw py::error_already_set();
  }
  std::tie(r.columns, r.rows) = ReadResults(options.out_dir / "results.csv");
  {
    std::ifstream in(options.out_dir / "summary.json", std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    r.summary = py::module_::import("json").attr("loads")(text.str());
    if (r.summary.contains("comparisons")) r.comparisons = r.summary["comparisons"];
  }
  return r;
}

py::dict Compare(const py::object& suite_path, const py::object& out, int jobs) {
  CheckJobs(jobs);
  const fs::path file = ToPath(suite_path, "suite");
  tb::CompareLoadResult loaded = tb::LoadCompareSuite(file);
  if (!loaded.suite) RaiseConfigErrors(loaded.errors, file.string());
  const fs::path dir =
      out.is_none() ? fs::path("runs") / "compare" / loaded.suite->name : ToPath(out, "out");
  Interruptible watch;
  tb::CompareResult result;
  watch.Run([&] { result = tb::RunCompare(*loaded.suite, dir, jobs, &watch.cancel); });
  const std::string joined = fmt::format("{}", fmt::join(result.messages, "\n"));
  if (result.outcome == tb::StudyOutcome::kCancelled) {
    PyErr_SetString(PyExc_KeyboardInterrupt, joined.c_str());
    throw py::error_already_set();
  }
  if (result.outcome == tb::StudyOutcome::kBadInput) throw py::value_error(joined);
  if (result.outcome == tb::StudyOutcome::kWriteError) {
    PyErr_SetString(PyExc_OSError, joined.c_str());
    throw py::error_already_set();
  }
  const tb::CompareReport& report = result.report;
  py::list scenarios, checks;
  for (const tb::CompareScenarioResult& s : report.scenarios) {
    py::list runs, scenario_checks;
    for (const tb::CompareRun& run : s.runs) {
      py::dict d;
      d["controller"] = run.controller;
      d["status"] = tb::RunStatusName(run.status);
      d["reason"] = run.reason;
      d["wall_time_s"] = run.wall_time_s;
      runs.append(d);
    }
    for (const tb::CompareCheckResult& c : s.checks) {
      py::dict d;
      d["scenario"] = s.name;
      d["check"] = c.text;
      d["op"] = c.op;
      d["lhs"] = c.lhs;
      d["rhs"] = c.rhs;
      d["passed"] = c.pass;
      d["metrics"] = c.metrics;
      d["not_ok"] = c.not_ok;
      scenario_checks.append(d);
      checks.append(d);
    }
    py::dict d;
    d["name"] = s.name;
    d["runs"] = runs;
    d["metrics"] = s.metrics;
    d["checks"] = scenario_checks;
    scenarios.append(d);
  }
  py::dict verdict;
  verdict["suite"] = report.suite;
  verdict["passed"] = result.outcome == tb::StudyOutcome::kOk;
  verdict["outcome"] = std::string(tb::StudyOutcomeName(result.outcome));
  verdict["controllers"] = report.controllers;
  verdict["scenarios"] = scenarios;
  verdict["checks"] = checks;
  // the distribution checks over the study's draws (None without a study)
  if (!report.draws.study.empty()) {
    py::list dist;
    for (const tb::CompareDistributionResult& c : report.draws.checks) {
      py::dict d;
      d["check"] = c.text;
      d["op"] = c.op;
      d["draws"] = c.draws;
      d["used"] = c.used;
      d["strata"] = c.strata;
      d["interval"] = IntervalDict(c.interval);
      d["threshold"] = c.threshold;
      d["passed"] = c.pass;
      d["why"] = c.why;
      dist.append(d);
    }
    py::dict draws;
    draws["study"] = report.draws.study;
    draws["runs"] = report.draws.runs;
    draws["not_ok"] = report.draws.not_ok;
    draws["level"] = report.draws.level;
    draws["checks"] = dist;
    verdict["draws"] = draws;
  } else {
    verdict["draws"] = py::none();
  }
  verdict["markdown"] = result.markdown;
  verdict["messages"] = result.messages;
  verdict["out"] = dir;
  verdict["wall_time_s"] = report.wall_time_s;
  return verdict;
}

// The command of a step: a law of the command kind whose output the caller sets each period
class ActionLaw final : public tb::ControlLaw {
 public:
  tb::LawOutputKind output_kind() const override { return tb::LawOutputKind::kCommand; }
  tb::LawOutput Evaluate(const tb::LawInput& /*in*/) override {
    return tb::LawOutput{.value = {command_.v_mps, command_.w_radps}, .sigma = {}};
  }
  void Set(const tb::Twist2& command) { command_ = command; }

 private:
  tb::Twist2 command_;
};

py::tuple Pair(double a, double b) { return py::make_tuple(a, b); }
py::tuple PoseTuple(const tb::Pose2& p) { return py::make_tuple(p.x_m, p.y_m, p.theta_rad); }

/// A scenario as an episode, one control period a step, in Gymnasium's conventions
/// (twistbench.Env): the action replaces the controller's law; the firmware, the disturbances
/// and the limits act as in a run, and the episode's result is the run's.
class PyEnv {
 public:
  PyEnv(const py::object& scenario_or_path, const py::object& overrides, std::string action)
      : action_kind_(std::move(action)) {
    if (action_kind_ != "twist" && action_kind_ != "wheels") {
      throw py::value_error(
          fmt::format("action must be \"twist\" (v, w) or \"wheels\" (omega_R, omega_L) "
                      "(got \"{}\")",
                      action_kind_));
    }
    const std::vector<std::string> extra = ToOverrides(overrides);
    if (py::isinstance<PyScenario>(scenario_or_path)) {
      const PyScenario& given = scenario_or_path.cast<const PyScenario&>();
      std::vector<std::string> all = given.overrides;
      all.insert(all.end(), extra.begin(), extra.end());
      scenario_ = std::make_shared<PyScenario>(Load(given.file, all));
    } else {
      scenario_ = std::make_shared<PyScenario>(Load(ToPath(scenario_or_path, "scenario"), extra));
    }
    if (scenario_->scenario.feedback == tb::FeedbackSource::kNone) {
      throw py::value_error(
          "controller.feedback is none (open loop): the reference drives the robot, not the "
          "actions");
    }
  }

  // (observation, info)
  py::tuple Reset(const py::object& seed) {
    const std::uint64_t episode_seed =
        seed.is_none() ? scenario_->scenario.seed : seed.cast<std::uint64_t>();
    // the last episode's loop, then its robot (the wrappers before the backend they hold), then
    // what they read
    loop_.reset();
    action_ = nullptr;
    backend_.disturbed.reset();
    backend_.firmware.reset();
    backend_ = tb::Backend{};
    reference_.reset();
    finished_.reset();
    episode_ = std::make_unique<tb::Scenario>(scenario_->scenario);
    episode_->seed = episode_seed;
    reference_ = tb::MakeReference(episode_->reference);
    backend_ = tb::MakeBackend(*episode_);
    auto law = std::make_unique<ActionLaw>();
    action_ = law.get();
    loop_ = std::make_unique<tb::ClosedLoop>(*episode_, *reference_, *backend_.robot,
                                             backend_.plant, std::move(law));
    if (!loop_->Start() || !loop_->Observe()) {
      const std::string why = loop_->reason();
      End();
      throw std::runtime_error(fmt::format("the episode cannot start: {}", why));
    }
    last_observation_ = Observation();
    return py::make_tuple(last_observation_, Info());
  }

  // (observation, reward, terminated, truncated, info)
  py::tuple Step(const py::object& action) {
    if (loop_ == nullptr) throw std::runtime_error("reset() first");
    if (finished_) throw std::runtime_error("the episode is over: reset() starts another");
    const auto pair = action.cast<std::vector<double>>();
    if (pair.size() != 2) {
      throw py::value_error(fmt::format("an action is two numbers (got {})", pair.size()));
    }
    const tb::Twist2 command =
        action_kind_ == "twist"
            ? tb::Twist2{pair[0], pair[1]}
            : tb::TwistFromWheelSpeeds({pair[0], pair[1]}, episode_->robot.model.geometry);
    action_->Set(command);
    // the period's row (its command, its checks, its write), then the next period's sensors
    const bool going = loop_->Act() && loop_->Observe();
    if (going) last_observation_ = Observation();
    const py::dict info = Info();
    bool terminated = false, truncated = false;
    if (!going) {
      terminated = loop_->status() != tb::RunStatus::kOk;
      truncated = !terminated;
      End();
    }
    return py::make_tuple(last_observation_, 0.0, terminated, truncated, info);
  }

  // the episode's log and metrics, as `run` gives them
  PyResult Result() const {
    if (!finished_) throw std::runtime_error("the episode is not over");
    auto run = std::make_shared<tb::RunResult>(*finished_);
    auto scenario = std::make_shared<PyScenario>(*scenario_);
    scenario->scenario = *episode_;
    return PyResult{scenario, run, MakeLog(*run), std::nullopt};
  }

  std::shared_ptr<PyScenario> scenario() const { return scenario_; }
  const std::string& action_kind() const { return action_kind_; }

 private:
  void End() { finished_ = loop_->Finish(); }

  // what the robot's sensors and odometry give at t_k, and the reference
  py::dict Observation() const {
    const tb::SensorState& s = loop_->sensors();
    const tb::LogRow& row = loop_->row();
    py::dict obs;
    obs["t_s"] = row.t_s;
    obs["odometry"] = PoseTuple(row.odometry_pose);
    obs["encoder_ticks"] = py::make_tuple(s.encoder_ticks[0], s.encoder_ticks[1]);
    obs["wheel_speeds_radps"] = Pair(s.wheel_speeds.right_radps, s.wheel_speeds.left_radps);
    obs["gyro_radps"] = s.gyro_z_radps;
    obs["gyro_angle_rad"] = s.gyro_angle_rad;
    if (s.has_reported_pose) obs["reported_pose"] = PoseTuple(s.reported_pose);
    obs["reference"] =
        py::make_tuple(row.reference.pose.x_m, row.reference.pose.y_m, row.reference.pose.theta_rad,
                       row.reference.v_mps, row.reference.w_radps);
    obs["feedback"] = PoseTuple(row.feedback_pose);
    return obs;
  }

  // what is true but not observed: the pose, the errors, the status
  py::dict Info() const {
    const tb::LogRow& row = loop_->row();
    py::dict info;
    info["t_s"] = row.t_s;
    info["true_pose"] = PoseTuple(row.true_pose);
    info["Lh_e_m"] = row.true_error.e(0);
    info["phi_e_rad"] = row.true_error.e(1);
    info["status"] = tb::RunStatusName(loop_->status());
    info["reason"] = loop_->reason();
    return info;
  }

  std::string action_kind_;
  std::shared_ptr<PyScenario> scenario_;
  std::unique_ptr<tb::Scenario> episode_;  // the scenario with the reset's seed
  std::unique_ptr<tb::Reference> reference_;
  tb::Backend backend_;
  ActionLaw* action_ = nullptr;  // the loop's controller's
  std::unique_ptr<tb::ClosedLoop> loop_;
  std::optional<tb::RunResult> finished_;
  py::dict last_observation_;
};

}  // namespace

PYBIND11_MODULE(twistbench, m) {
  m.doc() =
      "twistbench: Pioneer 3-DX trajectory tracking (STSMC, SMC, ...) as a library: "
      "load_scenario, run, batch, compare. See docs/python.md.";
  py::module_::import("numpy");
  // a path the system refuses (too long, a loop of links) is the OSError Python's own calls raise
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::filesystem::filesystem_error& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  g_scenario_error = PyErr_NewExceptionWithDoc(
      "twistbench.ScenarioError",
      "A scenario, study or suite file (or an override) is not valid: args[0] holds every "
      "problem, one `file:line:col: key.path: what is wrong` line each; .errors the lines, "
      ".file the file.",
      PyExc_ValueError, nullptr);
  m.attr("ScenarioError") = py::handle(g_scenario_error);

  py::class_<PyScenario, std::shared_ptr<PyScenario>>(m, "Scenario",
                                                      "A loaded, valid scenario (load_scenario)")
      .def_property_readonly("name", [](const PyScenario& s) { return s.scenario.name; })
      .def_property_readonly(
          "file", [](const PyScenario& s) { return s.file; }, "the file as it was named")
      .def_property_readonly("duration_s",
                             [](const PyScenario& s) { return s.scenario.duration_s; })
      .def_property_readonly("seed", [](const PyScenario& s) { return s.scenario.seed; })
      .def_property_readonly(
          "controller", [](const PyScenario& s) { return s.scenario.controller.type; },
          "controller.type, as the scenario names it")
      .def_property_readonly("period_s",
                             [](const PyScenario& s) { return s.scenario.controller.period_s; })
      .def_property_readonly("physics_rate_hz",
                             [](const PyScenario& s) { return s.scenario.physics_rate_hz; })
      .def_property_readonly(
          "backend", [](const PyScenario& s) { return BackendName(s.scenario.robot.backend); },
          "robot.backend, as the scenario names it")
      .def_property_readonly("transient_s",
                             [](const PyScenario& s) { return s.scenario.metrics.transient_s; })
      .def_property_readonly(
          "disturbances", [](const PyScenario& s) { return s.scenario.disturbances.size(); },
          "how many disturbances the scenario schedules")
      .def_property_readonly(
          "overrides", [](const PyScenario& s) { return s.overrides; },
          "the overrides applied, as \"key=value\"")
      .def_property_readonly(
          "effective_yaml", [](const PyScenario& s) { return s.effective_yaml; },
          "the scenario after overrides, as scenario.yaml records it")
      .def("__repr__", [](const PyScenario& s) {
        return fmt::format("<twistbench.Scenario {} ({}, {} backend, {} s)>", s.scenario.name,
                           s.scenario.controller.type, BackendName(s.scenario.robot.backend),
                           s.scenario.duration_s);
      });

  py::class_<PyResult>(m, "Result", "One finished run (run)")
      .def_property_readonly(
          "scenario",
          [](const PyResult& r) { return std::const_pointer_cast<PyScenario>(r.scenario); })
      .def_property_readonly(
          "status", [](const PyResult& r) { return tb::RunStatusName(r.run->status); },
          "ok, failed, diverged or lost")
      .def_property_readonly(
          "reason", [](const PyResult& r) { return r.run->reason; }, "why, when not ok")
      .def_property_readonly(
          "warnings", [](const PyResult& r) { return r.run->warnings; },
          "what an ok status does not say (wound_up: ...), a line each")
      .def_property_readonly("ok",
                             [](const PyResult& r) { return r.run->status == tb::RunStatus::kOk; })
      .def_readonly("log", &PyResult::log,
                    "log.csv's columns by name: numpy float arrays (active_disturbances: str)")
      .def_property_readonly(
          "metrics", [](const PyResult& r) { return MetricsDict(r.run->metrics, false); },
          "the true errors' metrics under metrics.json's names (NaN: never reached)")
      .def_property_readonly(
          "feedback_metrics",
          [](const PyResult& r) { return MetricsDict(r.run->feedback_metrics, true); },
          "the error metrics as the controller saw them (metrics.json's feedback_view)")
      .def_property_readonly(
          "metrics_json",
          [](const PyResult& r) { return tb::FormatMetricsJson(r.scenario->scenario, *r.run); },
          "metrics.json's text")
      .def_property_readonly(
          "log_csv", [](const PyResult& r) { return tb::FormatLogCsv(*r.run); }, "log.csv's text")
      .def_property_readonly(
          "out", [](const PyResult& r) { return r.out; }, "the folder written, or None")
      .def(
          "to_pandas",
          [](const PyResult& r) { return py::module_::import("pandas").attr("DataFrame")(r.log); },
          "the log as a pandas.DataFrame (needs pandas)")
      .def("__repr__", [](const PyResult& r) {
        return fmt::format("<twistbench.Result {} {}: {} periods>", r.scenario->scenario.name,
                           tb::RunStatusName(r.run->status), r.run->rows.size());
      });

  py::class_<PyEnv>(m, "Env",
                    "A scenario as an episode, one control period a step, in Gymnasium's "
                    "conventions: reset(seed) -> (observation, info); step(action) -> "
                    "(observation, reward, terminated, truncated, info), reward always 0.0. "
                    "The action, (v, w) or (omega_R, omega_L), replaces the controller's law; "
                    "the firmware, disturbances and limits act as in a run. result() is the "
                    "finished episode's Result, as run gives it.")
      .def(py::init<const py::object&, const py::object&, std::string>(), py::arg("scenario"),
           py::arg("overrides") = py::none(), py::kw_only(), py::arg("action") = "twist")
      .def("reset", &PyEnv::Reset, py::kw_only(), py::arg("seed") = py::none(),
           "Starts an episode (seed: the scenario's seed, else its own); (observation, info)")
      .def("step", &PyEnv::Step, py::arg("action"),
           "One control period with this command; (observation, 0.0, terminated, truncated, "
           "info)")
      .def("result", &PyEnv::Result, "The finished episode as a Result (log, metrics, log_csv)")
      .def_property_readonly("scenario", &PyEnv::scenario)
      .def_property_readonly("action", &PyEnv::action_kind, "twist or wheels")
      .def_property_readonly(
          "period_s", [](const PyEnv& e) { return e.scenario()->scenario.controller.period_s; })
      .def("__repr__", [](const PyEnv& e) {
        return fmt::format("<twistbench.Env {}: action {}>", e.scenario()->scenario.name,
                           e.action_kind());
      });

  py::class_<PyBatchResult>(m, "BatchResult", "A finished study (batch): results.csv and more")
      .def_readonly("study", &PyBatchResult::study)
      .def_readonly("outcome", &PyBatchResult::outcome, "ok or runs_failed")
      .def_readonly("messages", &PyBatchResult::messages)
      .def_readonly("runs", &PyBatchResult::runs)
      .def_readonly("done", &PyBatchResult::done)
      .def_readonly("failed", &PyBatchResult::failed, "runs that did not end ok")
      .def_readonly("out", &PyBatchResult::out, "the study's folder")
      .def_readonly("columns", &PyBatchResult::columns, "results.csv by column: lists")
      .def_readonly("rows", &PyBatchResult::rows, "results.csv by row: dicts")
      .def_readonly("summary", &PyBatchResult::summary, "summary.json, parsed")
      .def_readonly("comparisons", &PyBatchResult::comparisons,
                    "summary.json's paired comparisons: every pair of controllers on every metric")
      .def(
          "to_pandas",
          [](const PyBatchResult& r) {
            return py::module_::import("pandas").attr("DataFrame")(r.columns);
          },
          "results.csv as a pandas.DataFrame (needs pandas)")
      .def("__len__", [](const PyBatchResult& r) { return py::len(r.rows); })
      .def("__repr__", [](const PyBatchResult& r) {
        return fmt::format("<twistbench.BatchResult {} {}: {} runs, {} failed>", r.study, r.outcome,
                           r.done, r.failed);
      });

  m.def(
      "load_scenario",
      [](const py::object& path, const py::object& overrides) {
        return std::make_shared<PyScenario>(Load(ToPath(path, "path"), ToOverrides(overrides)));
      },
      py::arg("path"), py::arg("overrides") = py::none(),
      "Loads and validates a scenario. overrides: {\"key.path\": value} or [\"key.path=value\"], "
      "as --set. Raises ScenarioError with every problem found.");
  m.def("run", &Run, py::arg("scenario"), py::arg("overrides") = py::none(),
        py::arg("out") = py::none(),
        "Runs a scenario (a Scenario or a path) and returns its Result. out=DIR writes log.csv, "
        "metrics.json and scenario.yaml as `twistbench run --out DIR` does (no plots).");
  m.def(
      "batch", &Batch, py::arg("study"), py::kw_only(), py::arg("jobs") = 0,
      py::arg("out") = py::none(), py::arg("progress") = py::none(), py::arg("resume") = false,
      "Runs a study as `twistbench batch` does (out: runs/studies/NAME by default; jobs 0: "
      "every core) and returns its BatchResult. progress(dict) is called after each run. "
      "Ctrl-C or an exception in progress stops it after the runs in progress (KeyboardInterrupt, "
      "or that exception); resume=True continues from journal.csv.");
  m.def("compare_paired", &ComparePairedValues, py::arg("a"), py::arg("b"), py::kw_only(),
        py::arg("strata") = py::none(), py::arg("a_ok") = py::none(), py::arg("b_ok") = py::none(),
        py::arg("level") = 0.95, py::arg("resamples") = 10000, py::arg("method") = "bca",
        py::arg("seed") = 0,
        "A against B over the same draws, as a study's summary compares controllers (lower is "
        "better): the mean, median and IQM of a - b with bootstrap intervals (stratified by "
        "strata), P(a better), d_z and a verdict: better, worse or inconclusive. a_ok, b_ok: "
        "whether each run ended ok (default all). Returns a dict.");
  m.def("identify", &IdentifyRun, py::arg("run"), py::kw_only(), py::arg("holdout") = 0.3,
        "De La Cruz and Carelli's velocity model fitted to a run (a Result, a run folder or a "
        "log.csv), as `twistbench identify` fits it: a dict of theta, std_error, identified, "
        "tau_v_s, tau_w_s, gain_v, gain_w, nrmse and the predictions v_pred_mps, w_pred_radps. "
        "ValueError when the log cannot be fitted.");
  m.def("compare", &Compare, py::arg("suite"), py::kw_only(), py::arg("out") = py::none(),
        py::arg("jobs") = 0,
        "Runs a compare suite as `twistbench compare` does (out: runs/compare/NAME by default) and "
        "returns the verdict as a dict: passed, outcome, checks, scenarios, markdown.");
  m.def(
      "report",
      [](const py::object& dir, const py::object& out) -> std::string {
        const std::filesystem::path folder = ToPath(dir, "dir");
        const std::filesystem::path file =
            out.is_none() ? std::filesystem::path() : ToPath(out, "out");
        if (!out.is_none() && file.empty()) throw py::value_error("out: must not be empty");
        tb::report::ReportResult r;
        {
          py::gil_scoped_release release;
          r = tb::report::WriteReport(folder, file);
        }
        if (!r.error.empty()) {
          if (r.bad_input) throw py::value_error(r.error);
          PyErr_SetString(PyExc_OSError, r.error.c_str());
          throw py::error_already_set();
        }
        return r.file.string();
      },
      py::arg("dir"), py::arg("out") = py::none(),
      "Writes the page of a run, study, comparison or tune folder as `twistbench report DIR` does "
      "(out: DIR/report.html by default) and returns its path. A folder that is none of those, "
      "or malformed, raises ValueError naming the file.");
  m.def(
      "log_columns",
      [] {
        py::list out;
        for (const tb::LogColumn& c : tb::LogColumns())
          out.append(py::make_tuple(c.name, c.unit, c.doc));
        return out;
      },
      "log.csv's columns as (name, unit, doc)");
  m.def(
      "metric_names",
      [] {
        std::vector<std::string> out;
        for (const tb::MetricInfo& info : tb::MetricTable()) out.emplace_back(info.name);
        return out;
      },
      "every metric's name, as metrics.json and results.csv write them");
  m.attr("__version__") = "0.1.0";
}
