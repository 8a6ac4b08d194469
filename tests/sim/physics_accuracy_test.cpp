// Every backend's default physics settings keep the accuracy the convergence study chose them by
// (docs/physics_convergence.md, tools/physics_convergence.py): the defaults' tolerance, what a
// study needs. On the study's manoeuvres, with its overrides, a backend at its defaults and at
// its finest setting follow the same true path to within 3.5 mm RMS, end with the same status,
// and give each of RMS and max Lh_e, RMS phi_e and the TV of w_cmd within 2 % or 1 mm, 1 mm,
// 2 mrad, 0.01 rad/s per s. The finest settings are the study's: Bullet 4 kHz with 20 solver
// iterations, MuJoCo 8 kHz, the kinematic and dynamic robots 4 kHz. On Bullet the spin is where
// 1.4 kHz fails (RMS phi_e), the push where the true paths differ most. MuJoCo's push is not
// held: its slide after the push does not converge with the step (3.5, 13.6, 2.1 and 8.2 mm RMS
// from 8 kHz at 2, 3, 4 and 6 kHz), so no rate below 8 kHz keeps it within 3.5 mm but by chance.
// The kinematic and dynamic robots take no forces or terrain: they run the first four. A change
// that coarsens a default's solve (a rate, an iteration count, a contact setting) fails here
// before it reaches a study.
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
  std::string name;
  std::string file;                         // under scenarios/
  std::string backend;                      // robot.backend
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
  coarse_set.push_back("robot.backend=" + c.backend);
  const RunResult coarse = RunFile(file, coarse_set);
  std::vector<std::string> fine = coarse_set;
  fine.push_back(c.backend == "mujoco" ? "physics_rate_hz=8000" : "physics_rate_hz=4000");
  if (c.backend == "bullet") fine.push_back("robot.bullet.solver_iterations=20");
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
  testing::Measured((c.name + ": true position RMS against the finest setting, m").c_str(), rms);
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

// the study's manoeuvres on each backend that takes them (MuJoCo's push left out: see above)
std::vector<AccuracyCase> Cases() {
  struct Manoeuvre {
    std::string name, file;
    std::vector<std::string> overrides;
    bool forces;  // a force or terrain the kinematic and dynamic robots do not take
  };
  const std::vector<Manoeuvre> manoeuvres = {
      {"straight_stop", "physics/straight_stop.yaml", {}, false},
      {"spin", "physics/spin.yaml", {}, false},
      {"circle", "physics/circle.yaml", {}, false},
      {"paper_path", "paper_path_bullet.yaml", {}, false},
      {"push", "disturbances/push.yaml", {}, true},
      {"friction_patch",
       "disturbances/friction_patch.yaml",
       {"disturbances[0].friction=0.02", "disturbances[0].lateral_friction=0.02"},
       true}};
  std::vector<AccuracyCase> cases;
  for (const char* backend : {"bullet", "mujoco", "dynamic", "kinematic"}) {
    const bool engine = std::string(backend) == "bullet" || std::string(backend) == "mujoco";
    for (const Manoeuvre& m : manoeuvres) {
      if (m.forces && !engine) continue;
      if (std::string(backend) == "mujoco" && m.name == "push") continue;
      cases.push_back({std::string(backend) + "_" + m.name, m.file, backend, m.overrides});
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Defaults, PhysicsAccuracyTest, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<AccuracyCase>& p) {
                           return p.param.name;
                         });

}  // namespace
}  // namespace twistbench
