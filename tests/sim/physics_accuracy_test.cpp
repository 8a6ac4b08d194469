// The default physics settings keep the accuracy the convergence study chose them by
// (docs/physics_convergence.md, tools/physics_convergence.py): the defaults' tolerance, what a
// study needs. On all six of the study's manoeuvres, with its overrides, the Bullet robot at its
// defaults (kDefaultPhysicsRateHz, 10 solver iterations) and at the study's finest setting
// (4 kHz, 20 iterations) follow the same true path to within 3.5 mm RMS, end with the same
// status, and give each of RMS and max Lh_e, RMS phi_e and the TV of w_cmd within 2 % or 1 mm,
// 1 mm, 2 mrad, 0.01 rad/s per s. The spin and the circle are where the old 1 kHz default failed
// it (max Lh_e 1.5 mm, RMS phi_e 2.8 mrad away); the push is where the true paths differ most.
// A change that coarsens the default's solve (a rate, an iteration count, a contact setting)
// fails here before it reaches a study. MuJoCo's paper path is held to the same; its push is
// not: its stiffened contact is 8 steps long at 2 kHz and 16 at 4 kHz, and the slide the push
// causes differs between the two (docs/validation.md, "Bullet against MuJoCo").
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/pioneer_model.hpp"
#include "sim/loader/scenario_loader.hpp"
#include "sim/run/runner.hpp"

namespace twistbench {
namespace {

struct AccuracyCase {
  const char* name;
  const char* file;                         // under scenarios/
  const char* backend;                      // robot.backend
  std::vector<std::string> overrides = {};  // what the study sets (tools/physics_manoeuvres.py)
};

class PhysicsAccuracyTest : public ::testing::TestWithParam<AccuracyCase> {};

RunResult RunFile(const std::string& file, std::vector<std::string> overrides) {
  const LoadResult loaded = LoadScenario(file, overrides);
  for (const ConfigError& e : loaded.errors) ADD_FAILURE() << e.Format();
  if (!loaded.scenario) return {};
  return RunScenario(*loaded.scenario);
}

TEST_P(PhysicsAccuracyTest, DefaultStaysWithinItsMeasuredAccuracyOfTheFinestSetting) {
  const AccuracyCase& c = GetParam();
  const std::string file = std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/" + c.file;
  std::vector<std::string> coarse_set = c.overrides;
  coarse_set.push_back(std::string("robot.backend=") + c.backend);
  const RunResult coarse = RunFile(file, coarse_set);
  std::vector<std::string> fine = coarse_set;
  fine.push_back("physics_rate_hz=4000");
  if (std::string(c.backend) == "bullet") fine.push_back("robot.bullet.solver_iterations=20");
  const RunResult finest = RunFile(file, fine);
  ASSERT_EQ(coarse.status, finest.status);
  ASSERT_EQ(coarse.rows.size(), finest.rows.size());
  ASSERT_FALSE(coarse.rows.empty());
  double sum = 0.0;
  for (std::size_t k = 0; k < coarse.rows.size(); ++k) {
    const Pose2& a = coarse.rows[k].true_pose;
    const Pose2& b = finest.rows[k].true_pose;
    sum += (a.x_m - b.x_m) * (a.x_m - b.x_m) + (a.y_m - b.y_m) * (a.y_m - b.y_m);
  }
  const double rms = std::sqrt(sum / static_cast<double>(coarse.rows.size()));
  testing::Measured((std::string(c.name) + ": true position RMS against 4 kHz, m").c_str(), rms);
  EXPECT_LT(rms, 3.5e-3);
  const RunMetrics& m = coarse.metrics;
  const RunMetrics& f = finest.metrics;
  const auto near = [](double x, double y, double floor) {
    return std::abs(x - y) <= std::max(0.02 * std::abs(y), floor);
  };
  EXPECT_TRUE(near(m.channel[0].rms, f.channel[0].rms, 1e-3))
      << m.channel[0].rms << " vs " << f.channel[0].rms;
  EXPECT_TRUE(near(m.channel[0].max_abs, f.channel[0].max_abs, 1e-3))
      << m.channel[0].max_abs << " vs " << f.channel[0].max_abs;
  EXPECT_TRUE(near(m.channel[1].rms, f.channel[1].rms, 2e-3))
      << m.channel[1].rms << " vs " << f.channel[1].rms;
  EXPECT_TRUE(near(m.tv_w_cmd_radps_per_s, f.tv_w_cmd_radps_per_s, 1e-2))
      << m.tv_w_cmd_radps_per_s << " vs " << f.tv_w_cmd_radps_per_s;
}

INSTANTIATE_TEST_SUITE_P(
    Defaults, PhysicsAccuracyTest,
    ::testing::Values(AccuracyCase{"bullet_paper_path", "paper_path_bullet.yaml", "bullet"},
                      AccuracyCase{"bullet_push", "disturbances/push.yaml", "bullet"},
                      AccuracyCase{"bullet_spin", "physics/spin.yaml", "bullet"},
                      AccuracyCase{"bullet_circle", "physics/circle.yaml", "bullet"},
                      AccuracyCase{"bullet_straight_stop", "physics/straight_stop.yaml", "bullet"},
                      AccuracyCase{"bullet_friction_patch",
                                   "disturbances/friction_patch.yaml",
                                   "bullet",
                                   {"disturbances[0].friction=0.02",
                                    "disturbances[0].lateral_friction=0.02"}},
                      AccuracyCase{"mujoco_paper_path", "paper_path_bullet.yaml", "mujoco"}),
    [](const ::testing::TestParamInfo<AccuracyCase>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace twistbench
