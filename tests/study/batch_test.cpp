// Studies as a user runs them: the same results whatever -j and however sharded, nothing lost or
// duplicated after a kill, failures recorded, bad files reported with file:line:col.
#include "sim/study/batch.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/config_fixtures.hpp"
#include "controller/control_law.hpp"
#include "sim/study/compare.hpp"

namespace twistbench {
namespace {

namespace fs = std::filesystem;

BatchOptions Options(int jobs, int shard_index, int shard_count, bool resume, fs::path out) {
  BatchOptions o;
  o.jobs = jobs;
  o.shard_index = shard_index;
  o.shard_count = shard_count;
  o.resume = resume;
  o.out_dir = std::move(out);
  return o;
}

// the CLI's exit codes of the library's outcomes (tools/study_commands.cpp)
int Code(StudyOutcome outcome) {
  switch (outcome) {
    case StudyOutcome::kOk:
      return 0;
    case StudyOutcome::kBadInput:
      return 2;
    case StudyOutcome::kCancelled:
      return 130;
    default:
      return 1;
  }
}
int RunBatchCode(const StudySpec& s, const BatchOptions& o) { return Code(RunBatch(s, o).outcome); }
int MergeCode(const StudySpec& s, const fs::path& out, const std::vector<fs::path>& dirs) {
  return Code(MergeShards(s, out, dirs).outcome);
}
int CompareCode(const CompareSuite& suite, const fs::path& out, int jobs) {
  return Code(RunCompare(suite, out, jobs).outcome);
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class StudyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("twistbench_study_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // a study file in the scenarios/studies folder's place, so relative bases resolve
  StudySpec Study(const std::string& body) {
    const fs::path file =
        fs::path(TWISTBENCH_SOURCE_DIR) / "scenarios" / "studies" /
        ("test_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
         ".yaml");
    std::ofstream(file) << body;
    StudyLoadResult r = LoadStudy(file);
    fs::remove(file);
    for (const ConfigError& e : r.errors) ADD_FAILURE() << e.Format();
    return r.study.value();
  }
  fs::path dir_;
};

// 2 controllers x 3 sweep values x 2 samples = 12 short kinematic runs
const char* kSmall = R"(
name: small
base: ../paper_path.yaml
seed: 5
controllers: [stsmc, smc]
overrides: [duration_s=12]
sweeps:
  - {key: "controller.ke[0]", values: [0.8, 1.25, 2.0]}
monte_carlo:
  samples: 2
  parameters:
    - {key: robot.initial_pose.x_m, distribution: uniform, min: -1.0, max: -0.5}
    - {key: robot.initial_pose.theta_deg, distribution: normal, mean: 0, std: 10}
)";

TEST_F(StudyTest, EnumeratesEveryCombinationWithSharedSamples) {
  const StudySpec s = Study(kSmall);
  const auto runs = EnumerateRuns(s);
  ASSERT_EQ(runs.size(), 12u);
  // the two controllers of a sample meet the same sampled plant and seed
  EXPECT_EQ(runs[0].parameter_values, runs[1].parameter_values);
  EXPECT_EQ(runs[0].seed, runs[1].seed);
  EXPECT_NE(runs[0].parameter_values, runs[2].parameter_values);
  EXPECT_EQ(runs[0].controller, "stsmc");
  EXPECT_EQ(runs[1].controller, "smc");
  // uniform draws stay in their range
  for (const RunSpec& r : runs) {
    const double x = std::stod(r.parameter_values[1]);
    EXPECT_GE(x, -1.0);
    EXPECT_LT(x, -0.5);
  }
}

// a path drawn per sample: uniform_integer gives whole numbers from min to max, each of them
TEST_F(StudyTest, PathSeedsAreSampledAsWholeNumbers) {
  const StudySpec s = Study(R"(
name: paths
base: ../path_family.yaml
controllers: [stsmc, smc]
monte_carlo:
  samples: 40
  parameters:
    - {key: reference.path_family.path_seed, distribution: uniform_integer, min: 3, max: 6}
)");
  std::set<std::string> seen;
  for (const RunSpec& r : EnumerateRuns(s)) seen.insert(r.parameter_values[0]);
  EXPECT_EQ(seen, (std::set<std::string>{"3", "4", "5", "6"}));
  const fs::path file = dir_ / "bad.yaml";
  std::ofstream(file) << "name: bad\nbase: " << TWISTBENCH_SOURCE_DIR
                      << "/scenarios/path_family.yaml\nmonte_carlo:\n  samples: 2\n  parameters:\n"
                         "    - {key: reference.path_family.path_seed, distribution: "
                         "uniform_integer, min: 0.5, max: 6}\n";
  const StudyLoadResult bad = LoadStudy(file);
  ASSERT_EQ(bad.errors.size(), 1u);
  EXPECT_EQ(bad.errors[0].Format(),
            file.string() +
                ":6:82: monte_carlo.parameters[0].min: expected a whole number from "
                "-1e9 to 1e9 for distribution uniform_integer (got 0.5)");
}

TEST_F(StudyTest, ResultsDoNotDependOnTheNumberOfWorkers) {
  const StudySpec s = Study(kSmall);
  const BatchOptions one = Options(1, 0, 1, false, dir_ / "j1");
  const BatchOptions two = Options(2, 0, 1, false, dir_ / "j2");
  ASSERT_EQ(RunBatchCode(s, one), 0);
  ASSERT_EQ(RunBatchCode(s, two), 0);
  const std::string a = ReadFile(dir_ / "j1" / "results.csv");
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 13);
  EXPECT_EQ(a, ReadFile(dir_ / "j2" / "results.csv"));
  EXPECT_EQ(ReadFile(dir_ / "j1" / "summary.json"), ReadFile(dir_ / "j2" / "summary.json"));
  EXPECT_NE(ReadFile(dir_ / "j1" / "summary.md").find("| stsmc | all | 6 | 100 % |"),
            std::string::npos)
      << ReadFile(dir_ / "j1" / "summary.md");
}

// the Bullet robot in parallel workers: one world per run, the same bytes whatever -j
// the summary compares every pair of controllers over the draws both met: its mean difference
// is the mean of results.csv's per-draw differences, computed here from the rows themselves
TEST_F(StudyTest, SummaryComparesControllersPairedByDraw) {
  const StudySpec s = Study(kSmall);
  ASSERT_EQ(RunBatchCode(s, Options(2, 0, 1, false, dir_ / "out")), 0);
  const auto summary = nlohmann::json::parse(ReadFile(dir_ / "out" / "summary.json"));
  EXPECT_EQ(summary["statistics"]["level"], 0.95);
  EXPECT_EQ(summary["statistics"]["method"], "bca");
  const nlohmann::json* found = nullptr;
  for (const auto& c : summary["comparisons"]) {
    if (c["a"] == "stsmc" && c["b"] == "smc" && c["metric"] == "rms_Lh_e_m" &&
        c["point"] == "all") {
      found = &c;
    }
  }
  // and at each sweep point, over its two samples
  int at_points = 0;
  for (const auto& c : summary["comparisons"]) {
    if (c["metric"] != "rms_Lh_e_m" || c["point"] == "all") continue;
    EXPECT_EQ(c["draws"], 2) << c["point"];
    EXPECT_EQ(c["verdict"], "inconclusive");  // two pairs decide nothing
    ++at_points;
  }
  EXPECT_EQ(at_points, 3);
  EXPECT_EQ(summary["comparisons"][0]["point"], "all");  // the overall ones come first
  ASSERT_NE(found, nullptr);
  const nlohmann::json& c = *found;
  EXPECT_EQ(c["draws"], 6);
  EXPECT_EQ(c["pairs"], 6);
  EXPECT_EQ(c["strata"], 3);  // the sweep's three points, two samples each
  // the rows: stsmc's run is followed by smc's on the same draw (id 2k, 2k + 1)
  std::vector<std::vector<std::string>> rows;
  std::istringstream csv(ReadFile(dir_ / "out" / "results.csv"));
  std::string line, header;
  std::getline(csv, header);
  std::size_t column = 0;
  {
    std::istringstream h(header);
    std::string name;
    for (std::size_t i = 0; std::getline(h, name, ','); ++i) {
      if (name == "rms_Lh_e_m") column = i;
    }
  }
  ASSERT_GT(column, 0u);
  double sum = 0.0;
  int wins = 0;
  std::vector<double> values;
  while (std::getline(csv, line)) {
    std::istringstream l(line);
    std::string field;
    for (std::size_t i = 0; std::getline(l, field, ','); ++i) {
      if (i == column) values.push_back(std::stod(field));
    }
  }
  ASSERT_EQ(values.size(), 12u);
  for (std::size_t k = 0; k < 12; k += 2) {
    sum += values[k] - values[k + 1];
    wins += values[k] < values[k + 1] ? 1 : 0;
  }
  EXPECT_NEAR(c["mean_diff"]["estimate"].get<double>(), sum / 6.0, 1e-12);
  EXPECT_NEAR(c["p_better"]["estimate"].get<double>(), wins / 6.0, 1e-12);
  EXPECT_LE(c["mean_diff"]["lo"].get<double>(), c["mean_diff"]["estimate"].get<double>());
  EXPECT_GE(c["mean_diff"]["hi"].get<double>(), c["mean_diff"]["estimate"].get<double>());
  const std::string verdict = c["verdict"];
  EXPECT_EQ(verdict, c["mean_diff"]["hi"].get<double>() < 0.0   ? "better"
                     : c["mean_diff"]["lo"].get<double>() > 0.0 ? "worse"
                                                                : "inconclusive");
  EXPECT_NE(ReadFile(dir_ / "out" / "summary.md").find("## Paired comparisons"), std::string::npos);
  // the performance profile: at its largest threshold every ok run is under it, and each share
  // is the count of the rows at or under its threshold
  const nlohmann::json* profile = nullptr;
  for (const auto& p : summary["profiles"]) {
    if (p["metric"] == "rms_Lh_e_m") profile = &p;
  }
  ASSERT_NE(profile, nullptr);
  const auto& t = (*profile)["thresholds"];
  ASSERT_EQ(t.size(), 21u);
  EXPECT_DOUBLE_EQ((*profile)["share_at_or_under"]["stsmc"].back().get<double>(), 1.0);
  for (std::size_t k = 0; k < t.size(); ++k) {
    int under = 0;
    for (std::size_t r = 0; r < 12; r += 2) under += values[r] <= t[k].get<double>() ? 1 : 0;
    EXPECT_DOUBLE_EQ((*profile)["share_at_or_under"]["stsmc"][k].get<double>(), under / 6.0) << k;
  }
}

TEST_F(StudyTest, BulletResultsDoNotDependOnTheNumberOfWorkers) {
  const StudySpec s = Study(R"(
name: bullet_small
base: ../paper_path_bullet.yaml
controllers: [stsmc, smc]
overrides: [duration_s=6, metrics.transient_s=0]
sweeps:
  - {key: "controller.ke[0]", values: [1.0, 1.5]}
)");
  ASSERT_EQ(RunBatchCode(s, Options(1, 0, 1, false, dir_ / "j1")), 0);
  ASSERT_EQ(RunBatchCode(s, Options(2, 0, 1, false, dir_ / "j2")), 0);
  EXPECT_EQ(ReadFile(dir_ / "j1" / "results.csv"), ReadFile(dir_ / "j2" / "results.csv"));
}

// resume refuses a journal of another version of the study (here: another seed)
TEST_F(StudyTest, ResumeRefusesAnotherStudysJournal) {
  StudySpec s = Study(kSmall);
  ASSERT_EQ(RunBatchCode(s, Options(2, 0, 1, false, dir_ / "a")), 0);
  s.seed = 6;
  EXPECT_EQ(RunBatchCode(s, Options(2, 0, 1, true, dir_ / "a")), 2);
  // and merge refuses a shard of it
  EXPECT_EQ(MergeCode(s, dir_ / "m", {dir_ / "a"}), 2);
}

// resume refuses a journal whose runs ran with other numbers: here the base's physics rate, as
// when a default changes between versions (the base's record, fingerprint.txt)
TEST_F(StudyTest, ResumeRefusesAJournalOfAnotherVersionOfItsBase) {
  // the base in the test's own folder (not the source tree, which other tests read)
  const fs::path source = TWISTBENCH_SOURCE_DIR;
  std::string text = ReadFile(source / "scenarios" / "paper_path.yaml");
  const std::string relative_model = "../models/pioneer3dx.yaml";
  ASSERT_NE(text.find(relative_model), std::string::npos);
  text.replace(text.find(relative_model), relative_model.size(),
               (source / "models" / "pioneer3dx.yaml").string());
  const fs::path base = dir_ / "base.yaml";
  std::ofstream(base) << text;
  const StudySpec s = Study("name: fp\nbase: " + base.string() +
                            "\n"
                            "overrides: [duration_s=12]\n"
                            "sweeps:\n  - {key: \"controller.ke[0]\", values: [0.8, 1.25]}\n");
  ASSERT_EQ(RunBatchCode(s, Options(2, 0, 1, false, dir_ / "a")), 0);
  ASSERT_TRUE(fs::exists(dir_ / "a" / "fingerprint.txt"));
  EXPECT_EQ(RunBatchCode(s, Options(2, 0, 1, true, dir_ / "a")), 0);  // the same study resumes
  std::ofstream(base) << text << "physics_rate_hz: 1000\n";
  const StudyResult refused = RunBatch(s, Options(2, 0, 1, true, dir_ / "a"));
  EXPECT_EQ(refused.outcome, StudyOutcome::kBadInput);
  ASSERT_FALSE(refused.messages.empty());
  EXPECT_NE(refused.messages.front().find("fingerprint.txt: not this study's"), std::string::npos)
      << refused.messages.front();
  // the runs' records differ (before the file's hash does)
  EXPECT_NE(refused.messages.front().find("it has \"records "), std::string::npos)
      << refused.messages.front();
}

// a study's fingerprint names its files by their names: a copy of the study, its base, its
// model and its CSV reference in another folder has the same fingerprint, wherever it lies, a
// folder whose name YAML must quote or escape included (so a study moved to another machine
// resumes there)
TEST_F(StudyTest, TheFingerprintDoesNotDependOnWhereTheStudyLies) {
  const fs::path source = TWISTBENCH_SOURCE_DIR;
  const auto copy_to = [&](const fs::path& folder) {
    fs::create_directories(folder);
    fs::copy_file(source / "models" / "pioneer3dx.yaml", folder / "pioneer3dx.yaml");
    std::ofstream(folder / "path.csv") << "t_s,x_m,y_m,theta_rad,v_mps,w_radps\n"
                                          "0,0,0,0,0.2,0\n1,0.2,0,0,0.2,0\n2,0.4,0,0,0.2,0\n";
    std::ofstream(folder / "base.yaml")
        << "name: moved\nduration_s: 2\nrobot: {backend: kinematic, model: pioneer3dx.yaml}\n"
           "reference: {type: csv, file: path.csv}\ncontroller: {type: stsmc}\n";
    std::ofstream(folder / "study.yaml")
        << "name: moved\nbase: base.yaml\ncontrollers: [stsmc, smc]\n";
    const StudyLoadResult r = LoadStudy(folder / "study.yaml");
    for (const ConfigError& e : r.errors) ADD_FAILURE() << e.Format();
    return StudyFingerprint(r.study.value());
  };
  const std::string here = copy_to(dir_ / "here");
  EXPECT_NE(here.find("file path.csv "), std::string::npos) << here;
  EXPECT_EQ(copy_to(dir_ / "there" / "deeper"), here);
  EXPECT_EQ(copy_to(dir_ / "a \"quoted\" \\ folder: #1"), here);
}

TEST_F(StudyTest, ShardsMergedEqualTheUnshardedRun) {
  const StudySpec s = Study(kSmall);
  ASSERT_EQ(RunBatchCode(s, Options(2, 0, 1, false, dir_ / "all")), 0);
  std::vector<fs::path> shards;
  for (int i = 0; i < 3; ++i) {
    shards.push_back(dir_ / ("shard" + std::to_string(i)));
    ASSERT_EQ(RunBatchCode(s, Options(1, i, 3, false, shards.back())), 0);
  }
  ASSERT_EQ(MergeCode(s, dir_ / "merged", shards), 0);
  for (const char* f : {"results.csv", "summary.json", "summary.md"}) {
    EXPECT_EQ(ReadFile(dir_ / "merged" / f), ReadFile(dir_ / "all" / f)) << f;
  }
  // a missing shard is refused
  shards.pop_back();
  EXPECT_EQ(MergeCode(s, dir_ / "incomplete", shards), 2);
}

// kill -9 in the middle, then --resume: every run exactly once, the same results as a clean run
TEST_F(StudyTest, ResumeAfterKillLosesAndDuplicatesNothing) {
  const StudySpec s = Study(std::string(kSmall));
  ASSERT_EQ(RunBatchCode(s, Options(1, 0, 1, false, dir_ / "clean")), 0);
  const fs::path out = dir_ / "killed";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    RunBatchCode(s, Options(1, 0, 1, false, out));
    _exit(0);
  }
  // wait until a few runs are in the journal, then kill
  const fs::path journal = out / "journal.csv";
  for (int k = 0; k < 2000; ++k) {
    if (fs::exists(journal)) {
      const std::string j = ReadFile(journal);
      if (std::count(j.begin(), j.end(), '\n') >= 4) break;
    }
    usleep(2000);
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_FALSE(fs::exists(out / "results.csv"));
  // a half-written last line, as a kill during a write leaves it
  std::ofstream(journal, std::ios::app) << "11,../paper_path.yaml,smc,1,2.0";
  // without --resume the journal is not touched
  EXPECT_EQ(RunBatchCode(s, Options(1, 0, 1, false, out)), 2);
  ASSERT_EQ(RunBatchCode(s, Options(2, 0, 1, true, out)), 0);
  EXPECT_EQ(ReadFile(out / "results.csv"), ReadFile(dir_ / "clean" / "results.csv"));
  const std::string j = ReadFile(journal);
  EXPECT_EQ(std::count(j.begin(), j.end(), '\n'), 13);  // header + 12 runs, none twice
}

// cancelling (what the CLI does on Ctrl-C) stops cleanly: the runs in progress finish, the
// journal keeps them, the outcome is cancelled, and a resume completes the study to the same
// results
TEST_F(StudyTest, CancelStopsCleanlyAndKeepsWhatFinished) {
  const StudySpec s = Study(kSmall);
  ASSERT_EQ(RunBatchCode(s, Options(1, 0, 1, false, dir_ / "clean")), 0);
  const fs::path out = dir_ / "interrupted";
  std::atomic<bool> cancel{false};
  BatchOptions options = Options(1, 0, 1, false, out);
  options.cancel = &cancel;
  // the third finished run asks to stop
  options.progress = [&](const BatchProgress& p) {
    if (p.finished >= 3) cancel = true;
  };
  const StudyResult r = RunBatch(s, options);
  EXPECT_EQ(r.outcome, StudyOutcome::kCancelled);
  ASSERT_EQ(r.messages.size(), 1u);
  EXPECT_NE(r.messages[0].find("continue with --resume"), std::string::npos) << r.messages[0];
  const std::string j = ReadFile(out / "journal.csv");
  EXPECT_EQ(std::count(j.begin(), j.end(), '\n'), 4);  // header + the 3 runs, one worker
  EXPECT_FALSE(fs::exists(out / "results.csv"));
  EXPECT_EQ(j.back(), '\n');  // only whole lines
  ASSERT_EQ(RunBatchCode(s, Options(2, 0, 1, true, out)), 0);
  EXPECT_EQ(ReadFile(out / "results.csv"), ReadFile(dir_ / "clean" / "results.csv"));
}

// a journal row whose identity is intact but whose rest is not (cut fields, garbage metrics) is
// refused by --resume and merge, never read past or copied into results.csv
TEST_F(StudyTest, ResumeAndMergeRefuseDamagedRows) {
  const StudySpec s = Study(kSmall);
  ASSERT_EQ(RunBatchCode(s, Options(2, 0, 1, false, dir_ / "whole")), 0);
  const std::string results = ReadFile(dir_ / "whole" / "results.csv");
  const std::string header = results.substr(0, results.find('\n') + 1);
  const std::string row1 =
      results.substr(header.size(), results.find('\n', header.size()) + 1 - header.size());
  const auto damaged = [&](const std::string& row, const char* name) {
    const fs::path out = dir_ / name;
    fs::create_directories(out);
    std::ofstream(out / "journal.csv") << header << row;
    fs::copy_file(dir_ / "whole" / "fingerprint.txt", out / "fingerprint.txt");
    const StudyResult r = RunBatch(s, Options(1, 0, 1, true, out));
    EXPECT_EQ(r.outcome, StudyOutcome::kBadInput) << name;
    EXPECT_FALSE(fs::exists(out / "results.csv")) << name;
    return r.messages.empty() ? std::string() : r.messages.front();
  };
  // the identity fields only (id, base, controller, sample, parameters, seed)
  const std::string cut = row1.substr(0, row1.find(",ok,")) + "\n";
  EXPECT_NE(damaged(cut, "cut").find("fields, not the"), std::string::npos);
  std::string garbage = row1;
  // after the empty reason and warnings
  garbage.replace(garbage.find(",ok,") + 4 + 2, 0, "notanumber");
  EXPECT_NE(damaged(garbage, "garbage").find("is not a number"), std::string::npos);
  std::string huge = row1;
  huge.replace(huge.find(",ok,") + 6, 0, "1e999");
  EXPECT_NE(damaged(huge, "huge").find("is not a number"), std::string::npos);
  // an intact journal with nothing to say what its runs depended on is not resumed either
  fs::create_directories(dir_ / "bare");
  std::ofstream(dir_ / "bare" / "journal.csv") << header << row1;
  const StudyResult bare = RunBatch(s, Options(1, 0, 1, true, dir_ / "bare"));
  EXPECT_EQ(bare.outcome, StudyOutcome::kBadInput);
  ASSERT_FALSE(bare.messages.empty());
  EXPECT_NE(bare.messages.front().find("it is missing"), std::string::npos);
  // merge reads shard rows the same way
  fs::create_directories(dir_ / "shard");
  std::ofstream(dir_ / "shard" / "results.csv") << header << cut;
  fs::copy_file(dir_ / "whole" / "fingerprint.txt", dir_ / "shard" / "fingerprint.txt");
  const StudyResult merged = MergeShards(s, dir_ / "merged", {dir_ / "shard"});
  EXPECT_EQ(merged.outcome, StudyOutcome::kBadInput);
  ASSERT_FALSE(merged.messages.empty());
  EXPECT_NE(merged.messages.front().find("fields, not the"), std::string::npos)
      << merged.messages.front();
  // ... and, as resume, merges no shard that does not say what its runs depended on
  fs::create_directories(dir_ / "bare_shard");
  std::ofstream(dir_ / "bare_shard" / "results.csv") << header << row1;
  const StudyResult unsaid = MergeShards(s, dir_ / "merged", {dir_ / "bare_shard"});
  EXPECT_EQ(unsaid.outcome, StudyOutcome::kBadInput);
  ASSERT_FALSE(unsaid.messages.empty());
  EXPECT_EQ(unsaid.messages.front(),
            (dir_ / "bare_shard" / "fingerprint.txt").string() +
                ": missing: the shard does not say what its runs depended on (written before "
                "fingerprints, or not by batch); run it again");
}

// a run that diverges is recorded as such and the rest complete; the batch exits 1
TEST_F(StudyTest, DivergingRunIsRecordedAndTheRestComplete) {
  const StudySpec s = Study(R"(
name: diverging
base: ../paper_path.yaml
controllers: [stsmc]
overrides: [duration_s=10, metrics.transient_s=0]
sweeps:
  - {key: divergence_Lh_e_m, values: [0.1, 50]}
)");
  EXPECT_EQ(RunBatchCode(s, Options(2, 0, 1, false, dir_ / "d")), 1);
  const std::string csv = ReadFile(dir_ / "d" / "results.csv");
  EXPECT_NE(csv.find(",diverged,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",ok,"), std::string::npos) << csv;
  EXPECT_NE(ReadFile(dir_ / "d" / "summary.md").find("50 %"), std::string::npos);
}

// control laws from outside the build in a study beside a built-in one: a Python law whose
// params are swept like any key, each of its runs a Python process of its own, and the same law
// as a plugin; the same bytes whatever -j. A sweep value the Python law refuses fails those runs
// with the traceback's last line, and the study goes on
TEST_F(StudyTest, LawsFromOutsideRunInParallelAndTheirFailuresAreRecorded) {
  const StudySpec s = Study(R"(
name: outside_laws
base: ../paper_path_python.yaml
seed: 3
controllers: [stsmc, python, plugin]
overrides: [duration_s=12, metrics.transient_s=0, controller.plugin.library=pi_s_plugin]
sweeps:
  - {key: controller.python.params.kp, values: [0.1, 0.2, oops]}
monte_carlo:
  samples: 2
  parameters:
    - {key: robot.initial_pose.theta_deg, distribution: uniform, min: 10, max: 30}
)");
  ASSERT_EQ(RunBatchCode(s, Options(1, 0, 1, false, dir_ / "j1")), 1);
  ASSERT_EQ(RunBatchCode(s, Options(2, 0, 1, false, dir_ / "j2")), 1);
  const std::string csv = ReadFile(dir_ / "j1" / "results.csv");
  EXPECT_EQ(csv, ReadFile(dir_ / "j2" / "results.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 19);
  const std::string failed =
      ",failed,controller.python: ValueError: could not convert string to float: 'oops' "
      "(pi_s.py:";
  std::size_t failures = 0;
  for (std::size_t at = csv.find(failed); at != std::string::npos; at = csv.find(failed, at + 1)) {
    ++failures;
  }
  EXPECT_EQ(failures, 2u) << csv;
  // by (controller, kp, sample): the status and metrics. The Python runs of the other values are
  // ok and differ with kp; the plugin (kp = 0.1 always, ok at every point) gives the Python law's
  // runs of kp = 0.1 (the same draws: a grid point's draws are its own)
  std::map<std::string, std::string> runs;
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);  // the header
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    ASSERT_GT(f.size(), 8u);
    // run_id, base, controller, sample, kp, theta_deg, seed, status, ...
    runs[f[2] + " " + f[4] + " " + f[3]] = line.substr(line.find(',' + f[7] + ','));
  }
  for (const std::string sample : {"0", "1"}) {
    EXPECT_EQ(runs.at("plugin 0.1 " + sample), runs.at("python 0.1 " + sample));
    EXPECT_EQ(runs.at("plugin oops " + sample).rfind(",ok,", 0), 0u);
    EXPECT_NE(runs.at("python 0.2 " + sample), runs.at("python 0.1 " + sample));
    EXPECT_EQ(runs.at("python 0.1 " + sample).rfind(",ok,", 0), 0u);
  }
}

TEST_F(StudyTest, BadStudyFilesGetFileLineColumnErrors) {
  const fs::path file = dir_ / "bad.yaml";
  std::ofstream(file) << "name: bad\n"
                         "base: nowhere.yaml\n"
                         "controllers: [stsmc, pid]\n"
                         "sweeps:\n"
                         "  - {key: \"controller.k[0]\", valus: [1]}\n"
                         "monte_carlo: {samples: 2.5, parameters: [{key: seed, distribution: "
                         "uniform, min: 2, max: 1}]}\n"
                         "statistics: {level: 95, resamples: 10, method: t}\n";
  const StudyLoadResult r = LoadStudy(file);
  std::vector<std::string> messages;
  for (const ConfigError& e : r.errors) messages.push_back(e.Format());
  const std::string f = file.string();
  ASSERT_EQ(messages.size(), 10u) << ::testing::PrintToString(messages);
  EXPECT_EQ(messages[0].rfind(f + ":2:7: base: the base scenario does not load: ", 0), 0u)
      << messages[0];
  EXPECT_EQ(messages[1],
            f + ":3:22: controllers[1]: must be one of " + testing::LawChoices() + " (got pid)");
  EXPECT_EQ(messages[2], f + ":5:30: sweeps[0].valus: unknown key (did you mean \"values\"?)");
  EXPECT_EQ(messages[3], f + ":5:5: sweeps[0].values: missing required key");
  EXPECT_EQ(messages[4],
            f + ":6:24: monte_carlo.samples: expected a whole number from 1 to 1000000 (got 2.5)");
  EXPECT_EQ(messages[5], f + ":6:90: monte_carlo.parameters[0].max: must be > min = 2 (got 1)");
  EXPECT_EQ(messages[6], f + ":7:21: statistics.level: must be in (0.5, 1) (got 95)");
  EXPECT_EQ(messages[7], f + ":7:36: statistics.resamples: expected a whole number from 200 to "
                             "1000000 (got 10)");
  EXPECT_EQ(messages[8], f + ":7:48: statistics.method: must be one of bca, percentile (got t)");
  EXPECT_EQ(messages[9], f + ":6:48: monte_carlo.parameters[0].key: every run's seed comes from "
                             "the study's seed (got seed)");
}

// LoadStudy refuses such a study (tests/study/study_test.cpp); RunBatch checks again whatever
// it is given, here a spec changed after loading
TEST_F(StudyTest, InvalidRunsAreRefusedBeforeAnythingIsWritten) {
  StudySpec s = Study(R"(
name: invalid
base: ../paper_path.yaml
sweeps:
  - {key: controller.period_s, values: [0.1, 0.2]}
)");
  s.sweeps[0].values[1] = "-1";
  EXPECT_EQ(RunBatchCode(s, Options(1, 0, 1, false, dir_ / "x")), 2);
  EXPECT_FALSE(fs::exists(dir_ / "x"));
}

// compare's verdict on known metrics
TEST(CompareCheckTest, VerdictOnKnownMetrics) {
  std::string why;
  std::size_t at = 0;
  const auto check =
      ParseCheck("stsmc.tv_w_cmd_radps_per_s <= 0.5 * smc.tv_w_cmd_radps_per_s", why, at);
  ASSERT_TRUE(check.has_value()) << why;
  ControllerMetrics m;
  m["stsmc"]["tv_w_cmd_radps_per_s"] = 0.4;
  m["smc"]["tv_w_cmd_radps_per_s"] = 1.0;
  double l = 0, r = 0;
  EXPECT_TRUE(EvaluateCheck(*check, m, l, r));
  EXPECT_EQ(l, 0.4);
  EXPECT_EQ(r, 0.5);
  m["stsmc"]["tv_w_cmd_radps_per_s"] = 0.6;
  EXPECT_FALSE(EvaluateCheck(*check, m, l, r));
  // a missing or non-finite value fails
  m.erase("smc");
  EXPECT_FALSE(EvaluateCheck(*check, m, l, r));
  const auto simple = ParseCheck("stsmc.rms_Lh_e_m < 0.02", why, at);
  ASSERT_TRUE(simple.has_value());
  m["stsmc"]["rms_Lh_e_m"] = 0.01;
  EXPECT_TRUE(EvaluateCheck(*simple, m, l, r));
  m["stsmc"]["rms_Lh_e_m"] = NAN;
  EXPECT_FALSE(EvaluateCheck(*simple, m, l, r));
  const auto ratio = ParseCheck("smc.rms_Lh_e_m / stsmc.rms_Lh_e_m >= 2", why, at);
  ASSERT_TRUE(ratio.has_value());
  m["stsmc"]["rms_Lh_e_m"] = 0.01;
  m["smc"]["rms_Lh_e_m"] = 0.03;
  EXPECT_TRUE(EvaluateCheck(*ratio, m, l, r));
  EXPECT_DOUBLE_EQ(l, 3.0);
}

// a suite whose check cannot hold exits 1, one whose checks hold exits 0; compare.md is written
TEST_F(StudyTest, CompareExitsOneWhenACheckFails) {
  auto suite = [&](const std::string& check) {
    const fs::path file = fs::path(TWISTBENCH_SOURCE_DIR) / "scenarios" / "ci" / "test_suite.yaml";
    std::ofstream(file) << "name: t\nscenarios: [../step_turn.yaml]\ncontrollers: [stsmc, smc]\n"
                           "overrides: [duration_s=20, metrics.transient_s=5]\nchecks:\n  - "
                        << check << "\n";
    CompareLoadResult r = LoadCompareSuite(file);
    fs::remove(file);
    for (const ConfigError& e : r.errors) ADD_FAILURE() << e.Format();
    return r.suite.value();
  };
  EXPECT_EQ(CompareCode(suite("stsmc.tv_w_cmd_radps_per_s <= 0.5 * smc.tv_w_cmd_radps_per_s"),
                        dir_ / "a", 2),
            0);
  EXPECT_EQ(
      CompareCode(suite("smc.tv_w_cmd_radps_per_s <= stsmc.tv_w_cmd_radps_per_s"), dir_ / "b", 2),
      1);
  EXPECT_NE(ReadFile(dir_ / "b" / "compare.md").find("**FAIL**"), std::string::npos);
  EXPECT_NE(ReadFile(dir_ / "a" / "compare.md").find("All checks pass."), std::string::npos);
}

// distribution checks are judged over a study's draws: a paired check by the interval of the
// mean difference, a statistic by its interval's far bound; the estimate is the mean of the
// per-draw differences of the draws' results.csv, computed here from the rows
TEST_F(StudyTest, CompareJudgesDistributionChecksOverTheDraws) {
  const fs::path file = fs::path(TWISTBENCH_SOURCE_DIR) / "scenarios" / "ci" / "test_draws.yaml";
  std::ofstream(file) << "name: t\nscenarios: [../step_turn.yaml]\ncontrollers: [stsmc, smc]\n"
                         "overrides: [duration_s=20, metrics.transient_s=5]\n"
                         "study: draws.yaml\ndistribution_checks:\n"
                         "  - stsmc.tv_w_cmd_radps_per_s < smc.tv_w_cmd_radps_per_s\n"
                         "  - smc.tv_w_cmd_radps_per_s < stsmc.tv_w_cmd_radps_per_s\n"
                         "  - max(stsmc.max_Lh_e_m) <= 10\n"
                         "  - mean(stsmc.rms_Lh_e_m) <= 0.001\n";
  CompareLoadResult loaded = LoadCompareSuite(file);
  fs::remove(file);
  for (const ConfigError& e : loaded.errors) ADD_FAILURE() << e.Format();
  ASSERT_TRUE(loaded.suite);
  const CompareResult r = RunCompare(*loaded.suite, dir_ / "out", 2);
  EXPECT_EQ(r.outcome, StudyOutcome::kRunsFailed);
  const CompareDraws& d = r.report.draws;
  EXPECT_EQ(d.study, "ci_draws");
  EXPECT_EQ(d.runs, 24);
  ASSERT_EQ(d.checks.size(), 4u);
  EXPECT_TRUE(d.checks[0].pass) << d.checks[0].why;
  EXPECT_FALSE(d.checks[1].pass) << d.checks[1].why;
  EXPECT_TRUE(d.checks[2].pass) << d.checks[2].why;
  EXPECT_FALSE(d.checks[3].pass) << d.checks[3].why;
  EXPECT_EQ(d.checks[0].draws, 12);
  EXPECT_LT(d.checks[0].interval.hi, 0.0);
  EXPECT_GT(d.checks[1].interval.lo, 0.0);
  // the estimates from the rows: stsmc's run of a draw, then smc's (ids 2k, 2k + 1)
  std::istringstream csv(ReadFile(dir_ / "out" / "draws" / "results.csv"));
  std::string line, header;
  std::getline(csv, header);
  std::vector<std::string> names;
  {
    std::istringstream h(header);
    for (std::string name; std::getline(h, name, ',');) names.push_back(name);
  }
  const auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  std::vector<double> tv, max_lh;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::istringstream l(line);
    for (std::string x; std::getline(l, x, ',');) f.push_back(x);
    tv.push_back(std::stod(f[col("tv_w_cmd_radps_per_s")]));
    max_lh.push_back(std::stod(f[col("max_Lh_e_m")]));
  }
  ASSERT_EQ(tv.size(), 24u);
  double sum = 0.0, worst = 0.0;
  for (std::size_t k = 0; k < 24; k += 2) {
    sum += tv[k] - tv[k + 1];
    worst = std::max(worst, max_lh[k]);
  }
  EXPECT_NEAR(d.checks[0].interval.estimate, sum / 12.0, 1e-12);
  EXPECT_DOUBLE_EQ(d.checks[2].interval.estimate, worst);
  EXPECT_DOUBLE_EQ(d.checks[2].interval.hi, worst);  // a max has no interval beyond itself
  // the outputs show the intervals
  const std::string md = ReadFile(dir_ / "out" / "compare.md");
  EXPECT_NE(md.find("## Distribution checks"), std::string::npos) << md;
  EXPECT_NE(md.find("**FAIL** (mean(stsmc.rms_Lh_e_m) = "), std::string::npos) << md;
  const std::string xml = CompareJunitXml(r.report);
  EXPECT_NE(xml.find("<testsuite name=\"t: draws of ci_draws\" tests=\"5\" failures=\"2\""),
            std::string::npos)
      << xml;
  const auto json = nlohmann::json::parse(ReadFile(dir_ / "out" / "compare.json"));
  EXPECT_EQ(json["draws"]["checks"][0]["pass"], true);
  EXPECT_EQ(json["draws"]["checks"].size(), 4u);
}

TEST_F(StudyTest, BadDistributionChecksGetFileLineColumnErrors) {
  const fs::path file =
      fs::path(TWISTBENCH_SOURCE_DIR) / "scenarios" / "ci" / "test_bad_draws.yaml";
  std::ofstream(file) << "name: t\nscenarios: [../step_turn.yaml]\ncontrollers: [stsmc, smc]\n"
                         "study: draws.yaml\ndistribution_checks:\n"
                         "  - stsmc.rms_Lh_e_m == smc.rms_Lh_e_m\n"
                         "  - p95(fl.rms_Lh_e_m) <= 1\n"
                         "  - p95(stsmc rms) <= 1\n"
                         "  - median(stsmc.rms_Lh_e_m) <= smc.rms_Lh_e_m\n";
  const CompareLoadResult r = LoadCompareSuite(file);
  std::ofstream(file) << "name: t\nscenarios: [../step_turn.yaml]\ncontrollers: [stsmc, smc]\n"
                         "distribution_checks: [stsmc.rms_Lh_e_m < smc.rms_Lh_e_m]\n";
  const CompareLoadResult no_study = LoadCompareSuite(file);
  fs::remove(file);
  std::vector<std::string> messages;
  for (const ConfigError& e : r.errors) messages.push_back(e.Format());
  const std::string f = file.string();
  ASSERT_EQ(messages.size(), 4u) << ::testing::PrintToString(messages);
  EXPECT_EQ(messages[0], f + ":6:22: distribution_checks[0]: a distribution check compares with "
                             "<, <=, > or >= (an interval never equals) (got stsmc.rms_Lh_e_m == "
                             "smc.rms_Lh_e_m)");
  EXPECT_EQ(messages[1], f + ":7:9: distribution_checks[1]: controller fl is not one of the "
                             "study's controllers, stsmc, smc (got p95(fl.rms_Lh_e_m) <= 1)");
  EXPECT_EQ(messages[2], f + ":8:15: distribution_checks[2]: expected ) (got p95(stsmc rms) <= 1)");
  // at the right side, which is not a number
  EXPECT_EQ(messages[3].rfind(f + ":9:33:", 0), 0u) << messages[3];
  EXPECT_NE(messages[3].find("expected a number after the operator"), std::string::npos)
      << messages[3];
  ASSERT_EQ(no_study.errors.size(), 1u);
  EXPECT_EQ(no_study.errors[0].Format(),
            f + ":4:22: distribution_checks: distribution_checks need a study: the draws they "
                "are judged over");
}

// a run that loses the robot fails the comparison even when no check names it; in a study it
// is recorded as lost and counts against the success rate
TEST_F(StudyTest, LostRunsFailCompareAndStudies) {
  const fs::path file = fs::path(TWISTBENCH_SOURCE_DIR) / "scenarios" / "ci" / "test_lost.yaml";
  // 1 mm of Lh_e for 1 s counts as lost here: the reaching phase alone is longer
  std::ofstream(file) << "name: t\nscenarios: [../step_turn.yaml]\ncontrollers: [stsmc, smc]\n"
                         "overrides: [duration_s=20, metrics.transient_s=5, "
                         "limits.lost_Lh_e_m=0.001, limits.lost_after_s=1]\nchecks:\n"
                         "  - stsmc.tv_w_cmd_radps_per_s <= 0.5 * smc.tv_w_cmd_radps_per_s\n";
  CompareLoadResult r = LoadCompareSuite(file);
  fs::remove(file);
  for (const ConfigError& e : r.errors) ADD_FAILURE() << e.Format();
  ASSERT_TRUE(r.suite.has_value());
  EXPECT_EQ(CompareCode(*r.suite, dir_ / "c", 2), 1);
  const std::string md = ReadFile(dir_ / "c" / "compare.md");
  EXPECT_NE(
      md.find("| every run ok | ../step_turn.yaml | lost | lost | - | - | **FAIL** (stsmc lost"),
      std::string::npos)
      << md;

  const StudySpec s = Study(R"(
name: losing
base: ../paper_path.yaml
controllers: [stsmc]
overrides: [duration_s=20]
sweeps:
  - {key: limits.lost_Lh_e_m, values: [0.001, 1]}
)");
  EXPECT_EQ(RunBatchCode(s, Options(2, 0, 1, false, dir_ / "l")), 1);
  const std::string csv = ReadFile(dir_ / "l" / "results.csv");
  EXPECT_NE(csv.find(",lost,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",ok,"), std::string::npos) << csv;
  EXPECT_NE(ReadFile(dir_ / "l" / "summary.md").find("50 %"), std::string::npos);
}

TEST(CompareCheckTest, SyntaxErrorsPointAtTheProblem) {
  std::string why;
  std::size_t at = 0;
  EXPECT_FALSE(ParseCheck("stsmc.rms_Lh_e_m =< 1", why, at).has_value());
  EXPECT_EQ(why, "expected a comparison: one of <=, <, >=, >, ==");
  EXPECT_EQ(at, 17u);
  EXPECT_FALSE(ParseCheck("stsmc <= 1", why, at).has_value());
  EXPECT_EQ(why, "expected a number or controller.metric");
  EXPECT_EQ(at, 0u);
  EXPECT_FALSE(ParseCheck("stsmc.rms_Lh_e_m <= 1 extra", why, at).has_value());
  EXPECT_EQ(why, "unexpected text after the comparison");
}

}  // namespace
}  // namespace twistbench
