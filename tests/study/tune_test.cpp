// `twistbench tune` (sim/study/tune.cpp): the objective's language, the tune file's errors, a
// test problem whose optimum is known from geometry, and resuming to the uninterrupted result.
#include "sim/study/tune.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace twistbench {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(TWISTBENCH_SOURCE_DIR) / "tests" / "data" / "tune";

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path Scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("twistbench_tune_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

Expression Parse(const std::string& text) {
  std::string why;
  std::size_t offset = 0;
  auto e = ParseObjective(text, why, offset);
  EXPECT_TRUE(e.has_value()) << why << " at " << offset;
  return e.value_or(Expression{});
}

TEST(TuneExpressionTest, EvaluatesAggregatesWithPrecedenceAndParentheses) {
  const Expression e =
      Parse("mean(rms_Lh_e_m) + 2*std(rms_Lh_e_m) - -0.5 * (1 + max(peak_v_cmd_mps)) / 4");
  ASSERT_EQ(e.atoms().size(), 3u);
  EXPECT_EQ(e.atoms()[0].function, "mean");
  EXPECT_EQ(e.atoms()[1].name, "rms_Lh_e_m");
  const std::map<Aggregate, double> v = {{{"mean", "rms_Lh_e_m"}, 0.1},
                                         {{"std", "rms_Lh_e_m"}, 0.02},
                                         {{"max", "peak_v_cmd_mps"}, 0.6}};
  EXPECT_DOUBLE_EQ(e.Evaluate(v), 0.1 + 2 * 0.02 + 0.5 * 1.6 / 4);
  EXPECT_TRUE(std::isnan(Parse("mean(rms_phi_e_rad)").Evaluate(v)));  // a value it lacks
  // each aggregate once, however often it is written
  EXPECT_EQ(Parse("mean(rms_Lh_e_m) * mean(rms_Lh_e_m)").atoms().size(), 1u);
}

TEST(TuneExpressionTest, ErrorsPointAtTheCharacterAtFault) {
  const auto fails = [](const std::string& text, const std::string& what, std::size_t at) {
    std::string why;
    std::size_t offset = 99;
    EXPECT_FALSE(ParseObjective(text, why, offset).has_value()) << text;
    EXPECT_NE(why.find(what), std::string::npos) << text << ": " << why;
    EXPECT_EQ(offset, at) << text << ": " << why;
  };
  fails("mean(rms_Lh_e_m) + 2 * avg(rms_Lh_e_m)", "unknown function avg", 23);
  fails("mean(rms_Lh_e)", "unknown metric 'rms_Lh_e'", 5);
  fails("rms_Lh_e_m + 1", "a metric needs an aggregate over the runs: mean(rms_Lh_e_m)", 0);
  fails("mean(rms_Lh_e_m", "expected )", 15);
  fails("(mean(rms_Lh_e_m) + 1", "expected )", 21);
  fails("mean(rms_Lh_e_m) 2", "unexpected text after the expression", 17);
  fails("mean(rms_Lh_e_m) +", "expected a number", 18);
  fails("", "expected a number", 0);
}

TEST(TuneExpressionTest, ConstraintsMeasureHowFarTheyAreFromHolding) {
  std::string why;
  std::size_t offset = 0;
  const auto c = ParseConstraint("max(peak_v_cmd_mps) <= 0.5", why, offset);
  ASSERT_TRUE(c.has_value()) << why;
  EXPECT_EQ(c->op, Comparator::kLessEqual);
  EXPECT_EQ(c->Violation({{{"max", "peak_v_cmd_mps"}, 0.4}}), 0.0);
  EXPECT_DOUBLE_EQ(c->Violation({{{"max", "peak_v_cmd_mps"}, 0.7}}), 0.2);
  EXPECT_TRUE(std::isnan(c->Violation({})));
  const auto g = ParseConstraint("mean(rms_Lh_e_m) > 2 * mean(rms_phi_e_rad)", why, offset);
  ASSERT_TRUE(g.has_value()) << why;
  EXPECT_DOUBLE_EQ(g->Violation({{{"mean", "rms_Lh_e_m"}, 1.0}, {{"mean", "rms_phi_e_rad"}, 1.0}}),
                   1.0);
  EXPECT_FALSE(ParseConstraint("mean(rms_Lh_e_m)", why, offset).has_value());
  EXPECT_NE(why.find("expected a comparison"), std::string::npos);
  EXPECT_FALSE(ParseConstraint("1 < mean(rms_Lh_e_m) < 2", why, offset).has_value());
  EXPECT_EQ(offset, 21u);
  // an error on the right side points into the whole text
  EXPECT_FALSE(ParseConstraint("max(peak_v_cmd_mps) <= maxx(rms_Lh_e_m)", why, offset).has_value());
  EXPECT_EQ(offset, 23u) << why;
}

TEST(TuneExpressionTest, AggregatesAreTheStudySummarys) {
  const std::vector<double> v = {4, 1, 3, 2, std::nan("")};
  EXPECT_DOUBLE_EQ(AggregateValue("mean", v), 2.5);
  EXPECT_DOUBLE_EQ(AggregateValue("std", v), std::sqrt(5.0 / 3.0));  // sample std, NaN skipped
  EXPECT_DOUBLE_EQ(AggregateValue("median", v), 2.5);
  EXPECT_DOUBLE_EQ(AggregateValue("p95", v), 3.0 + 0.85 * 1.0);  // linear interpolation
  EXPECT_DOUBLE_EQ(AggregateValue("min", v), 1.0);
  EXPECT_DOUBLE_EQ(AggregateValue("max", v), 4.0);
  EXPECT_DOUBLE_EQ(AggregateValue("std", {7.0}), 0.0);
  EXPECT_TRUE(std::isnan(AggregateValue("mean", {std::nan("")})));
}

// a tune file beside the test data (its study paths resolve there), removed after
class TuneFileTest : public ::testing::Test {
 protected:
  fs::path Write(const std::string& text) {
    path_ = kData / ("scratch_" + std::to_string(::getpid()) + ".yaml");
    std::ofstream(path_) << text;
    return path_;
  }
  void TearDown() override { fs::remove(path_); }
  fs::path path_;
};

std::string Messages(const TuneLoadResult& r) {
  std::string out;
  for (const ConfigError& e : r.errors) out += e.Format() + "\n";
  return out;
}

TEST_F(TuneFileTest, EveryProblemIsReportedAtItsLineAndColumn) {
  const fs::path file = Write(
      "name: t\n"
      "study: line_study.yaml\n"
      "parameters:\n"
      "  - {key: robot.initial_pose.x_m, min: 1, max: -1}\n"
      "  - {key: \"controller.k[0]\", min: 0, max: 1, scale: log}\n"
      "  - {key: controller.no_such_key, min: 0, max: 1}\n"
      "  - {key: \"controller.ke[0]\", min: 0, max: 1, scale: cubic}\n"
      "objective: mean(rms_Lh_e_m) + 2 * sdt(rms_Lh_e_m)\n"
      "constraints: [\"max(peak_v_cmd_mps) <= \"]\n"
      "optimizer: {global: none, local: none, seed: -1}\n");
  const TuneLoadResult r = LoadTune(file);
  ASSERT_FALSE(r.tune.has_value());
  const std::string m = Messages(r);
  const std::string f = file.string();
  EXPECT_NE(m.find(f + ":4:48: parameters[0].max: must be above min 1 (got -1)"), std::string::npos)
      << m;
  EXPECT_NE(m.find(f + ":5:35: parameters[1].min: scale log needs min > 0 (got 0)"),
            std::string::npos)
      << m;
  EXPECT_NE(
      m.find(f +
             ":6:11: parameters[2].key: controller.no_such_key=0 does not load on line_ideal.yaml"),
      std::string::npos)
      << m;
  EXPECT_NE(m.find(f + ":7:54: parameters[3].scale: must be one of linear, log (got cubic)"),
            std::string::npos)
      << m;
  // the objective's error points at the character: its value starts at column 12, sdt 23 later
  EXPECT_NE(m.find(f + ":8:35: objective: unknown function sdt"), std::string::npos) << m;
  EXPECT_NE(m.find(f + ":9:39: constraints[0]: expected a number"), std::string::npos) << m;
  EXPECT_NE(m.find(f + ":10:12: optimizer: global and local are both none"), std::string::npos)
      << m;
  EXPECT_NE(m.find(f + ":10:46: optimizer.seed: expected a whole number"), std::string::npos) << m;
}

TEST_F(TuneFileTest, AKeyTheStudySetsOrAStudyThatDoesNotLoadIsRefused) {
  const fs::path file = Write(
      "name: t\n"
      "study: line_study_slow.yaml\n"
      "holdout: no_such_study.yaml\n"
      "parameters:\n"
      "  - {key: duration_s, min: 5, max: 10}\n"
      "objective: mean(rms_Lh_e_m)\n");
  const std::string m = Messages(LoadTune(file));
  EXPECT_NE(m.find(":3:10: holdout: the study does not load: "), std::string::npos) << m;
  EXPECT_NE(m.find(":5:11: parameters[0].key: the tuned study overrides it (duration_s=300) (got "
                   "duration_s)"),
            std::string::npos)
      << m;
}

// the robot's start on the ideal straight line: the tune must find the formation point, which
// geometry gives (tests/data/tune/line_ideal.yaml)
TEST(TuneTest, FindsTheFormationPointAsTheBestStart) {
  const TuneLoadResult loaded = LoadTune(kData / "initial_pose.yaml");
  ASSERT_TRUE(loaded.tune.has_value()) << Messages(loaded);
  TuneOptions options;
  options.out_dir = Scratch("optimum");
  options.jobs = 1;
  const TuneResult r = RunTune(*loaded.tune, options);
  ASSERT_EQ(r.outcome, StudyOutcome::kOk) << (r.messages.empty() ? "" : r.messages.front());
  ASSERT_TRUE(r.best.has_value());
  const double lh = 0.3, phi = -135.0 * std::numbers::pi / 180.0, d = 0.2;
  const double x = lh * std::cos(phi) - d, y = lh * std::sin(phi);  // (-0.412132, -0.212132)
  // 0.5 mm: under 0.2 % of the formation distance; the objective's floor (about 8e-5 m, the
  // sampled law's residual where the start is exact) is what a start 0.1 mm off adds
  EXPECT_NEAR(r.best->x[0], x, 5e-4);
  EXPECT_NEAR(r.best->x[1], y, 5e-4);
  EXPECT_LT(r.best->objective, 2e-4);
  ASSERT_TRUE(r.baseline.has_value());
  EXPECT_GT(r.baseline->objective, 100 * r.best->objective);  // the file's start, (-0.8, -0.5)
  // every candidate is journaled, one line each
  const std::string history = ReadFile(options.out_dir / "history.csv");
  EXPECT_EQ(std::count(history.begin(), history.end(), '\n'),
            static_cast<long>(r.history.size()) + 1);
  const std::string best = ReadFile(options.out_dir / "best.yaml");
  EXPECT_NE(best.find("  - \"robot.initial_pose.x_m="), std::string::npos) << best;
}

// a cancelled tune resumes to the same history and the same best, byte for byte, as a tune that
// was never interrupted; a finished history refuses a new tune without --resume
TEST(TuneTest, ResumeAfterACancelEndsWhereAnUninterruptedTuneEnds) {
  const TuneLoadResult loaded = LoadTune(kData / "initial_pose.yaml");
  ASSERT_TRUE(loaded.tune.has_value()) << Messages(loaded);
  TuneOptions whole;
  whole.out_dir = Scratch("whole");
  ASSERT_EQ(RunTune(*loaded.tune, whole).outcome, StudyOutcome::kOk);

  std::atomic<bool> cancel{false};
  TuneOptions part;
  part.out_dir = Scratch("part");
  part.cancel = &cancel;
  part.progress = [&](const TuneProgress& p) {
    if (p.evaluations == 47) cancel = true;  // in the local phase
  };
  const TuneResult stopped = RunTune(*loaded.tune, part);
  EXPECT_EQ(stopped.outcome, StudyOutcome::kCancelled);
  EXPECT_EQ(stopped.history.size(), 47u);
  EXPECT_FALSE(fs::exists(part.out_dir / "best.yaml"));

  EXPECT_EQ(RunTune(*loaded.tune, TuneOptions{part.out_dir, 0, false, nullptr, {}}).outcome,
            StudyOutcome::kBadInput);  // history.csv exists: --resume, or another folder
  // another objective (same keys, so the same header) is not this history's
  TuneSpec changed = *loaded.tune;
  std::string why;
  std::size_t offset = 0;
  changed.objective = *ParseObjective("mean(rms_Lh_e_m) + 3 * mean(rms_phi_e_rad)", why, offset);
  const TuneResult refused = RunTune(changed, TuneOptions{part.out_dir, 0, true, nullptr, {}});
  EXPECT_EQ(refused.outcome, StudyOutcome::kBadInput);
  ASSERT_FALSE(refused.messages.empty());
  EXPECT_NE(refused.messages.front().find("fingerprint.txt: not this tune's"), std::string::npos)
      << refused.messages.front();
  // a line cut by a kill (no newline) is dropped and made again
  std::ofstream(part.out_dir / "history.csv", std::ios::app) << "47,bobyqa,-0.41";
  cancel = false;
  part.resume = true;
  int replayed = 0;
  part.progress = [&](const TuneProgress& p) { replayed += p.replayed ? 1 : 0; };
  const TuneResult resumed = RunTune(*loaded.tune, part);
  ASSERT_EQ(resumed.outcome, StudyOutcome::kOk);
  EXPECT_EQ(replayed, 47);
  EXPECT_EQ(ReadFile(part.out_dir / "history.csv"), ReadFile(whole.out_dir / "history.csv"));
  EXPECT_EQ(ReadFile(part.out_dir / "best.yaml"), ReadFile(whole.out_dir / "best.yaml"));
}

}  // namespace
}  // namespace twistbench
