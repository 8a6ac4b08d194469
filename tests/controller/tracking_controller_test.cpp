#include "controller/tracking_controller.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/unicycle.hpp"

namespace twistbench {
namespace {

using testing::ConstantTwistReference;
using testing::MoveUnicycle;

// closes the loop around an exact unicycle, commanding the twist of the sent wheel speeds
struct LoopResult {
  std::vector<double> t;
  std::vector<ControlOutput> out;
};

LoopResult CloseLoop(const ControllerConfig& config, const Reference& ref, Pose2 robot,
                     double duration_s, const DriveGeometry& geometry = DriveGeometry{}) {
  TrackingController controller(config, FormationConfig{}, geometry);
  LoopResult r;
  const auto n = static_cast<long>(std::llround(duration_s / config.period_s));
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * config.period_s;
    const ControlOutput out = controller.Update(robot, ref.Sample(t));
    r.t.push_back(t);
    r.out.push_back(out);
    const Twist2 tw = TwistFromWheelSpeeds(out.wheels, geometry);
    robot = MoveUnicycle(robot, tw.v_mps, tw.w_radps, config.period_s);
  }
  return r;
}

// with u1 = 0, eq. (11) gives de/dt = -ke e exactly in continuous time; a 1 ms period
// approximates it to O(ke Ts) relative, i.e. about 0.1 % of e(0) over the run
TEST(TrackingControllerTest, FeedbackLinearizationDecaysExponentially) {
  ControllerConfig config;
  config.type = "fl";
  config.period_s = 1e-3;
  const ConstantTwistReference ref({0.0, 0.0, 0.0}, 0.3, 0.1);
  const LoopResult r = CloseLoop(config, ref, {-0.9, 0.1, 0.2}, 4.0);
  const Eigen::Vector2d e0 = r.out.front().error.e;
  ASSERT_GT(std::abs(e0(0)), 0.1);
  ASSERT_GT(std::abs(e0(1)), 0.1);
  for (std::size_t k = 0; k < r.t.size(); k += 100) {
    for (int i = 0; i < 2; ++i) {
      const double expected = e0(i) * std::exp(-config.ke[i] * r.t[k]);
      EXPECT_NEAR(r.out[k].error.e(i), expected, 2e-3 * std::abs(e0(i)))
          << "channel " << i << " t " << r.t[k];
    }
  }
}

// the paper's period and gains: the integral term makes e decay and stay near zero on a circle
TEST(TrackingControllerTest, StsmcConvergesFromLargeInitialError) {
  ControllerConfig config;  // the paper's gains, Ts = 0.1 s
  const ConstantTwistReference ref({0.0, 0.0, 0.0}, 0.3, 0.15);
  const LoopResult r = CloseLoop(config, ref, {-1.0, 0.6, 0.5}, 60.0);
  ASSERT_GT(std::abs(r.out.front().error.e(0)), 0.3);
  // after 40 s (about 10 time constants of the slower channel's ke2 = 0.35 1/s... and the
  // integral's slow mode) the errors are within 1 cm and 1 deg
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    if (r.t[k] < 40.0) continue;
    EXPECT_LT(std::abs(r.out[k].error.e(0)), 0.01) << r.t[k];
    EXPECT_LT(std::abs(r.out[k].error.e(1)), DegToRad(1.0)) << r.t[k];
  }
}

TEST(TrackingControllerTest, SmcReachesBandOfKTs) {
  ControllerConfig config;
  config.type = "smc";
  const ConstantTwistReference ref({0.0, 0.0, 0.0}, 0.3, 0.15);
  const LoopResult r = CloseLoop(config, ref, {-1.0, 0.6, 0.5}, 60.0);
  // a sampled sign law zig-zags with amplitude about K Ts = 0.01 around s = 0
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    if (r.t[k] < 40.0) continue;
    for (int i = 0; i < 2; ++i) EXPECT_LT(std::abs(r.out[k].s[i]), 2.5 * 0.1 * 0.1) << r.t[k];
  }
}

TEST(TrackingControllerTest, CancelInitialErrorStartsOnTheSurface) {
  ControllerConfig config;
  config.integral_init = IntegralInit::kCancelInitialError;
  TrackingController controller(config, FormationConfig{}, DriveGeometry{});
  const ConstantTwistReference ref({0.0, 0.0, 0.0}, 0.3, 0.0);
  const ControlOutput out = controller.Update({-1.0, 0.5, 0.3}, ref.Sample(0.0));
  EXPECT_NEAR(out.s[0], 0.0, 1e-15);
  EXPECT_NEAR(out.s[1], 0.0, 1e-15);
  EXPECT_GT(std::abs(out.error.e(0)), 0.1);
}

// the integral and sigma advance after the command: s(t0) = e(t0), s(t1) = e(t1) + ke Ts e(t0)
TEST(TrackingControllerTest, ForwardEulerUpdatesAfterTheCommand) {
  ControllerConfig config;
  TrackingController controller(config, FormationConfig{}, DriveGeometry{});
  const ConstantTwistReference ref({0.0, 0.0, 0.0}, 0.3, 0.0);
  const Pose2 robot{-1.0, 0.5, 0.3};
  const ControlOutput a = controller.Update(robot, ref.Sample(0.0));
  EXPECT_EQ(a.s[0], a.error.e(0));
  EXPECT_EQ(a.sigma[0], 0.0);
  const ControlOutput b = controller.Update(robot, ref.Sample(0.1));
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(b.s[i], b.error.e(i) + config.ke[i] * 0.1 * a.error.e(i), 1e-15);
    EXPECT_NEAR(b.sigma[i], 0.1 * (-config.k[2] * Sign(a.s[i]) - config.k[3] * a.s[i]), 1e-15);
  }
}

// wheel speeds by eq. (18) with the full track
TEST(TrackingControllerTest, WheelSpeedsUseTheFullTrack) {
  const DriveGeometry g{0.0975, 0.33};
  const WheelSpeeds w = WheelSpeedsFromTwist({0.5, 1.0}, g);
  EXPECT_DOUBLE_EQ(w.right_radps, (0.5 + 0.165) / 0.0975);
  EXPECT_DOUBLE_EQ(w.left_radps, (0.5 - 0.165) / 0.0975);
  const Twist2 back = TwistFromWheelSpeeds(w, g);
  EXPECT_NEAR(back.v_mps, 0.5, 1e-15);
  EXPECT_NEAR(back.w_radps, 1.0, 1e-14);
}

// limits clamp v, w and the wheels (keeping curvature), and freeze the integral and sigma
TEST(TrackingControllerTest, SaturationClampsAndFreezesIntegral) {
  ControllerConfig config;
  config.limits.v_max_mps = 0.2;
  config.limits.w_max_radps = 0.5;
  config.limits.wheel_max_radps = 2.0;
  TrackingController controller(config, FormationConfig{}, DriveGeometry{});
  const ConstantTwistReference ref({0.0, 0.0, 0.0}, 0.5, 0.0);
  const Pose2 robot{-3.0, 1.5, 1.0};  // far off: the raw command is large
  const ControlOutput a = controller.Update(robot, ref.Sample(0.0));
  ASSERT_TRUE(a.saturated);
  EXPECT_LE(std::abs(a.command.v_mps), 0.2 + 1e-12);
  EXPECT_LE(std::abs(a.command.w_radps), 0.5 + 1e-12);
  EXPECT_LE(std::max(std::abs(a.wheels.right_radps), std::abs(a.wheels.left_radps)), 2.0 + 1e-12);
  const ControlOutput b = controller.Update(robot, ref.Sample(0.0));
  // frozen: the same state gives the same s and sigma
  EXPECT_EQ(b.s, a.s);
  EXPECT_EQ(b.sigma, a.sigma);
  // without limits the integral moves
  TrackingController free_controller(ControllerConfig{}, FormationConfig{}, DriveGeometry{});
  const ControlOutput c = free_controller.Update(robot, ref.Sample(0.0));
  EXPECT_FALSE(c.saturated);
  EXPECT_NE(free_controller.Update(robot, ref.Sample(0.0)).s, c.s);
}

TEST(TrackingControllerTest, SignOfZeroIsZero) {
  EXPECT_EQ(Sign(0.0), 0.0);
  EXPECT_EQ(Sign(-0.0), 0.0);
  EXPECT_EQ(Sign(1e-300), 1.0);
  EXPECT_EQ(Sign(-2.0), -1.0);
}

TEST(TrackingControllerTest, BoundaryLayerIsLinearInsideTheLayer) {
  ControllerConfig config;
  config.type = "smc_bl";
  config.smc_gain = {0.1, 0.2};
  config.boundary_layer = {0.5, 0.5};  // wide enough that s(0) is inside
  TrackingController controller(config, FormationConfig{}, DriveGeometry{});
  const ConstantTwistReference ref({0.0, 0.0, 0.0}, 0.3, 0.0);
  const ControlOutput out = controller.Update({-0.42, -0.2, 0.0}, ref.Sample(0.0));
  for (int i = 0; i < 2; ++i) {
    if (std::abs(out.s[i]) < 0.5) {
      EXPECT_NEAR(out.u1[i], -config.smc_gain[i] * out.s[i] / 0.5, 1e-15);
    } else {
      EXPECT_NEAR(out.u1[i], -config.smc_gain[i] * Sign(out.s[i]), 1e-15);
    }
  }
}

}  // namespace
}  // namespace twistbench

namespace twistbench {
namespace {

// the registry is the one list of laws, generated from controller/laws/: a law per file, named
// as its file, each name once, each factory makes its law
TEST(ControlLawTest, RegistryNamesEveryLawOnceAndMakesIt) {
  const ControllerConfig config;
  std::vector<std::string> names;
  for (const ControlLawInfo& info : ControlLaws()) {
    EXPECT_EQ(FindControlLaw(info.name), &info);
    EXPECT_EQ(std::count(names.begin(), names.end(), info.name), 0) << info.name;
    names.push_back(info.name);
    const std::unique_ptr<ControlLaw> law = info.make(config);
    ASSERT_NE(law, nullptr) << info.name;
    EXPECT_EQ(law->Output(0, 0.0), 0.0) << info.name;  // sign(0) = 0, no state yet
  }
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(TWISTBENCH_SOURCE_DIR) +
                                                               "/controller/laws")) {
    if (entry.path().extension() == ".cpp") files.push_back(entry.path().stem().string());
  }
  std::sort(files.begin(), files.end());
  EXPECT_EQ(names, files);
  // the paper's two laws among them
  EXPECT_NE(FindControlLaw("stsmc"), nullptr);
  EXPECT_NE(FindControlLaw("smc"), nullptr);
  EXPECT_EQ(FindControlLaw("pid"), nullptr);
}

// eqs. (12)-(13) to the letter: u1 = -k1 sign(s) |s|^1/2 - k2 s + sigma, and sigma advances by
// forward Euler, sigma += Ts (-k3 sign(s) - k4 s); per channel
TEST(ControlLawTest, SuperTwistingIsEquationsTwelveAndThirteen) {
  ControllerConfig config;
  config.k = {0.5, 0.2, 0.3, 0.4};
  const std::unique_ptr<ControlLaw> law = FindControlLaw("stsmc")->make(config);
  const double s = -0.04;
  EXPECT_DOUBLE_EQ(law->Output(1, s), 0.5 * 0.2 + 0.2 * 0.04);
  law->Advance(1, s, 0.1);
  const double sigma = 0.1 * (0.3 + 0.4 * 0.04);
  EXPECT_DOUBLE_EQ(law->State(1), sigma);
  EXPECT_EQ(law->State(0), 0.0);
  EXPECT_DOUBLE_EQ(law->Output(1, s), 0.5 * 0.2 + 0.2 * 0.04 + sigma);
  law->Reset();
  EXPECT_EQ(law->State(1), 0.0);
  // the baselines
  config.smc_gain = {0.1, 0.3};
  config.boundary_layer = {0.05, 0.2};
  EXPECT_DOUBLE_EQ(FindControlLaw("smc")->make(config)->Output(1, s), 0.3);
  EXPECT_DOUBLE_EQ(FindControlLaw("smc_bl")->make(config)->Output(1, s), 0.3 * 0.04 / 0.2);
  EXPECT_DOUBLE_EQ(FindControlLaw("smc_bl")->make(config)->Output(0, -1.0), 0.1);
  EXPECT_EQ(FindControlLaw("fl")->make(config)->Output(1, s), 0.0);
}

}  // namespace
}  // namespace twistbench
