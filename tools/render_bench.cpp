// `twistbench bench`: Google Benchmark cases for the off-screen renderer (render/).
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "render/renderer.hpp"
#include "sim/loader/scenario_loader.hpp"
#include "sim/outputs/snapshots.hpp"
#include "sim/run/recorder.hpp"
#include "sim/run/runner.hpp"

namespace tbr = twistbench::render;

namespace {

// a snapshot like a run's: a 10 m x 6 m closed path of 751 points (75 s at Ts = 0.1 s) as the
// desired path, the true trail and the odometry trail, the robot and its ghost, a friction
// patch, an obstacle and a push arrow
tbr::Scene SnapshotScene(bool chase) {
  tbr::Scene s;
  s.width_px = 1280;
  s.height_px = 720;
  tbr::Polyline desired{{}, {0.1f, 0.1f, 0.1f, 1.0f}, 2.0f, true};
  tbr::Polyline truth{{}, {0.1f, 0.35f, 0.9f, 1.0f}, 2.5f, false};
  tbr::Polyline odom{{}, {0.95f, 0.55f, 0.1f, 1.0f}, 1.5f, true};
  for (int k = 0; k <= 750; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 750.0;
    const Eigen::Vector2d p(5.0 + 5.0 * std::cos(a) + 0.3 * std::cos(5 * a),
                            3.0 + 3.0 * std::sin(a));
    desired.points_m.push_back(p);
    truth.points_m.push_back(p + Eigen::Vector2d(0.03 * std::sin(3 * a), 0.02));
    odom.points_m.push_back(p + Eigen::Vector2d(0.05 * std::sin(3 * a), 0.04 * a));
  }
  s.polylines = {desired, truth, odom};
  s.regions.push_back({{{2, 2}, {4, 2}, {4, 3.5}, {2, 3.5}}, {0.85f, 0.7f, 0.3f, 0.5f}});
  s.obstacles.push_back({{7.0, 3.0}, {0.5, 0.5, 0.4}, 0.3, {0.5f, 0.5f, 0.55f, 1.0f}});
  const std::string mesh = std::string(TWISTBENCH_SOURCE_DIR) + "/models/pioneer3dx.obj";
  const tbr::PlanarPose pose{9.7, 3.5, 1.4};
  s.robots.push_back({pose, mesh});
  tbr::RobotInstance ghost{tbr::PlanarPose{9.8, 3.9, 1.5}, mesh};
  ghost.ghost = true;
  s.robots.push_back(ghost);
  s.arrows.push_back({{9.2, 3.5, 0.2}, {1.0, 0.0, 0.0}, 0.4, 0.015, {1.0f, 0.5f, 0.0f, 1.0f}});
  s.camera = chase ? tbr::ChaseCamera(pose) : tbr::TopDownCameraForScene(s, 0.5);
  return s;
}

// one 1280x720 snapshot with the Pioneer meshes, 4x multisampled; range(0): 0 top-down,
// 1 chase camera; range(1): 1 also encodes and writes the PNG (atomically, to /tmp)
void BM_RenderSnapshot(benchmark::State& state) {
  const bool chase = state.range(0) != 0;
  const bool png = state.range(1) != 0;
  const tbr::Scene scene = SnapshotScene(chase);
  tbr::Renderer renderer;
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("twistbench_render_bench_" + std::to_string(getpid()) + ".png");
  // the first frame makes the context and compiles the shaders: not timed
  tbr::RenderResult first = renderer.Render(scene);
  if (!first.ok()) {
    state.SkipWithError(first.error.c_str());
    return;
  }
  for (auto _ : state) {
    tbr::RenderResult r = png ? renderer.RenderToPng(scene, file) : renderer.Render(scene);
    if (!r.ok()) {
      state.SkipWithError(r.error.c_str());
      break;
    }
    benchmark::DoNotOptimize(r.image.rgba.data());
  }
  std::filesystem::remove(file);
  state.SetLabel(first.antialiasing + ", " + renderer.gl_description());
}
BENCHMARK(BM_RenderSnapshot)
    ->ArgNames({"chase", "png"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// loading the Pioneer mesh with assimp (what the cache saves on every later snapshot)
void BM_LoadPioneerMesh(benchmark::State& state) {
  const std::string mesh = std::string(TWISTBENCH_SOURCE_DIR) + "/models/pioneer3dx.obj";
  for (auto _ : state) {
    tbr::MeshLoadResult r = tbr::LoadMesh(mesh);
    if (!r.ok()) {
      state.SkipWithError(r.error.c_str());
      break;
    }
    benchmark::DoNotOptimize(r.mesh.get());
  }
}
BENCHMARK(BM_LoadPioneerMesh)->Unit(benchmark::kMillisecond);

// a whole `twistbench run` of scenarios/paper_path.yaml (kinematic backend, 75 s) with its
// outputs written, without plots; range(0) = every_s: 0 takes no snapshots, 1 takes one every
// second (76 top views at 640x360, the renderer made in the run as the CLI does)
void BM_PaperPathSnapshots(benchmark::State& state) {
  const int every_s = static_cast<int>(state.range(0));
  std::vector<std::string> sets;
  if (every_s > 0) {
    sets = {"snapshots.every_s=" + std::to_string(every_s), "snapshots.size_px[0]=640",
            "snapshots.size_px[1]=360"};
  }
  const twistbench::LoadResult loaded = twistbench::LoadScenario(
      std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/paper_path.yaml", sets);
  if (!loaded.errors.empty()) {
    state.SkipWithError(loaded.errors.front().Format().c_str());
    return;
  }
  const twistbench::Scenario& sc = *loaded.scenario;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("twistbench_snapshot_bench_" + std::to_string(getpid()));
  std::size_t images = 0;
  for (auto _ : state) {
    const twistbench::RunResult result = twistbench::RunScenario(sc);
    if (std::string e = twistbench::WriteRunOutputs(dir, sc, loaded.effective_yaml, result);
        !e.empty()) {
      state.SkipWithError(e.c_str());
      break;
    }
    if (sc.snapshots) {
      tbr::Renderer renderer;
      const twistbench::snapshots::SnapshotsResult shots = twistbench::snapshots::WriteSnapshots(
          sc, twistbench::snapshots::TrackFromRun(result), dir, renderer);
      if (!shots.error.empty()) {
        state.SkipWithError(shots.error.c_str());
        break;
      }
      images = shots.files.size();
    }
  }
  std::filesystem::remove_all(dir);
  state.counters["snapshots"] = static_cast<double>(images);
}
BENCHMARK(BM_PaperPathSnapshots)
    ->ArgName("every_s")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
