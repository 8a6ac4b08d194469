#include "sim/study/study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <tuple>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "controller/check.hpp"
#include "sim/config/yaml_reader.hpp"
#include "sim/loader/yaml_tree.hpp"
#include "sim/scenario/random_stream.hpp"

namespace twistbench {

namespace {

using yaml_read::Bound;
using yaml_read::EmitYaml;
using yaml_read::ErrorList;
using yaml_read::ForEachItem;
using yaml_read::MapReader;
using yaml_read::PlacedOverride;
using yaml_read::Source;
using yaml_read::TreeNode;
using Kind = TreeNode::Kind;

// where each of a study's values was written, parallel to the lists of its StudySpec (complete
// when the file has no error)
struct StudySources {
  Source seed;                                    // the seed's value, or the file's start
  std::vector<Source> bases;                      // each base
  std::vector<Source> controllers;                // each controllers item
  std::vector<Source> sweep_keys;                 // each sweeps[i].key
  std::vector<std::string> sweep_key_texts;       // each sweeps[i].key as written
  std::vector<std::vector<Source>> sweep_values;  // each sweeps[i].values[j]
  std::vector<Source> mc_keys;                    // each monte_carlo.parameters[i].key
  std::vector<std::string> mc_key_texts;          // each monte_carlo.parameters[i].key as written
  std::vector<Source> mc_items;                   // each parameter: where its draws are reported
  std::vector<PlacedOverride> overrides;          // each overrides item
};

// "at 5:11" of a source in the same file
std::string At(const Source& source) { return fmt::format("{}:{}", source.line, source.column); }

// "a.b[2].c" style key path of a scalar the study sets
bool ValidKeyPath(const std::string& key) {
  if (key.empty() || key.front() == '.' || key.back() == '.') return false;
  for (char c : key) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '[' ||
          c == ']')) {
      return false;
    }
  }
  return true;
}

std::optional<std::string> ReadKey(ErrorList& errors, const MapReader& map) {
  const TreeNode* node = map.Require("key");
  if (node == nullptr) return std::nullopt;
  auto key = yaml_read::AsString(errors, *node, map.Path("key"));
  if (!key) return std::nullopt;
  // one spelling of each key ("k[01]" is "k[1]"), so that a key set twice is seen
  const auto canonical = yaml_read::CanonicalKeyPath(*key);
  if (!ValidKeyPath(*key) || !canonical) {
    errors.Add(node->source, map.Path("key"),
               fmt::format("expected a key path such as controller.k[1] (got {})",
                           yaml_read::Describe(*node)));
    return std::nullopt;
  }
  return canonical;
}

// the number a sweep value is, or nullopt when it is not a number
std::optional<double> NumberOf(const std::string& text) {
  double x = 0.0;
  if (yaml_read::ParseNumber(text, x) != yaml_read::NumberParse::kOk) {
    return std::nullopt;
  }
  return x;
}

// the values of one sweep so far, to find one given twice: the same number however written
// (1, 1.0, 1e0), or the same text; each maps to its index
struct SeenValues {
  std::map<double, std::size_t> numbers;
  std::map<std::string, std::size_t, std::less<>> texts;

  // the index of the value equal to `text`, or adds it as `index`
  std::optional<std::size_t> FindOrAdd(const std::string& text, std::size_t index) {
    if (const auto x = NumberOf(text)) {
      const auto [it, added] = numbers.emplace(*x, index);
      return added ? std::nullopt : std::optional(it->second);
    }
    const auto [it, added] = texts.emplace(text, index);
    return added ? std::nullopt : std::optional(it->second);
  }
};

// the mixing of ids into seeds: splitmix64 steps
std::uint64_t Mix(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  return StreamSeed(StreamSeed(seed, a), b);
}

std::string Text(double x) { return fmt::format("{}", x); }

// where a run's values come from: indexes into the study's lists
struct RunIndex {
  std::vector<std::size_t> values;  // per sweep axis, the index of its value
  std::size_t controller = 0;       // into StudySpec::controllers (when there are any)
};

// every run, in id order, handed to `visit(RunSpec&&, const RunIndex&)`. The seed of a run and
// its sampled values depend on the study seed, the base, the grid point and the sample, not on
// the controller
template <typename F>
void ForEachRun(const StudySpec& study, F visit) {
  // the grid points, first axis slowest
  std::size_t points = 1;
  for (const SweepAxis& a : study.sweeps) points *= a.values.size();
  const std::vector<std::string> controllers =
      study.controllers.empty() ? std::vector<std::string>{""} : study.controllers;
  int id = 0;
  RunIndex index;
  index.values.resize(study.sweeps.size());
  for (std::size_t b = 0; b < study.bases.size(); ++b) {
    for (std::size_t point = 0; point < points; ++point) {
      std::vector<std::string> grid_values, grid_overrides;
      std::size_t rest = point;
      for (std::size_t i = study.sweeps.size(); i-- > 0;) {
        const SweepAxis& a = study.sweeps[i];
        index.values[i] = rest % a.values.size();
        const std::string& v = a.values[index.values[i]];
        rest /= a.values.size();
        grid_values.insert(grid_values.begin(), v);
        grid_overrides.insert(grid_overrides.begin(), a.key + "=" + v);
      }
      for (int sample = 0; sample < study.samples; ++sample) {
        // the sample's draws and seed: the same for every controller
        const std::uint64_t group =
            StreamSeed(StreamSeed(StreamSeed(0, b), point), static_cast<std::uint64_t>(sample));
        std::mt19937_64 rng(Mix(study.seed, 0x4D43 /* "MC" */, group));
        std::vector<std::string> sampled;
        for (const McParameter& p : study.monte_carlo) {
          double x = 0.0;
          switch (p.distribution) {
            case Distribution::kUniform:
              x = p.a + (p.b - p.a) * Uniform01(rng);
              break;
            case Distribution::kNormal:
              x = p.a + p.b * StandardNormal(rng);
              break;
            case Distribution::kLogUniform:
              x = std::exp(std::log(p.a) + (std::log(p.b) - std::log(p.a)) * Uniform01(rng));
              break;
            case Distribution::kUniformInteger:
              x = std::min(p.b, p.a + std::floor((p.b - p.a + 1.0) * Uniform01(rng)));
              break;
          }
          sampled.push_back(Text(x));
        }
        const std::uint64_t seed = Mix(study.seed, 0x5345 /* "SE" */, group);
        for (std::size_t c = 0; c < controllers.size(); ++c) {
          const std::string& controller = controllers[c];
          index.controller = c;
          RunSpec r;
          r.id = id++;
          r.base = static_cast<int>(b);
          r.controller = controller;
          r.sample = sample;
          r.parameter_values = grid_values;
          r.parameter_values.insert(r.parameter_values.end(), sampled.begin(), sampled.end());
          r.seed = seed;
          r.overrides = study.overrides;
          r.overrides.insert(r.overrides.end(), grid_overrides.begin(), grid_overrides.end());
          for (std::size_t i = 0; i < study.monte_carlo.size(); ++i) {
            r.overrides.push_back(study.monte_carlo[i].key + "=" + sampled[i]);
          }
          if (!controller.empty()) r.overrides.push_back("controller.type=" + controller);
          r.overrides.push_back("seed=" + std::to_string(seed));
          visit(std::move(r), std::as_const(index));
        }
      }
    }
  }
}

// a key set twice (two sweeps, a sweep and a draw, an override and a sweep) gives duplicate,
// wrongly labelled columns or an override that never applies; so does a key the study sets for
// every run itself (the seed, the controller of a controllers list): each key is set once
void CheckKeysSetOnce(const TreeNode& top, const StudySpec& study, const StudySources& sources,
                      ErrorList& errors) {
  struct Setter {
    std::string key;
    std::string path;
    Source at;
  };
  std::map<std::string, Setter, std::less<>> seen;  // by key
  const auto add = [&](const std::string& key, const std::string& path, const Source& at,
                       const std::string& got) {
    if (key.empty()) return;  // already reported
    if (key == "seed") {
      errors.Add(at, path,
                 fmt::format("every run's seed comes from the study's seed (got {})", got));
      return;
    }
    if (const TreeNode* controllers = top.Find("controllers");
        key == "controller.type" && controllers != nullptr) {
      errors.Add(at, path,
                 fmt::format("every run's controller comes from controllers at {} (got {})",
                             At(controllers->source), got));
      return;
    }
    const auto [first, added] = seen.emplace(key, Setter{key, path, at});
    if (added) return;
    // within one list a duplicate, across two lists the same key set twice
    const Setter& was = first->second;
    const bool same_list = was.path.substr(0, was.path.find('[')) == path.substr(0, path.find('['));
    errors.Add(at, path,
               fmt::format("{} {} at {} (got {})", same_list ? "duplicate of" : "also set by",
                           was.path, At(was.at), got));
  };
  // in the order a run applies them: overrides, sweeps, then draws
  for (std::size_t i = 0; i < study.overrides.size(); ++i) {
    const std::string& text = study.overrides[i];
    const auto key = yaml_read::CanonicalKeyPath(text.substr(0, text.find('=')));
    if (key) {
      add(*key, yaml_read::IndexPath("overrides", i), sources.overrides[i].key_at, text);
    }
  }
  for (std::size_t i = 0; i < study.sweeps.size(); ++i) {
    add(study.sweeps[i].key, yaml_read::IndexPath("sweeps", i) + ".key", sources.sweep_keys[i],
        sources.sweep_key_texts[i]);
  }
  for (std::size_t i = 0; i < study.monte_carlo.size(); ++i) {
    add(study.monte_carlo[i].key, yaml_read::IndexPath("monte_carlo.parameters", i) + ".key",
        sources.mc_keys[i], sources.mc_key_texts[i]);
  }
}

// what is wrong, without the value seen: "must be > 0" of "must be > 0 (got -1)"
std::string WithoutGot(const std::string& message) {
  return message.substr(0, message.rfind(" (got "));
}

// the runs of the study, bases x grid points x samples x controllers, within kMaxStudyRuns;
// past it, reported at the list that takes the count over
void CheckRunCount(const TreeNode& top, const StudySpec& study, ErrorList& errors) {
  struct Factor {
    const TreeNode* node;
    std::string path;
    double n;
  };
  std::vector<Factor> factors;
  const TreeNode* bases = top.Find("bases");
  factors.push_back({bases != nullptr ? bases : top.Find("base"),
                     bases != nullptr ? "bases" : "base", static_cast<double>(study.bases.size())});
  if (const TreeNode* node = top.Find("controllers")) {
    factors.push_back({node, "controllers", static_cast<double>(study.controllers.size())});
  }
  if (const TreeNode* sweeps = top.Find("sweeps")) {
    for (std::size_t i = 0; i < study.sweeps.size(); ++i) {
      factors.push_back({sweeps->children[i].Find("values"),
                         yaml_read::IndexPath("sweeps", i) + ".values",
                         static_cast<double>(study.sweeps[i].values.size())});
    }
  }
  if (const TreeNode* mc = top.Find("monte_carlo")) {
    factors.push_back(
        {mc->Find("samples"), "monte_carlo.samples", static_cast<double>(study.samples)});
  }
  double runs = 1.0;
  std::vector<std::string> names, counts;
  for (const Factor& f : factors) {
    runs *= f.n;
    names.push_back(f.path);
    counts.push_back(fmt::format("{:g}", f.n));
    if (runs > static_cast<double>(kMaxStudyRuns) && f.node != nullptr) {
      errors.Add(f.node->source, f.path,
                 fmt::format("{} = {} = {:g} runs or more, more than the {:g} a study may have",
                             fmt::join(names, " x "), fmt::join(counts, " x "), runs,
                             static_cast<double>(kMaxStudyRuns)));
      return;
    }
  }
}

// "message (got X, context)": the context inside the message's final "(got ...)", or after it
std::string WithinGot(const std::string& message, const std::string& context) {
  if (message.size() > 1 && message.back() == ')' && message.rfind(" (got ") != std::string::npos) {
    return fmt::format("{}, {})", message.substr(0, message.size() - 1), context);
  }
  return fmt::format("{} ({})", message, context);
}

// every run of the study loads. What the loader finds wrong with a run is reported once, where
// the study wrote the value at fault (a sweep value, an override, a controller; a drawn value
// at its parameter, with the sample), or where the base has it, with the run's values named
void ValidateRuns(const std::filesystem::path& file, const StudySpec& study,
                  const StudySources& sources, ErrorList& errors) {
  const std::string study_file = file.string();
  // each base and model parsed once (they loaded cleanly a moment ago)
  std::vector<TreeNode> trees;
  for (std::size_t b = 0; b < study.bases.size(); ++b) {
    ErrorList base_errors;
    auto tree = yaml_read::LoadYamlFile(study.bases[b], base_errors);
    if (!tree || !base_errors.empty()) {
      errors.Add(
          sources.bases[b], study.bases.size() == 1 ? "base" : yaml_read::IndexPath("bases", b),
          fmt::format("the base scenario changed while loading (got {})", study.bases[b].string()));
      return;
    }
    trees.push_back(std::move(*tree));
  }
  yaml_read::ModelCache models;
  std::set<std::tuple<std::string, int, int, std::string, std::string>> seen;
  std::vector<ConfigError> found;
  ForEachRun(study, [&](RunSpec&& r, const RunIndex& index) {
    // the run's overrides (RunSpec::overrides, in its order), each placed where it was written
    std::vector<PlacedOverride> placed = sources.overrides;
    std::size_t next = placed.size();
    for (std::size_t i = 0; i < study.sweeps.size(); ++i) {
      placed.push_back(
          {r.overrides[next++], sources.sweep_keys[i], sources.sweep_values[i][index.values[i]]});
    }
    for (std::size_t i = 0; i < study.monte_carlo.size(); ++i) {
      placed.push_back({r.overrides[next++], sources.mc_keys[i], sources.mc_items[i]});
    }
    if (!r.controller.empty()) {
      const Source& at = sources.controllers[index.controller];
      placed.push_back({r.overrides[next++], at, at});
    }
    placed.push_back({r.overrides[next++], sources.seed, sources.seed});
    TB_DEMAND(next == r.overrides.size());

    const auto b = static_cast<std::size_t>(r.base);
    LoadResult loaded = yaml_read::CheckParsedScenario(trees[b], study.bases[b], placed, models);
    for (ConfigError& e : loaded.errors) {
      // once per place, key and what is wrong, whatever the value (a drawn value differs from
      // sample to sample); the first run that meets it is named
      const bool in_study = e.file == study_file;
      if (!seen.emplace(e.file, e.line, e.column, e.key_path, WithoutGot(e.message)).second) {
        continue;
      }
      if (in_study) {
        for (const Source& item : sources.mc_items) {
          if (item.line == e.line && item.column == e.column) {
            e.message = WithinGot(e.message, fmt::format("drawn for sample {}", r.sample));
          }
        }
      } else {
        std::vector<std::string> values(r.overrides.begin(), r.overrides.end() - 1);
        e.message = fmt::format("{}; in run {} of {}{}{}", e.message, r.id, study_file,
                                values.empty() ? "" : ": ", fmt::join(values, ", "));
      }
      found.push_back(std::move(e));
    }
  });
  // the study's own lines first, in file order
  std::stable_sort(found.begin(), found.end(), [&](const ConfigError& a, const ConfigError& b) {
    const auto rank = [&](const ConfigError& e) {
      return e.file == study_file ? std::tuple(0, e.line, e.column) : std::tuple(1, 0, 0);
    };
    return rank(a) < rank(b);
  });
  for (ConfigError& e : found) errors.errors().push_back(std::move(e));
}

}  // namespace

void ReadStatistics(ErrorList& errors, const TreeNode& node, BootstrapConfig& out) {
  const MapReader map(errors, node, "statistics", {"level", "resamples", "method"});
  if (!map.ok()) return;
  if (const TreeNode* level = map.Get("level")) {
    if (auto x = yaml_read::AsNumber(errors, *level, "statistics.level", Bound::kAny)) {
      if (*x > 0.5 && *x < 1.0) {
        out.level = *x;
      } else {
        errors.Add(level->source, "statistics.level",
                   fmt::format("must be in (0.5, 1) (got {})", yaml_read::Describe(*level)));
      }
    }
  }
  if (const TreeNode* n = map.Get("resamples")) {
    if (auto x = yaml_read::AsNumber(errors, *n, "statistics.resamples", Bound::kAny)) {
      if (*x >= 200 && *x <= 1e6 && *x == std::floor(*x)) {
        out.resamples = static_cast<int>(*x);
      } else {
        errors.Add(n->source, "statistics.resamples",
                   fmt::format("expected a whole number from 200 to 1000000 (got {})",
                               yaml_read::Describe(*n)));
      }
    }
  }
  if (const TreeNode* m = map.Get("method")) {
    if (auto x = yaml_read::AsEnum<BootstrapMethod>(
            errors, *m, "statistics.method",
            {{"bca", BootstrapMethod::kBca}, {"percentile", BootstrapMethod::kPercentile}})) {
      out.method = *x;
    }
  }
}

StudyLoadResult LoadStudy(const std::filesystem::path& file) {
  StudyLoadResult result;
  ErrorList errors;
  const auto tree = yaml_read::LoadYamlFile(file, errors);
  StudySpec study;
  StudySources sources;
  study.file = std::filesystem::absolute(file).lexically_normal();
  if (tree) {
    sources.seed = tree->source;
    const MapReader top(errors, *tree, "",
                        {"name", "seed", "base", "bases", "controllers", "sweeps", "monte_carlo",
                         "overrides", "statistics"});
    if (top.ok()) {
      // name and seed
      if (const TreeNode* node = top.Require("name")) {
        if (auto name = yaml_read::AsString(errors, *node, "name")) {
          const bool ok = !name->empty() && std::all_of(name->begin(), name->end(), [](char c) {
            return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
          });
          if (ok) {
            study.name = *name;
          } else {
            errors.Add(
                node->source, "name",
                fmt::format("must match [A-Za-z0-9_.-]+ (got {})", yaml_read::Describe(*node)));
          }
        }
      }
      if (const TreeNode* node = top.Get("seed")) {
        if (auto seed = yaml_read::AsSeed(errors, *node, "seed")) study.seed = *seed;
        sources.seed = node->source;
      }
      // the base scenarios, relative to the study file, each loading cleanly
      auto add_base = [&](const TreeNode& node, const std::string& path) {
        auto name = yaml_read::AsString(errors, node, path);
        if (!name) return;
        const std::filesystem::path p = std::filesystem::path(*name).is_absolute()
                                            ? std::filesystem::path(*name)
                                            : file.parent_path() / *name;
        LoadResult base = LoadScenario(p.lexically_normal());
        if (!base.scenario) {
          errors.Add(node.source, path,
                     fmt::format("the base scenario does not load: {} (got {})",
                                 base.errors.front().Format(), node.text));
          return;
        }
        const std::filesystem::path absolute = std::filesystem::absolute(p).lexically_normal();
        // the same base twice would run every one of its runs twice
        for (std::size_t i = 0; i < study.bases.size(); ++i) {
          if (study.bases[i] == absolute) {
            errors.Add(node.source, path,
                       fmt::format("duplicate of bases[{}] at {} (got {})", i, At(sources.bases[i]),
                                   yaml_read::Describe(node)));
            return;
          }
        }
        study.bases.push_back(absolute);
        sources.bases.push_back(node.source);
      };
      const TreeNode* base = top.Get("base");
      const TreeNode* bases = top.Get("bases");
      if (base != nullptr && bases != nullptr) {
        errors.Add(bases->source, "bases", "give either base or bases, not both");
      } else if (base != nullptr) {
        add_base(*base, "base");
      } else if (bases != nullptr) {
        ForEachItem(errors, *bases, "bases", add_base);
      } else {
        errors.Add(tree->source, "base", "missing required key");
      }
      // controllers
      if (const TreeNode* node = top.Get("controllers")) {
        ForEachItem(
            errors, *node, "controllers", [&](const TreeNode& item, const std::string& path) {
              auto type = yaml_read::AsControlLaw(errors, item, path);
              if (!type) return;
              const auto first =
                  std::find(study.controllers.begin(), study.controllers.end(), *type);
              if (first != study.controllers.end()) {
                const auto i = static_cast<std::size_t>(first - study.controllers.begin());
                errors.Add(item.source, path,
                           fmt::format("duplicate of controllers[{}] at {} (got {})", i,
                                       At(sources.controllers[i]), yaml_read::Describe(item)));
                return;
              }
              study.controllers.push_back(*type);
              sources.controllers.push_back(item.source);
            });
      }
      // sweeps: [{key, values: [...]}, ...]
      if (const TreeNode* node = top.Get("sweeps")) {
        ForEachItem(errors, *node, "sweeps", [&](const TreeNode& item, const std::string& path) {
          const MapReader axis(errors, item, path, {"key", "values"});
          if (!axis.ok()) return;
          SweepAxis out;
          std::vector<Source> value_sources;
          std::vector<std::string> value_paths;
          SeenValues seen;
          if (auto key = ReadKey(errors, axis)) out.key = *key;
          if (const TreeNode* values = axis.Require("values")) {
            ForEachItem(
                errors, *values, axis.Path("values"),
                [&](const TreeNode& v, const std::string& vpath) {
                  if (v.kind != Kind::kScalar) {
                    errors.Add(v.source, vpath,
                               fmt::format("expected a scalar (got {})", yaml_read::Describe(v)));
                    return;
                  }
                  // a value twice would run each of its runs twice
                  if (const auto i = seen.FindOrAdd(v.text, out.values.size())) {
                    errors.Add(v.source, vpath,
                               fmt::format("duplicate of {} at {} (got {})", value_paths[*i],
                                           At(value_sources[*i]), yaml_read::Describe(v)));
                    return;
                  }
                  out.values.push_back(v.text);
                  value_sources.push_back(v.source);
                  value_paths.push_back(vpath);
                });
          }
          const TreeNode* key = axis.Get("key");
          sources.sweep_keys.push_back(key != nullptr ? key->source : item.source);
          sources.sweep_key_texts.push_back(key != nullptr ? key->text : "");
          sources.sweep_values.push_back(std::move(value_sources));
          study.sweeps.push_back(std::move(out));
        });
      }
      // monte_carlo: {samples: N, parameters: [{key, distribution, min, max | mean, std}]}
      if (const TreeNode* node = top.Get("monte_carlo")) {
        const MapReader mc(errors, *node, "monte_carlo", {"samples", "parameters"});
        if (mc.ok()) {
          if (auto n = yaml_read::RequireNumber(mc, "samples", Bound::kPositive)) {
            if (*n != std::floor(*n) || *n > 1e6) {
              errors.Add(mc.Get("samples")->source, "monte_carlo.samples",
                         fmt::format("expected a whole number from 1 to 1000000 (got {})",
                                     mc.Get("samples")->text));
            } else {
              study.samples = static_cast<int>(*n);
            }
          }
          if (const TreeNode* params = mc.Require("parameters")) {
            ForEachItem(
                errors, *params, "monte_carlo.parameters",
                [&](const TreeNode& item, const std::string& path) {
                  const MapReader p(errors, item, path,
                                    {"key", "distribution", "min", "max", "mean", "std"});
                  if (!p.ok()) return;
                  McParameter out;
                  if (auto key = ReadKey(errors, p)) out.key = *key;
                  const TreeNode* dist = p.Require("distribution");
                  if (dist == nullptr) return;
                  auto d = yaml_read::AsEnum<Distribution>(
                      errors, *dist, p.Path("distribution"),
                      {{"uniform", Distribution::kUniform},
                       {"normal", Distribution::kNormal},
                       {"log_uniform", Distribution::kLogUniform},
                       {"uniform_integer", Distribution::kUniformInteger}});
                  if (!d) return;
                  out.distribution = *d;
                  if (*d == Distribution::kNormal) {
                    auto mean = yaml_read::RequireNumber(p, "mean", Bound::kAny);
                    auto sd = yaml_read::RequireNumber(p, "std", Bound::kNonNegative);
                    for (const char* k : {"min", "max"}) {
                      if (p.Get(k))
                        errors.Add(p.Get(k)->source, p.Path(k), "not used by distribution normal");
                    }
                    if (mean && sd) out.a = *mean, out.b = *sd;
                  } else {
                    const Bound bound =
                        *d == Distribution::kLogUniform ? Bound::kPositive : Bound::kAny;
                    auto lo = yaml_read::RequireNumber(p, "min", bound);
                    auto hi = yaml_read::RequireNumber(p, "max", bound);
                    for (const char* k : {"mean", "std"}) {
                      if (p.Get(k))
                        errors.Add(p.Get(k)->source, p.Path(k), "not used by this distribution");
                    }
                    const bool whole = *d == Distribution::kUniformInteger;
                    for (const auto& [k, v] : {std::pair{"min", lo}, std::pair{"max", hi}}) {
                      if (whole && v && (*v != std::floor(*v) || std::abs(*v) > 1e9)) {
                        errors.Add(p.Get(k)->source, p.Path(k),
                                   fmt::format("expected a whole number from -1e9 to 1e9 "
                                               "for distribution uniform_integer (got {})",
                                               p.Get(k)->text));
                        lo = hi = std::nullopt;
                      }
                    }
                    if (lo && hi && !(*hi > *lo)) {
                      errors.Add(p.Get("max")->source, p.Path("max"),
                                 fmt::format("must be > min = {} (got {})", *lo, *hi));
                    } else if (lo && hi) {
                      out.a = *lo, out.b = *hi;
                    }
                  }
                  const TreeNode* key = p.Get("key");
                  sources.mc_keys.push_back(key != nullptr ? key->source : item.source);
                  sources.mc_key_texts.push_back(key != nullptr ? key->text : "");
                  sources.mc_items.push_back(item.source);
                  study.monte_carlo.push_back(out);
                });
          }
        }
      }
      // statistics: {level, resamples, method}: how the summary's paired comparisons are made
      if (const TreeNode* node = top.Get("statistics")) {
        ReadStatistics(errors, *node, study.statistics);
      }
      // overrides: ["key=value", ...]
      if (const TreeNode* node = top.Get("overrides")) {
        ForEachItem(errors, *node, "overrides", [&](const TreeNode& item, const std::string& path) {
          auto o = yaml_read::AsString(errors, item, path);
          if (o && o->find('=') == std::string::npos) {
            errors.Add(item.source, path, fmt::format("expected key.path=value (got {})", *o));
          } else if (o) {
            study.overrides.push_back(*o);
            sources.overrides.push_back(yaml_read::PlaceOverrideString(item));
          }
        });
      }
      CheckKeysSetOnce(*tree, study, sources, errors);
      if (errors.empty()) CheckRunCount(*tree, study, errors);
    }
  }
  // every run loads, each problem reported once where the study wrote it
  if (errors.empty()) ValidateRuns(file, study, sources, errors);
  result.errors = std::move(errors.errors());
  if (result.errors.empty()) result.study = std::move(study);
  return result;
}

std::vector<std::string> ParameterNames(const StudySpec& study) {
  std::vector<std::string> names;
  for (const SweepAxis& a : study.sweeps) names.push_back(a.key);
  for (const McParameter& p : study.monte_carlo) names.push_back(p.key);
  return names;
}

std::vector<RunSpec> EnumerateRuns(const StudySpec& study) {
  std::vector<RunSpec> runs;
  ForEachRun(study, [&](RunSpec&& r, const RunIndex&) { runs.push_back(std::move(r)); });
  return runs;
}

namespace {

// FNV-1a, 64 bits: a fingerprint of text that stays the same across builds and machines
std::uint64_t Fnv1a(std::string_view text, std::uint64_t h = 14695981039346656037ull) {
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string FileFingerprint(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return fmt::format("{:016x}", Fnv1a(text));
}

// `text` with every `from` replaced by `to`
std::string ReplaceAll(std::string text, const std::string& from, const std::string& to) {
  if (from.empty()) return text;
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
    text.replace(at, from.size(), to);
    at += to.size();
  }
  return text;
}

// a path as a record writes it: a double-quoted YAML scalar, escaped where YAML must
std::string AsWritten(const std::string& text) {
  TreeNode node;
  node.kind = TreeNode::Kind::kScalar;
  node.plain = false;
  node.text = text;
  std::string written = EmitYaml(node);
  while (!written.empty() && written.back() == '\n') written.pop_back();
  return written;
}

// `text` (a record, which names its files absolutely) with `path` written as its file name,
// in either spelling, so that the record is the same wherever the files lie
std::string Portable(const std::string& text, const std::filesystem::path& path) {
  if (path.empty()) return text;
  const std::string from = path.string(), to = path.filename().string();
  return ReplaceAll(ReplaceAll(text, AsWritten(from), AsWritten(to)), from, to);
}

}  // namespace

std::string StudyFingerprint(const StudySpec& study, std::string_view which) {
  std::uint64_t h = Fnv1a(""), records = Fnv1a("");
  std::set<std::filesystem::path> files(study.bases.begin(), study.bases.end());
  const std::vector<RunSpec> runs = EnumerateRuns(study);
  for (const RunSpec& r : runs) {
    const std::filesystem::path& base = study.bases[static_cast<std::size_t>(r.base)];
    h = Fnv1a(fmt::format("{} {} {} {}\n", r.base, r.seed, fmt::join(r.overrides, " "),
                          base.filename().string()),
              h);
    // the run's record: every number it runs with, its overrides and defaults included
    const LoadResult loaded = LoadScenario(base, r.overrides);
    if (!loaded.scenario) {
      records = Fnv1a(fmt::format("run {} invalid\n", r.id), records);
      continue;
    }
    const Scenario& sc = *loaded.scenario;
    files.insert(sc.robot.model_file);
    if (sc.reference.type == ReferenceType::kCsv) files.insert(sc.reference.file);
    records = Fnv1a(
        Portable(Portable(loaded.effective_yaml, sc.robot.model_file), sc.reference.file), records);
  }
  std::string f = fmt::format("{} {}: {} runs, {:016x}\n", which, study.file.filename().string(),
                              runs.size(), h);
  f += fmt::format("records {:016x}\n", records);
  for (const std::filesystem::path& file : files) {
    f += fmt::format("file {} {}\n", file.filename().string(), FileFingerprint(file));
  }
  return f;
}

}  // namespace twistbench
