// `robot.backend: arcos` and `robot.arcos:` in the strict loader: whole messages, file:line:col.
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "common/config_fixtures.hpp"
#include "sim/loader/scenario_loader.hpp"

namespace twistbench {
namespace {

using testing::At;
using testing::Messages;

LoadResult Load(std::string_view robot_lines, std::string_view tail = "") {
  // lines 1-3, the robot's own lines from line 4
  std::string yaml = "name: t\nduration_s: 10\nrobot:\n";
  yaml += robot_lines;
  yaml +=
      "reference:\n  type: waypoints\n  waypoints_m: [[0, 0], [1, 0]]\n"
      "controller:\n  type: stsmc\n";
  yaml += tail;
  return LoadScenarioFromString(yaml, testing::kInlineFile);
}

TEST(ArcosScenarioTest, LoadsTheArcosBackend) {
  const LoadResult r = Load(
      "  backend: arcos\n"
      "  model: ../../models/pioneer3dx.yaml\n"
      "  arcos: {host: robot.local, port: 10001, timeout_s: 0.5, command: vel2, speed: 4}\n");
  ASSERT_TRUE(r.errors.empty()) << r.errors.front().Format();
  const RobotSpec& robot = r.scenario->robot;
  EXPECT_EQ(robot.backend, BackendType::kArcos);
  EXPECT_EQ(robot.arcos.host, "robot.local");
  EXPECT_EQ(robot.arcos.port, 10001);
  EXPECT_EQ(robot.arcos.timeout_s, 0.5);
  EXPECT_EQ(robot.arcos.command, ArcosCommand::kVel2);
  EXPECT_EQ(robot.arcos.speed, 4.0);
}

// in lockstep the client reads one SIP each period: the period is a whole number of SIPs
TEST(ArcosScenarioTest, LockstepTakesWholeSipPeriods) {
  const std::string robot =
      "  backend: arcos\n"
      "  model: ../../models/pioneer3dx.yaml\n"
      "  arcos: {port: 10001, clock: lockstep}\n";
  const LoadResult r = Load(robot, "  period_s: 0.2\n");
  ASSERT_TRUE(r.errors.empty()) << r.errors.front().Format();
  EXPECT_EQ(r.scenario->robot.arcos.clock, ArcosClock::kLockstep);
  EXPECT_EQ(Messages(Load(robot, "  period_s: 0.15\n")),
            std::vector<std::string>{At(6, 31,
                                        "robot.arcos.clock: lockstep needs controller.period_s "
                                        "to be a whole number of the robot's 0.1 s SIP periods "
                                        "(got 0.15 s)")});
  EXPECT_EQ(Messages(Load("  backend: arcos\n  model: ../../models/pioneer3dx.yaml\n"
                          "  arcos: {clock: lock}\n")),
            std::vector<std::string>{
                At(6, 18, "robot.arcos.clock: must be one of wall, lockstep (got lock)")});
}

// a serial port instead of TCP: device and baud, exclusive with host and port
TEST(ArcosScenarioTest, LoadsASerialDevice) {
  const LoadResult r = Load(
      "  backend: arcos\n"
      "  model: ../../models/pioneer3dx.yaml\n"
      "  arcos: {device: /dev/ttyUSB0, baud: 115200}\n");
  ASSERT_TRUE(r.errors.empty()) << r.errors.front().Format();
  EXPECT_EQ(r.scenario->robot.arcos.device, "/dev/ttyUSB0");
  EXPECT_EQ(r.scenario->robot.arcos.baud, 115200);
  EXPECT_EQ(Messages(Load("  backend: arcos\n  model: ../../models/pioneer3dx.yaml\n"
                          "  arcos: {device: /dev/ttyS0, baud: 1234, host: x}\n")),
            (std::vector<std::string>{
                At(6, 37,
                   "robot.arcos.baud: must be one of 9600, 19200, 38400, 57600, 115200 "
                   "(got 1234)"),
                At(6, 49, "robot.arcos.host: not used with a serial device (got x)")}));
  EXPECT_EQ(Messages(Load("  backend: arcos\n  model: ../../models/pioneer3dx.yaml\n"
                          "  arcos: {baud: 9600}\n")),
            std::vector<std::string>{
                At(6, 17, "robot.arcos.baud: only with a serial device (got 9600)")});
}

TEST(ArcosScenarioTest, ReportsBadArcosSettings) {
  const LoadResult r = Load(
      "  backend: arcos\n"
      "  model: ../../models/pioneer3dx.yaml\n"
      "  arcos: {port: 70000, timeout_s: 0, command: vel3, hots: x}\n");
  EXPECT_EQ(Messages(r),
            (std::vector<std::string>{
                At(6, 17, "robot.arcos.port: must be a whole number in [1, 65535] (got 70000)"),
                At(6, 35, "robot.arcos.timeout_s: must be > 0 (got 0)"),
                At(6, 47, "robot.arcos.command: must be one of vel_rvel, vel2 (got vel3)"),
                At(6, 53, "robot.arcos.hots: unknown key (did you mean \"host\"?)")}));
}

TEST(ArcosScenarioTest, ArcosNeedsItsMapAndOnlyWithItsBackend) {
  EXPECT_EQ(Messages(Load("  backend: arcos\n  model: ../../models/pioneer3dx.yaml\n")),
            std::vector<std::string>{
                At(4, 3, "robot.arcos: missing required key (robot.backend is arcos)")});
  EXPECT_EQ(
      Messages(Load("  backend: kinematic\n  model: ../../models/pioneer3dx.yaml\n"
                    "  arcos: {port: 1}\n")),
      std::vector<std::string>{At(6, 10,
                                  "robot.arcos: only with robot.backend: arcos (got a map with "
                                  "robot.backend: kinematic)")});
}

// what only a simulated robot has is refused by the one rule of declared backends, each with
// its reason, and not read (a bad value gets no second error); what a real robot does not
// report either (encoder ticks for odometry feedback)
TEST(ArcosScenarioTest, RefusesWhatOnlyASimulatedRobotHas) {
  const char* robot =
      "  backend: arcos\n  model: ../../models/pioneer3dx.yaml\n  arcos: {port: 8101}\n";
  // the simulated backends, "bullet, kinematic or mujoco": the table's (a new one joins them)
  const std::string only =
      "only with robot.backend: " + BackendsTaking(schema::Backends::Simulated()) + " ";
  const LoadResult r = Load(robot,
                            "physics_rate_hz: 0\n"
                            "disturbances:\n  - {type: command_delay, periods: 1}\n"
                            "parameter_errors: {d: {relative: 0.1}}\n");
  EXPECT_EQ(Messages(r),
            (std::vector<std::string>{
                At(12, 18,
                   "physics_rate_hz: " + only +
                       "(got 0 with robot.backend: arcos): a real robot keeps its own time"),
                At(14, 3,
                   "disturbances: " + only +
                       "(got a list with robot.backend: arcos): nothing is injected into a real "
                       "robot"),
                At(15, 19,
                   "parameter_errors: " + only +
                       "(got a map with robot.backend: arcos): nothing is injected into a real "
                       "robot")}));
  // a refused key written twice: the duplicate is reported, and neither copy is read
  EXPECT_EQ(Messages(Load(robot, "physics_rate_hz: 0\nphysics_rate_hz: 0\n")),
            (std::vector<std::string>{
                At(12, 18,
                   "physics_rate_hz: " + only +
                       "(got 0 with robot.backend: arcos): a real robot keeps its own time"),
                At(13, 1, "physics_rate_hz: duplicate key (first at line 12)")}));
  const LoadResult odometry =
      LoadScenarioFromString(std::string("name: t\nduration_s: 10\nrobot:\n") + robot +
                                 "reference: {type: waypoints, waypoints_m: [[0, 0], [1, 0]]}\n"
                                 "controller: {type: stsmc, feedback: odometry, odometry: "
                                 "{gyro_weight: 2}}\n",
                             testing::kInlineFile);
  EXPECT_EQ(Messages(odometry),
            (std::vector<std::string>{
                At(8, 37,
                   "controller.feedback: robot.backend: arcos reports the robot's own "
                   "pose, not encoder ticks: only ground_truth (the reported pose) or "
                   "none is possible (got odometry)"),
                At(8, 57,
                   "controller.odometry: " + only +
                       "(got a map with robot.backend: arcos): a real robot's pose is "
                       "its own odometry")}));
}

}  // namespace
}  // namespace twistbench
