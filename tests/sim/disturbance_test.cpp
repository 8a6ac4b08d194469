// Disturbances and parameter errors change the run in the expected direction and by a plausible
// amount; a zero-magnitude disturbance changes nothing.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/config_fixtures.hpp"
#include "sim/kinematic/kinematic_robot.hpp"
#include "sim/loader/scenario_loader.hpp"
#include "sim/run/disturbed_robot.hpp"
#include "sim/run/recorder.hpp"
#include "sim/run/runner.hpp"

namespace twistbench {
namespace {

// straight along +x at 0.3 m/s from the formation point: the robot starts where it should be
const char* kStraight = R"(
name: straight
duration_s: 20
robot: {backend: bullet, model: ../models/pioneer3dx.yaml,
        initial_pose: {x_m: -0.412132, y_m: -0.212132, theta_deg: 0}}
reference:
  type: velocity_profile
  knots: [[0, 0.3, 0]]
controller: {type: stsmc}
)";

Scenario Load(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  return testing::LoadAsBundledScenario(yaml, overrides);
}

// an entry of `disturbances:` as a scenario file writes it (its stream the hash of its text,
// unless it says `stream:`)
using testing::Disturbance;

const LogRow& At(const RunResult& r, double t) {
  return r.rows.at(static_cast<std::size_t>(std::llround(t / 0.1)));
}

void Measured(const char* what, double value) {
  std::printf("[ measured ] %s = %.6g\n", what, value);
}

// a 100 N push along +y for 0.2 s: more than the tyres' and the caster's lateral friction
// (0.9 x 88 N at most), so the robot slides sideways before the controller brings it back (a
// 40 N push moves it by 2 mm only: the tyres hold)
TEST(DisturbanceTest, PushTowardsPlusYMovesTheRobotTowardsPlusY) {
  Scenario sc = Load(kStraight);
  const RunResult calm = RunScenario(sc);
  // at the centre of mass
  sc.disturbances.push_back(
      Disturbance("{type: force, start_s: 5, duration_s: 0.2, profile: pulse, "
                  "force_n: [0, 100, 0], point_m: [-0.06, 0, 0.16]}"));
  const RunResult pushed = RunScenario(sc);
  const double dy = At(pushed, 5.5).true_pose.y_m - At(calm, 5.5).true_pose.y_m;
  Measured("y displacement 0.3 s after the push, m", dy);
  EXPECT_GT(dy, 0.02);
  EXPECT_LT(dy, 0.5);
  EXPECT_EQ(At(pushed, 5.0).active, std::vector<int>{0});
  EXPECT_TRUE(At(pushed, 6.0).active.empty());
}

// an impulse of the same size acts the same way, once
TEST(DisturbanceTest, ImpulseMovesTheRobotOnce) {
  Scenario sc = Load(kStraight);
  const RunResult calm = RunScenario(sc);
  sc.disturbances.push_back(
      Disturbance("{type: force, start_s: 5, profile: impulse, "
                  "impulse_ns: [0, -10, 0], point_m: [-0.06, 0, 0.16]}"));
  const RunResult kicked = RunScenario(sc);
  EXPECT_LT(At(kicked, 5.5).true_pose.y_m - At(calm, 5.5).true_pose.y_m, -0.005);
  int active = 0;
  for (const LogRow& row : kicked.rows) active += row.active.empty() ? 0 : 1;
  EXPECT_EQ(active, 1);
}

// a low-friction patch on the path raises the wheels' side slip: a sine on w makes the tyres
// work, and the mean lateral slip speed over the periods with the robot on the patch (x in
// [1, 3]) grows
TEST(DisturbanceTest, LowFrictionPatchRaisesSlip) {
  auto side_slip_on_patch = [](const RunResult& r) {
    double sum = 0.0;
    int n = 0;
    for (const LogRow& row : r.rows) {
      if (row.true_pose.x_m < 1.2 || row.true_pose.x_m > 2.8) continue;
      sum +=
          std::abs(row.telemetry.lateral_slip_mps[0]) + std::abs(row.telemetry.lateral_slip_mps[1]);
      ++n;
    }
    return sum / std::max(n, 1);
  };
  // the plant's answer to the wiggle, not the firmware's smoothing of it: no ramps
  Scenario sc = Load(kStraight, {"robot.firmware=ideal"});
  sc.disturbances.push_back(
      Disturbance("{type: velocity_input, start_s: 2, w_amplitude_radps: 1.5, frequency_hz: 1}"));
  const RunResult grip = RunScenario(sc);
  sc.disturbances.push_back(Disturbance(
      "{type: friction_patch, polygon_m: [[1, -2], [3, -2], [3, 2], [1, 2]], friction: 0.05}", 1));
  const RunResult slide = RunScenario(sc);
  Measured("mean side slip on grip, m/s", side_slip_on_patch(grip));
  Measured("mean side slip on the patch, m/s", side_slip_on_patch(slide));
  EXPECT_GT(side_slip_on_patch(slide), 3.0 * side_slip_on_patch(grip));
}

// 10 kg more on a 9 kg robot: accelerating at 1 m/s^2 takes about twice the torque (9 N of
// inertial force, 0.44 N m per wheel, against 19 N and 0.93 N m, plus friction)
TEST(DisturbanceTest, PayloadRaisesWheelTorques) {
  auto mean_torque_accelerating = [](const RunResult& r) {
    double sum = 0.0;
    int n = 0;
    for (const LogRow& row : r.rows) {
      if (row.t_s < 1.1 || row.t_s > 1.5) continue;
      sum += row.telemetry.motor_torque_nm[0] + row.telemetry.motor_torque_nm[1];
      ++n;
    }
    return sum / n;
  };
  std::string yaml = kStraight;
  yaml.replace(yaml.find("[[0, 0.3, 0]]"), 13,
               "[[0, 0, 0], [1, 0, 0], [1.5, 0.5, 0], [3, 0.5, 0]]");
  yaml.replace(yaml.find("x_m: -0.412132"), 14, "x_m: -0.412132");
  Scenario sc = Load(yaml, {"controller.feedback=ground_truth", "duration_s=3"});
  const RunResult light = RunScenario(sc);
  sc.disturbances.push_back(Disturbance("{type: payload, mass_kg: 10, offset_m: [-0.05, 0, 0.3]}"));
  const RunResult heavy = RunScenario(sc);
  Measured("mean torque accelerating, no payload, N m", mean_torque_accelerating(light));
  Measured("mean torque accelerating, 10 kg payload, N m", mean_torque_accelerating(heavy));
  EXPECT_GT(mean_torque_accelerating(heavy), 1.5 * mean_torque_accelerating(light));
  EXPECT_EQ(heavy.status, RunStatus::kOk);
}

// the plant's wheels are 5 % larger than the odometry believes: every tick carries 5 % more
// distance than counted, so the true distance is 1.05 times the odometry's (geometry, exact for
// rolling without slip: the kinematic backend)
TEST(DisturbanceTest, WheelRadiusErrorGivesTheOdometryDriftGeometryPredicts) {
  Scenario sc = Load(kStraight, {"robot.backend=kinematic", "controller.feedback=odometry"});
  sc.parameter_errors.wheel_radius = ParameterError{true, 0.05};
  const RunResult r = RunScenario(sc);
  const LogRow& first = r.rows.front();
  const LogRow& last = r.rows.back();
  const double true_dist = last.true_pose.x_m - first.true_pose.x_m;
  const double odom_dist = last.odometry_pose.x_m - first.odometry_pose.x_m;
  Measured("true / odometry distance", true_dist / odom_dist);
  EXPECT_NEAR(true_dist / odom_dist, 1.05, 1e-3);
}

// commands that arrive 3 periods late make the tracking worse
TEST(DisturbanceTest, CommandDelayRaisesTheTrackingError) {
  Scenario sc = Load(kStraight, {"robot.backend=kinematic", "reference.knots[0][2]=0.3",
                                 "robot.initial_pose.x_m=-0.8"});
  const RunResult prompt = RunScenario(sc);
  sc.disturbances.push_back(Disturbance("{type: command_delay, periods: 3, jitter_s: 0.05}"));
  const RunResult late = RunScenario(sc);
  Measured("IAE of Lh_e, prompt", prompt.metrics.channel[0].iae);
  Measured("IAE of Lh_e, 0.3 s late", late.metrics.channel[0].iae);
  EXPECT_GT(late.metrics.channel[0].iae, 1.2 * prompt.metrics.channel[0].iae);
}

// a dropped command leaves the previous one in force; with every command dropped the robot
// never moves
TEST(DisturbanceTest, DroppedCommandsNeverArrive) {
  Scenario sc = Load(kStraight, {"robot.backend=kinematic", "duration_s=3"});
  sc.disturbances.push_back(Disturbance("{type: command_drop, probability: 1}"));
  const RunResult r = RunScenario(sc);
  EXPECT_EQ(r.rows.back().true_pose.x_m, r.rows.front().true_pose.x_m);
}

// on the kinematic backend a bias on v moves the robot ahead of where it is told to be
TEST(DisturbanceTest, VelocityInputBiasOnKinematic) {
  Scenario sc = Load(kStraight, {"robot.backend=kinematic", "controller.type=fl"});
  sc.disturbances.push_back(
      Disturbance("{type: velocity_input, start_s: 5, duration_s: 1, v_bias_mps: 0.1}"));
  const RunResult calm =
      RunScenario(Load(kStraight, {"robot.backend=kinematic", "controller.type=fl"}));
  const RunResult biased = RunScenario(sc);
  // 0.1 m/s for 1 s: 10 cm ahead at 6 s, less what the controller has taken back by then
  const double ahead = At(biased, 6.0).true_pose.x_m - At(calm, 6.0).true_pose.x_m;
  Measured("ahead after a 1 s bias of 0.1 m/s, m", ahead);
  EXPECT_GT(ahead, 0.03);
  EXPECT_LT(ahead, 0.1);
}

// a failed left motor: the left wheel gets no torque, the robot swerves left and the tracking
// error grows beyond the undisturbed run's
TEST(DisturbanceTest, MotorFailureSwervesTheRobot) {
  Scenario sc = Load(kStraight);
  const RunResult healthy = RunScenario(sc);
  sc.disturbances.push_back(Disturbance("{type: motor_failure, start_s: 5, wheel: left}"));
  const RunResult broken = RunScenario(sc);
  EXPECT_GT(broken.metrics.channel[0].iae, 3.0 * healthy.metrics.channel[0].iae);
  for (const LogRow& row : broken.rows) {
    if (row.t_s > 5.05) {
      EXPECT_EQ(row.telemetry.motor_torque_nm[1], 0.0) << row.t_s;
    }
  }
}

// gyro bias: the odometry's heading drifts by bias * time (gyro weight 1)
TEST(DisturbanceTest, GyroBiasTurnsTheOdometry) {
  Scenario sc = Load(kStraight, {"robot.backend=kinematic", "duration_s=10"});
  sc.disturbances.push_back(Disturbance("{type: gyro_bias, bias_radps: 0.01}"));
  const RunResult r = RunScenario(sc);
  const LogRow& last = r.rows.back();
  EXPECT_NEAR(last.odometry_pose.theta_rad - last.true_pose.theta_rad, 0.1, 2e-3);
}

// a ramp across the path is solid ground: climbing its 1:10 slope takes more drive torque
// (9 kg x 9.81 x 0.1 = 8.8 N, about 0.4 N m per wheel when the drive wheels carry the climb)
// while the drive wheels are on the slope (x from 0.95 to 1.75 m)
TEST(DisturbanceTest, RampIsSolidGround) {
  auto mean_torque_on_slope = [](const RunResult& r) {
    double sum = 0.0;
    int n = 0;
    for (const LogRow& row : r.rows) {
      if (row.true_pose.x_m < 1.05 || row.true_pose.x_m > 1.65) continue;
      sum += row.telemetry.motor_torque_nm[0] + row.telemetry.motor_torque_nm[1];
      ++n;
    }
    return sum / std::max(n, 1);
  };
  Scenario sc = Load(kStraight, {"controller.feedback=ground_truth"});
  const RunResult flat = RunScenario(sc);
  sc.disturbances.push_back(Disturbance(
      "{type: ramp, at_m: [2, 0], width_m: 3, height_m: 0.08, run_m: 0.8, top_m: 0.5}"));
  const RunResult hill = RunScenario(sc);
  ASSERT_EQ(hill.status, RunStatus::kOk) << hill.reason;
  Measured("mean torque (both wheels) flat, N m", mean_torque_on_slope(flat));
  Measured("mean torque (both wheels) on the slope, N m", mean_torque_on_slope(hill));
  EXPECT_GT(mean_torque_on_slope(hill), mean_torque_on_slope(flat) + 0.4);
}

// encoder slip on one wheel: the odometry under-reads that wheel by the slip fraction (a scale
// error over- or under-reads it by its own factor); encoder noise perturbs the reading without
// accumulating; odometry noise accumulates with distance
TEST(DisturbanceTest, EncoderFaultsShowInTheTicks) {
  auto ticks_after = [](std::vector<DisturbanceSpec> specs) {
    KinematicRobot inner(DriveGeometry{}, Pose2{});
    DisturbedRobot robot(inner, inner, std::move(specs), DriveGeometry{}, 0.1, 1e-3, 1);
    robot.Configure();
    robot.Activate();
    robot.Write(0.0, {2.0, 2.0});
    std::array<std::int64_t, 2> ticks{};
    for (int k = 0; k <= 50; ++k) {
      SensorState s;
      EXPECT_TRUE(robot.Read(0.1 * k, s).ok);
      ticks = s.encoder_ticks;
      for (int j = 0; j < 100; ++j) robot.Step(1e-3);
    }
    return ticks;  // after 5 s at 2 rad/s: 10 rad, 1e7 ticks of 1e-6 rad
  };
  const auto clean = ticks_after({});
  EXPECT_NEAR(static_cast<double>(clean[0]), 1e7, 10.0);
  const auto slipped =
      ticks_after({Disturbance("{type: encoder_slip, wheel: right, fraction: 0.05}")});
  EXPECT_NEAR(static_cast<double>(slipped[0]), 0.95e7, 10.0);
  EXPECT_EQ(slipped[1], clean[1]);
  // a scale error on the left wheel: it counts 1.02 times its rotation, the right one as it is
  const auto scaled =
      ticks_after({Disturbance("{type: encoder_scale, wheel: left, scale_error: 0.02}")});
  EXPECT_NEAR(static_cast<double>(scaled[1]), 1.02e7, 10.0);
  EXPECT_EQ(scaled[0], clean[0]);
  const auto noisy = ticks_after({Disturbance("{type: encoder_noise, std_ticks: 100}")});
  EXPECT_NE(noisy[0], clean[0]);
  EXPECT_NEAR(static_cast<double>(noisy[0]), static_cast<double>(clean[0]), 500.0);  // 5 sigma
  const auto drifted = ticks_after({Disturbance("{type: odometry_noise, std_fraction: 0.05}")});
  // 50 increments of 2e5 ticks, each off by 5 %: a random walk of ~0.05 x 2e5 x sqrt(50) = 7e4
  EXPECT_GT(std::abs(static_cast<double>(drifted[0] - clean[0])), 1000.0);
  EXPECT_LT(std::abs(static_cast<double>(drifted[0] - clean[0])), 5 * 7.1e4);
}

// gyro drift: the bias grows linearly, so the heading error grows with the square of time
TEST(DisturbanceTest, GyroDriftGrowsQuadratically) {
  Scenario sc = Load(
      kStraight, {"robot.backend=kinematic", "duration_s=10", "controller.feedback=ground_truth"});
  sc.disturbances.push_back(Disturbance("{type: gyro_drift, drift_radps_per_s: 0.002}"));
  const RunResult r = RunScenario(sc);
  // heading error = drift t^2 / 2 = 0.1 rad at 10 s (the ground-truth loop keeps the truth on
  // track)
  const LogRow& last = r.rows.back();
  EXPECT_NEAR(last.odometry_pose.theta_rad - last.true_pose.theta_rad, 0.1, 2e-3);
}

// backlash and a dead zone make the velocity loop's job harder: the tracking gets worse
TEST(DisturbanceTest, BacklashAndDeadZoneDegradeTracking) {
  // the drive train's faults seen directly, without the firmware's ramps in front
  Scenario sc = Load(kStraight, {"reference.knots[0][2]=0.3", "controller.feedback=ground_truth",
                                 "duration_s=12", "robot.firmware=ideal"});
  const RunResult clean = RunScenario(sc);
  sc.disturbances = {Disturbance("{type: backlash, backlash_deg: 5}"),
                     Disturbance("{type: motor_dead_zone, dead_zone_v: 2}", 1)};
  const RunResult sloppy = RunScenario(sc);
  ASSERT_EQ(sloppy.status, RunStatus::kOk) << sloppy.reason;
  Measured("IAE of phi_e, clean", clean.metrics.channel[1].iae);
  Measured("IAE of phi_e, 5 deg backlash + 2 V dead zone", sloppy.metrics.channel[1].iae);
  EXPECT_GT(sloppy.metrics.channel[1].iae, 1.1 * clean.metrics.channel[1].iae);
}

// a d error: the controller steers its believed point d = 0.2 m onto the formation, the true
// point sits 0.05 m further ahead, so the measured Lh_e settles where the geometry puts it
TEST(DisturbanceTest, DErrorShowsInTheTrueError) {
  Scenario sc = Load(kStraight, {"robot.backend=kinematic"});
  sc.parameter_errors.d = ParameterError{false, 0.05};
  const RunResult r = RunScenario(sc);
  const LogRow& last = r.rows.back();
  EXPECT_NEAR(last.control.error.e(0), 0.0, 1e-3);  // the controller's view: on target
  // the true point is 0.05 m ahead along x of the believed one, which sits at 0.3 m and -135 deg
  const double lx = 0.3 * std::cos(DegToRad(-135.0)) + 0.05, ly = 0.3 * std::sin(DegToRad(-135.0));
  EXPECT_NEAR(last.true_error.e(0), std::hypot(lx, ly) - 0.3, 2e-3);
}

// zero-magnitude entries leave the log byte-identical to none
TEST(DisturbanceTest, ZeroMagnitudeLeavesTheLogByteIdentical) {
  Scenario sc = Load(kStraight, {"duration_s=8"});
  const std::string none = FormatLogCsv(RunScenario(sc));
  int index = 0;
  for (const char* entry :
       {"{type: force, start_s: 1, duration_s: 2, force_n: [0, 0, 0]}",
        "{type: command_drop, probability: 0}", "{type: velocity_input}",
        "{type: motor_torque_scale, scale: 1}", "{type: encoder_slip, fraction: 0}"}) {
    sc.disturbances.push_back(Disturbance(entry, index++));
  }
  EXPECT_EQ(FormatLogCsv(RunScenario(sc)), none);
}

// the same seed gives the same random force; another seed another
TEST(DisturbanceTest, RandomForceIsSeeded) {
  Scenario sc = Load(kStraight, {"duration_s=6"});
  sc.disturbances.push_back(
      Disturbance("{type: force, start_s: 1, profile: random, force_n: [5, 5, 0], cutoff_hz: 2, "
                  "stream: 12345}"));
  const std::string a = FormatLogCsv(RunScenario(sc));
  EXPECT_EQ(a, FormatLogCsv(RunScenario(sc)));
  sc.seed = 2;
  EXPECT_NE(a, FormatLogCsv(RunScenario(sc)));
}

// each entry draws from its own stream: another noisy entry on the other wheel does not change
// this one's draws
TEST(DisturbanceTest, StreamsAreIndependentOfOtherEntries) {
  auto right_ticks = [](bool with_left_noise) {
    KinematicRobot inner(DriveGeometry{}, Pose2{});
    std::vector<DisturbanceSpec> specs;
    specs.push_back(Disturbance("{type: encoder_noise, wheel: right, std_ticks: 100, stream: 7}"));
    if (with_left_noise) {
      specs.insert(specs.begin(),
                   Disturbance("{type: encoder_noise, wheel: left, std_ticks: 100, stream: 8}"));
    }
    DisturbedRobot robot(inner, inner, specs, DriveGeometry{}, 0.1, 1e-3, 42);
    robot.Configure();
    robot.Activate();
    robot.Write(0.0, {1.0, 1.0});
    std::vector<std::int64_t> ticks;
    for (int k = 0; k < 20; ++k) {
      for (int j = 0; j < 100; ++j) robot.Step(1e-3);
      SensorState s;
      EXPECT_TRUE(robot.Read(0.1 * (k + 1), s).ok);
      ticks.push_back(s.encoder_ticks[0]);
    }
    return ticks;
  };
  EXPECT_EQ(right_ticks(false), right_ticks(true));
}

// the command path too: a drop entry's draws never shift a delay entry's jitter, in either order
TEST(DisturbanceTest, CommandStreamsAreIndependentOfOrder) {
  auto trajectory = [](bool drop_first) {
    Scenario sc = Load(kStraight, {"robot.backend=kinematic", "duration_s=5"});
    const DisturbanceSpec drop = Disturbance("{type: command_drop, probability: 0.3, stream: 1}");
    const DisturbanceSpec delay =
        Disturbance("{type: command_delay, periods: 1, jitter_s: 0.02, stream: 2}");
    sc.disturbances = drop_first ? std::vector<DisturbanceSpec>{drop, delay}
                                 : std::vector<DisturbanceSpec>{delay, drop};
    sc.disturbances[0].index = 0;
    sc.disturbances[1].index = 1;
    std::vector<double> x;
    for (const LogRow& row : RunScenario(sc).rows) x.push_back(row.true_pose.x_m);
    return x;
  };
  EXPECT_EQ(trajectory(true), trajectory(false));
}

}  // namespace
}  // namespace twistbench
