// The `snapshots:` scenario key and the scene builder of sim/outputs/snapshots.cpp.
#include "sim/outputs/snapshots.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "common/config_fixtures.hpp"
#include "sim/loader/scenario_loader.hpp"
#include "sim/run/recorder.hpp"

namespace twistbench::snapshots {
namespace {

namespace fs = std::filesystem;

using twistbench::testing::At;
using twistbench::testing::kSourceDir;
using twistbench::testing::Messages;
const std::string& kFile = twistbench::testing::kInlineFile;

// lines 1-6: a valid 10 s scenario; `tail` starts at line 7
LoadResult Load(std::string_view tail, const std::vector<std::string>& overrides = {}) {
  const std::string yaml = std::string(
                               "name: t\n"
                               "duration_s: 10\n"
                               "robot: {backend: kinematic, model: ../../models/pioneer3dx.yaml}\n"
                               "reference: {type: velocity_profile, knots: [[0, 0.3, 0.1]]}\n"
                               "controller:\n"
                               "  type: stsmc\n") +
                           std::string(tail);
  return LoadScenarioFromString(yaml, kFile, overrides);
}

TEST(SnapshotSpecTest, LoadsTimesAFreeCameraAndASize) {
  const LoadResult r = Load(
      "snapshots:\n"
      "  times_s: [0, 2.5, 10]\n"
      "  camera: {eye_m: [-2, -3, 4], target_m: [1, 0, 0], fov_deg: 60}\n"
      "  size_px: [320, 240]\n");
  ASSERT_TRUE(r.errors.empty()) << Messages(r).front();
  ASSERT_TRUE(r.scenario->snapshots.has_value());
  const SnapshotSpec& s = *r.scenario->snapshots;
  EXPECT_EQ(s.times_s, (std::vector<double>{0, 2.5, 10}));
  EXPECT_EQ(s.every_s, 0.0);
  EXPECT_EQ(s.camera, SnapshotCamera::kFree);
  EXPECT_EQ(s.eye_m, Eigen::Vector3d(-2, -3, 4));
  EXPECT_EQ(s.target_m, Eigen::Vector3d(1, 0, 0));
  // DegToRad(60) computed the same way: equal to the last bit
  EXPECT_EQ(s.fov_rad, 60.0 * std::numbers::pi / 180.0);
  EXPECT_EQ(s.size_px, (std::array<int, 2>{320, 240}));
}

TEST(SnapshotSpecTest, DefaultsToTopAt1280x720) {
  const LoadResult r = Load("snapshots: {every_s: 4}\n");
  ASSERT_TRUE(r.errors.empty()) << Messages(r).front();
  const SnapshotSpec& s = *r.scenario->snapshots;
  EXPECT_EQ(s.every_s, 4.0);
  EXPECT_EQ(s.camera, SnapshotCamera::kTop);
  EXPECT_EQ(s.size_px, (std::array<int, 2>{1280, 720}));
  EXPECT_EQ(SnapshotTimes(s, r.scenario->duration_s), (std::vector<double>{0, 4, 8}));
  EXPECT_FALSE(Load("").scenario->snapshots.has_value());
}

TEST(SnapshotSpecTest, OverridesCreateTheKeyAndIndexTheSize) {
  const LoadResult r =
      Load("", {"snapshots.every_s=5", "snapshots.size_px[1]=200", "snapshots.camera=chase"});
  ASSERT_TRUE(r.errors.empty()) << Messages(r).front();
  const SnapshotSpec& s = *r.scenario->snapshots;
  EXPECT_EQ(s.every_s, 5.0);
  EXPECT_EQ(s.camera, SnapshotCamera::kChase);
  EXPECT_EQ(s.size_px, (std::array<int, 2>{1280, 200}));
}

TEST(SnapshotSpecTest, TimesAndEveryExcludeEachOther) {
  EXPECT_EQ(Messages(Load("snapshots: {times_s: [1], every_s: 2}\n")),
            std::vector<std::string>{At(7, 36,
                                        "snapshots.every_s: give times_s or every_s, not "
                                        "both (got every_s: 2 with times_s)")});
  EXPECT_EQ(
      Messages(Load("snapshots: {camera: top}\n")),
      std::vector<std::string>{At(7, 12, "snapshots: expected times_s or every_s (got neither)")});
}

TEST(SnapshotSpecTest, TimesMustLieInTheRun) {
  EXPECT_EQ(Messages(Load("snapshots: {times_s: [-1, 5, 10.5]}\n")),
            (std::vector<std::string>{
                At(7, 23, "snapshots.times_s[0]: must be in [0, duration_s = 10] (got -1)"),
                At(7, 30, "snapshots.times_s[2]: must be in [0, duration_s = 10] (got 10.5)")}));
  EXPECT_EQ(Messages(Load("snapshots: {times_s: []}\n")),
            std::vector<std::string>{
                At(7, 22, "snapshots.times_s: expected at least one time (got an empty list)")});
  EXPECT_EQ(
      Messages(Load("snapshots: {times_s: 5}\n")),
      std::vector<std::string>{At(7, 22, "snapshots.times_s: expected a list of times (got 5)")});
  EXPECT_EQ(
      Messages(Load("snapshots: {times_s: [soon]}\n")),
      std::vector<std::string>{At(7, 23, "snapshots.times_s[0]: expected a number (got soon)")});
}

TEST(SnapshotSpecTest, EveryMustBePositive) {
  EXPECT_EQ(Messages(Load("snapshots: {every_s: 0}\n")),
            std::vector<std::string>{At(7, 22, "snapshots.every_s: must be > 0 (got 0)")});
}

TEST(SnapshotSpecTest, SizeMustBeTwoWholeNumbersIn16To8192) {
  EXPECT_EQ(
      Messages(Load("snapshots: {every_s: 1, size_px: [8, 9000]}\n")),
      (std::vector<std::string>{
          At(7, 35, "snapshots.size_px[0]: must be a whole number in [16, 8192] (got 8)"),
          At(7, 38, "snapshots.size_px[1]: must be a whole number in [16, 8192] (got 9000)")}));
  EXPECT_EQ(Messages(Load("snapshots: {every_s: 1, size_px: [320.5, 240]}\n")),
            std::vector<std::string>{At(
                7, 35, "snapshots.size_px[0]: must be a whole number in [16, 8192] (got 320.5)")});
  EXPECT_EQ(Messages(Load("snapshots: {every_s: 1, size_px: [320, 240, 3]}\n")),
            std::vector<std::string>{At(7, 34,
                                        "snapshots.size_px: expected a list of 2 numbers "
                                        "[width, height] (got 3 items)")});
}

TEST(SnapshotSpecTest, CameraIsAPresetOrAFreeCamera) {
  EXPECT_EQ(Messages(Load("snapshots: {every_s: 1, camera: side}\n")),
            std::vector<std::string>{
                At(7, 33, "snapshots.camera: must be one of top, chase (got side)")});
  EXPECT_EQ(Messages(Load("snapshots: {every_s: 1, camera: [1, 2]}\n")),
            std::vector<std::string>{At(7, 33,
                                        "snapshots.camera: expected top, chase or a map "
                                        "{eye_m, target_m, fov_deg} (got a list)")});
  EXPECT_EQ(
      Messages(Load("snapshots:\n"
                    "  every_s: 1\n"
                    "  camera: {eye_m: [0, 0, 1], target_m: [0, 0, 1], fov_deg: 180, fov: 3}\n")),
      (std::vector<std::string>{
          At(9, 40, "snapshots.camera.target_m: must differ from eye_m (got [0, 0, 1] for both)"),
          At(9, 60, "snapshots.camera.fov_deg: must be in (0, 180) (got 180)"),
          At(9, 65, "snapshots.camera.fov: unknown key")}));
  EXPECT_EQ(Messages(Load("snapshots: {every_s: 1, camera: {eye_m: [0, 0, 1]}}\n")),
            std::vector<std::string>{At(7, 33, "snapshots.camera.target_m: missing required key")});
}

TEST(SnapshotSpecTest, UnknownKeySuggestsTheNearest) {
  EXPECT_EQ(Messages(Load("snapshots: {every_s: 1, sizepx: [320, 240]}\n")),
            std::vector<std::string>{
                At(7, 25, "snapshots.sizepx: unknown key (did you mean \"size_px\"?)")});
}

TEST(SnapshotsTest, FileNamesCarryTheTimeAndTheCamera) {
  EXPECT_EQ(SnapshotFileName(30.0, SnapshotCamera::kTop), "t030.0s_top.png");
  EXPECT_EQ(SnapshotFileName(5.0, SnapshotCamera::kChase), "t005.0s_chase.png");
  EXPECT_EQ(SnapshotFileName(0.25, SnapshotCamera::kFree), "t000.2s_free.png");
  EXPECT_EQ(SnapshotFileName(1234.5, SnapshotCamera::kTop), "t1234.5s_top.png");
}

TEST(SnapshotsTest, NearestRowStaysWithinHalfAPeriodOfTheLog) {
  std::vector<TrackRow> rows(11);
  for (int k = 0; k <= 10; ++k) rows[static_cast<std::size_t>(k)].t_s = 0.1 * k;
  EXPECT_EQ(NearestRow(rows, 0.0, 0.1), 0u);
  EXPECT_EQ(NearestRow(rows, 0.31, 0.1), 3u);
  EXPECT_EQ(NearestRow(rows, 0.36, 0.1), 4u);
  EXPECT_EQ(NearestRow(rows, 1.04, 0.1), 10u);
  EXPECT_FALSE(NearestRow(rows, 1.2, 0.1).has_value());
  EXPECT_FALSE(NearestRow(rows, -0.1, 0.1).has_value());
  EXPECT_FALSE(NearestRow({}, 0.0, 0.1).has_value());
}

// a bullet-free scenario with terrain and a push, for the scene's content (the kinematic
// backend refuses physics disturbances, so they are added to the loaded struct)
Scenario TerrainScenario() {
  Scenario sc = *Load("snapshots: {times_s: [5], size_px: [320, 240]}\n").scenario;
  using testing::Disturbance;
  sc.disturbances = {
      Disturbance("{type: friction_patch, polygon_m: [[1, -1], [2, -1], [2, 1], [1, 1]], "
                  "friction: 0.2}",
                  0),
      Disturbance("{type: bump, at_m: [3, 0], length_m: 0.2, width_m: 1, height_m: 0.02}", 1),
      Disturbance("{type: ramp, at_m: [3, 0], top_m: 0.2, width_m: 1, height_m: 0.02, run_m: 0.5}",
                  2),
      Disturbance("{type: force, force_n: [0, 50, 0]}", 3)};
  return sc;
}

TEST(SnapshotsTest, SceneShowsPathsRobotsTerrainAndActivePushes) {
  const Scenario sc = TerrainScenario();
  std::vector<TrackRow> rows;
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.1 * k;
    rows.push_back({t, Pose2{0.3 * t, 0.01, 0.0}, Pose2{0.3 * t, 0.02, 0.0},
                    Pose2{0.3 * t + 0.2, 0.0, 0.0},
                    k == 50 ? std::vector<int>{3} : std::vector<int>{}});
  }
  const std::vector<Eigen::Vector2d> desired = DesiredPath(sc);
  EXPECT_EQ(desired.size(), 101u);  // 10 s at 0.1 s, both ends
  const fs::path mesh = MeshPath(sc);
  EXPECT_EQ(mesh, fs::path(kSourceDir) / "models" / "pioneer3dx.obj");

  const render::Scene scene = BuildScene(sc, desired, rows, 50, *sc.snapshots, mesh);
  EXPECT_EQ(scene.width_px, 320);
  EXPECT_EQ(scene.height_px, 240);
  // the dashed desired path (3 m in 0.1 m dashes and gaps) and odometry trail (1.5 m in
  // 0.06 m ones), then the solid true trail up to row 50
  ASSERT_EQ(scene.polylines.size(), 15u + 13u + 1u);
  EXPECT_EQ(scene.polylines.back().points_m.size(), 51u);
  EXPECT_EQ(scene.polylines.back().points_m.back(), Eigen::Vector2d(1.5, 0.01));
  EXPECT_EQ(scene.polylines.front().points_m.front(), desired.front());
  ASSERT_EQ(scene.robots.size(), 2u);
  EXPECT_FALSE(scene.robots[0].ghost);
  EXPECT_EQ(scene.robots[0].pose.x_m, rows[50].true_pose.x_m);
  EXPECT_TRUE(scene.robots[1].ghost);
  EXPECT_EQ(scene.robots[1].pose.x_m, rows[50].reference_pose.x_m);
  // the patch and the ramp's two slopes; the bump and the ramp's top
  EXPECT_EQ(scene.regions.size(), 3u);
  EXPECT_EQ(scene.obstacles.size(), 2u);
  // the push along +y ends short of the robot, from the -y side
  ASSERT_EQ(scene.arrows.size(), 1u);
  EXPECT_NEAR(scene.arrows[0].direction.y(), 1.0, 1e-12);
  EXPECT_LT(scene.arrows[0].origin_m.y(), rows[50].true_pose.y_m);
  EXPECT_TRUE(BuildScene(sc, desired, rows, 49, *sc.snapshots, mesh).arrows.empty());
  // a top view frames the whole run, whichever row it shows
  const render::Scene early = BuildScene(sc, desired, rows, 1, *sc.snapshots, mesh);
  EXPECT_EQ(early.camera.eye_m, scene.camera.eye_m);
  EXPECT_EQ(early.camera.ortho_height_m, scene.camera.ortho_height_m);
}

TEST(SnapshotsTest, LogCsvGivesBackTheRecordedRowsExactly) {
  const Scenario sc = *Load("").scenario;
  const RunResult run = RunScenario(sc);
  const fs::path dir = fs::temp_directory_path() / "twistbench_snapshots_track";
  fs::create_directories(dir);
  std::ofstream(dir / "log.csv", std::ios::binary) << FormatLogCsv(run);
  const TrackReadResult read = ReadTrack(dir / "log.csv");
  ASSERT_TRUE(read.ok()) << read.error;
  const std::vector<TrackRow> recorded = TrackFromRun(run);
  ASSERT_EQ(read.rows.size(), recorded.size());
  for (std::size_t k = 0; k < recorded.size(); ++k) {
    // shortest round-trip text: the same doubles, bit for bit
    EXPECT_EQ(read.rows[k].t_s, recorded[k].t_s);
    EXPECT_EQ(read.rows[k].true_pose.theta_rad, recorded[k].true_pose.theta_rad);
    EXPECT_EQ(read.rows[k].odometry_pose.y_m, recorded[k].odometry_pose.y_m);
    EXPECT_EQ(read.rows[k].reference_pose.x_m, recorded[k].reference_pose.x_m);
    EXPECT_EQ(read.rows[k].active, recorded[k].active);
  }
  std::ofstream(dir / "bad.csv") << "t_s,x_m\n0,1\n";
  EXPECT_EQ(ReadTrack(dir / "bad.csv").error,
            (dir / "bad.csv").string() +
                ":1: missing columns y_m, theta_rad, x_odom_m, y_odom_m, theta_odom_rad, xd_m, "
                "yd_m, thetad_rad, active_disturbances");
  EXPECT_EQ(ReadTrack(dir / "none.csv").error, (dir / "none.csv").string() + ": no such file");
  fs::remove_all(dir);
}

// a log.csv edited by hand or cut short: the first bad value is named by line, column and key
TEST(SnapshotsTest, LogCsvWithABadValueOrTimesGoingBackIsRefusedAtItsPlace) {
  const fs::path dir = fs::temp_directory_path() / "twistbench_snapshots_bad_track";
  fs::create_directories(dir);
  const std::string header =
      "t_s,x_m,y_m,theta_rad,x_odom_m,y_odom_m,theta_odom_rad,xd_m,yd_m,thetad_rad,"
      "active_disturbances\n";
  const auto read = [&](const std::string& rows) {
    std::ofstream(dir / "log.csv", std::ios::binary) << header << rows;
    return ReadTrack(dir / "log.csv").error;
  };
  const std::string log = (dir / "log.csv").string();
  EXPECT_EQ(read("0,0,0,0,0,0,0,0,0,0,\n0.1,0,0,0,0,0,0,0,0,0,0+2\n"), "");
  // nan parses as a double; it is still no place to draw the robot at
  EXPECT_EQ(read("0,0,0,0,0,0,0,0,0,0,\n0.1,0,nan,0,0,0,0,0,0,0,\n"),
            log + ":3:7: y_m: expected a finite number (got nan)");
  EXPECT_EQ(read("0,0,0,0,0,0,0,0,0,0,\n0.1,0,0,0,0,0,0,0,0,1e999,\n"),
            log + ":3:21: thetad_rad: expected a finite number (got 1e999)");
  EXPECT_EQ(read("0,0,0,0,0,0,0,0,0,,\n"),
            log + ":2:19: thetad_rad: expected a finite number (got nothing)");
  // times that go back (rows sorted the wrong way) are named, not reported as "0 .. 75 s"
  EXPECT_EQ(read("0.2,0,0,0,0,0,0,0,0,0,\n0.1,0,0,0,0,0,0,0,0,0,\n"),
            log + ":3:1: t_s: times must increase from row to row (got 0.1 after 0.2)");
  EXPECT_EQ(read("0,0,0,0,0,0,0,0,0,0,1+x\n"),
            log + ":2:21: active_disturbances: expected indices joined by + (got 1+x)");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace twistbench::snapshots
