// `twistbench bench`: Google Benchmark cases for the controller and the closed loop.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "controller/tracking_controller.hpp"
#include "sim/bullet/bullet_headers.hpp"
#include "sim/bullet/bullet_robot.hpp"
#include "sim/kinematic/kinematic_robot.hpp"
#include "sim/laws/plugin_law.hpp"
#include "sim/laws/python_law.hpp"
#include "sim/loader/scenario_loader.hpp"
#include "sim/mujoco/mujoco_robot.hpp"
#include "sim/run/recorder.hpp"
#include "sim/run/runner.hpp"
#include "sim/study/batch.hpp"
#include "sim/study/paired_stats.hpp"
#include "sim/study/study.hpp"

namespace tb = twistbench;

namespace {

// the bundled paper scenario, or $TWISTBENCH_BENCH_SCENARIO
std::string PaperScenarioPath() {
  if (const char* p = std::getenv("TWISTBENCH_BENCH_SCENARIO")) return p;
  return std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/paper_path.yaml";
}

// the bundled paper scenario on a backend ("" keeps the file's, the kinematic robot), at a
// physics rate (0 keeps the file's: the backend's default, tb::DefaultPhysicsRateHz); loaded once
// per combination
const tb::Scenario& PaperScenario(const std::string& backend = "", int rate_hz = 0) {
  static std::map<std::pair<std::string, int>, tb::Scenario> loaded;  // cases run one at a time
  const auto key = std::make_pair(backend, rate_hz);
  if (const auto found = loaded.find(key); found != loaded.end()) return found->second;
  std::vector<std::string> overrides;
  if (!backend.empty()) overrides.push_back("robot.backend=" + backend);
  if (rate_hz > 0) overrides.push_back("physics_rate_hz=" + std::to_string(rate_hz));
  tb::LoadResult r = tb::LoadScenario(PaperScenarioPath(), overrides);
  if (!r.scenario) {
    for (const auto& e : r.errors) std::fprintf(stderr, "%s\n", e.Format().c_str());
    std::exit(2);
  }
  return loaded.emplace(key, *r.scenario).first->second;
}

// the whole closed-loop run of `sc` without file output, with its real-time counters
void RunWholeScenario(benchmark::State& state, const tb::Scenario& sc) {
  const auto reference = tb::MakeReference(sc.reference);
  double simulated_s = 0.0;
  for (auto _ : state) {
    tb::Backend backend = tb::MakeBackend(sc);
    tb::RunResult r = tb::RunClosedLoop(sc, *reference, *backend.robot, *backend.plant);
    benchmark::DoNotOptimize(r.metrics);
    simulated_s += sc.duration_s;
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  // wall time per physics step of the whole loop, to set beside the bare plant's step
  state.counters["ns_per_physics_step"] =
      benchmark::Counter(simulated_s * sc.physics_rate_hz * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// one controller update on a state that changes every call, one case per law:
// BM_ControllerUpdate/stsmc, ...
// BM_ControllerUpdate/python is the paper's STSMC written in Python (scenarios/laws/stsmc.py),
// in its own process as a run has it: the exchange over the socket and the Python call;
// BM_ControllerUpdate/plugin the bundled PI plugin (scenarios/laws/pi_s_plugin.cpp), in process
void BM_ControllerUpdate(benchmark::State& state, const char* law) {
  tb::ControllerConfig config;
  config.type = law;
  std::unique_ptr<tb::ControlLaw> made;
  if (config.type == tb::kPythonLawType) {
    tb::PythonLawSpec spec;
    spec.module = std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/laws/stsmc.py";
    spec.class_name = "Stsmc";
    if (const char* python = std::getenv("TWISTBENCH_BENCH_PYTHON")) spec.interpreter = python;
    made = tb::MakePythonLaw(spec);
  } else if (config.type == tb::kPluginLawType) {
    tb::PluginLawSpec spec;
    spec.library = tb::FindLawPlugin("pi_s_plugin").value_or("pi_s_plugin.so");
    made = tb::MakePluginLaw(spec);
  }
  tb::TrackingController controller(config, tb::FormationConfig{}, tb::DriveGeometry{},
                                    std::move(made));
  tb::ReferenceSample ref;
  ref.v_mps = 0.4;
  ref.w_radps = 0.1;
  tb::Pose2 robot{-0.5, 0.2, 0.1};
  double t = 0.0;
  for (auto _ : state) {
    ref.t_s = t;
    ref.pose = {0.4 * t, 0.0, 0.0};
    robot.x_m = 0.4 * t - 0.5;
    benchmark::DoNotOptimize(controller.Update(robot, ref));
    t += 0.1;
  }
}
const bool kControllerUpdates = [] {
  for (const tb::ControlLawInfo& law : tb::ControlLaws()) {
    benchmark::RegisterBenchmark(("BM_ControllerUpdate/" + std::string(law.name)).c_str(),
                                 BM_ControllerUpdate, law.name);
  }
  benchmark::RegisterBenchmark("BM_ControllerUpdate/python", BM_ControllerUpdate,
                               tb::kPythonLawType.data());
  benchmark::RegisterBenchmark("BM_ControllerUpdate/plugin", BM_ControllerUpdate,
                               tb::kPluginLawType.data());
  return true;
}();

// one physics step of the kinematic plant alone
void BM_KinematicPlantStep(benchmark::State& state) {
  tb::KinematicRobot robot(tb::DriveGeometry{}, tb::Pose2{});
  robot.Configure();
  robot.Activate();
  robot.Write(0.0, tb::WheelSpeeds{4.0, 3.5});
  for (auto _ : state) {
    robot.Step(1e-3);
    benchmark::DoNotOptimize(robot.GroundTruthPose());
  }
}
BENCHMARK(BM_KinematicPlantStep);

// the whole paper_path run (closed loop, kinematic backend, default physics rate), without file
// output
void BM_PaperPathKinematicRun(benchmark::State& state) { RunWholeScenario(state, PaperScenario()); }
BENCHMARK(BM_PaperPathKinematicRun)->Unit(benchmark::kMillisecond);

// the same run with a law written in Python (scenarios/paper_path_python.yaml): its process
// started, the module imported, and 1151 periods exchanged
void BM_PaperPathKinematicRunPython(benchmark::State& state) {
  static const tb::Scenario sc = [] {
    tb::LoadResult r =
        tb::LoadScenario(std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/paper_path_python.yaml");
    if (!r.scenario) {
      std::fprintf(stderr, "%s\n", r.errors.front().Format().c_str());
      std::exit(2);
    }
    return *r.scenario;
  }();
  RunWholeScenario(state, sc);
}
BENCHMARK(BM_PaperPathKinematicRunPython)->Unit(benchmark::kMillisecond);

// planning the paper path's reference (waypoints, the firmware-respecting limits with
// alpha_max): what each run pays before its first period, set against BM_PaperPathKinematicRun
void BM_PlanPaperPath(benchmark::State& state) {
  const tb::Scenario& sc = PaperScenario();
  for (auto _ : state) {
    const auto reference = tb::MakeReference(sc.reference);
    benchmark::DoNotOptimize(reference.get());
  }
}
BENCHMARK(BM_PlanPaperPath)->Unit(benchmark::kMillisecond);

// log.csv's text of the paper_path run on the kinematic backend (1151 rows), set against
// BM_PaperPathKinematicRun: what writing the log adds to the run
void BM_FormatPaperPathLogCsv(benchmark::State& state) {
  const tb::Scenario& sc = PaperScenario();
  const auto reference = tb::MakeReference(sc.reference);
  tb::Backend backend = tb::MakeBackend(sc);
  const tb::RunResult r = tb::RunClosedLoop(sc, *reference, *backend.robot, *backend.plant);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = tb::FormatLogCsv(r);
    bytes += text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["bytes_per_s"] =
      benchmark::Counter(static_cast<double>(bytes), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FormatPaperPathLogCsv)->Unit(benchmark::kMillisecond);

// the same on the dynamic robot (the identified velocity model, RK4 per physics step): set
// against BM_PaperPathKinematicRun, the unicycle's cost
void BM_PaperPathDynamicRun(benchmark::State& state) {
  RunWholeScenario(state, PaperScenario("dynamic"));
}
BENCHMARK(BM_PaperPathDynamicRun)->Unit(benchmark::kMillisecond);

// a raw 1 ms step of an engine's robot world: no drive train, no sensors, no controller (the
// robot is first driven up to 0.5 m/s, then coasts; the solver's work is the same rows either
// way)
template <typename Robot>
void RawStep(benchmark::State& state, const std::string& backend) {
  const tb::Scenario& sc = PaperScenario(backend, 1000);
  tb::Backend made = tb::MakeBackend(sc);
  auto& robot = static_cast<Robot&>(*made.inner);
  robot.Configure();
  robot.Activate();
  robot.Write(0.0, tb::WheelSpeedsFromTwist({0.5, 0.0}, sc.robot.model.geometry));
  for (int k = 0; k < 1000; ++k) robot.Step(1e-3);
  for (auto _ : state) {
    if constexpr (std::is_same_v<Robot, tb::BulletRobot>) {
      robot.StepBulletOnly(1e-3);
    } else {
      robot.StepMujocoOnly();
    }
  }
}

void BM_BulletRawStep(benchmark::State& state) { RawStep<tb::BulletRobot>(state, "bullet"); }
BENCHMARK(BM_BulletRawStep);

void BM_MujocoRawStep(benchmark::State& state) { RawStep<tb::MujocoRobot>(state, "mujoco"); }
BENCHMARK(BM_MujocoRawStep);

// The yardstick the engines' rows are set against: a plain Bullet world with Bullet's defaults (a
// static plane and one 1 kg box of 0.2 m resting on it, 10 solver iterations), stepped at 1 kHz
// in the same process. A backend's real-time factor over this one's is a ratio that this
// machine's noise, which moves every absolute figure, leaves alone.
void BM_YardstickBulletWorld(benchmark::State& state) {
  btDefaultCollisionConfiguration collision;
  btCollisionDispatcher dispatcher(&collision);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &collision);
  world.setGravity(btVector3(0, 0, -9.81));
  btStaticPlaneShape plane(btVector3(0, 0, 1), 0.0);
  btRigidBody ground(btRigidBody::btRigidBodyConstructionInfo(0.0, nullptr, &plane));
  world.addRigidBody(&ground);
  btBoxShape box(btVector3(0.1, 0.1, 0.1));
  btVector3 inertia;
  box.calculateLocalInertia(1.0, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(1.0, nullptr, &box, inertia);
  info.m_startWorldTransform.setOrigin(btVector3(0, 0, 0.1));
  btRigidBody body(info);
  body.setActivationState(DISABLE_DEACTIVATION);
  world.addRigidBody(&body);
  for (int k = 0; k < 1000; ++k) world.stepSimulation(1e-3, 0, 1e-3);  // settled on its face
  double simulated_s = 0.0;
  for (auto _ : state) {
    world.stepSimulation(1e-3, 0, 1e-3);
    simulated_s += 1e-3;
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  world.removeRigidBody(&body);
  world.removeRigidBody(&ground);
}
BENCHMARK(BM_YardstickBulletWorld);

// the whole process of `twistbench run -q --no-plots` on the kinematic paper path (this binary:
// start-up, loading, the run, log.csv and metrics.json written), wall time; against
// BM_PaperPathKinematicRun and BM_FormatPaperPathLogCsv, the same work in-process
void BM_ProcessRunKinematic(benchmark::State& state) {
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("twistbench_bench_process_" + std::to_string(::getpid()));
  const std::string scenario = PaperScenarioPath();
  for (auto _ : state) {
    std::filesystem::remove_all(dir);
    const pid_t child = ::fork();
    if (child == 0) {
      ::execl(self.c_str(), self.c_str(), "run", "-q", "--no-plots", scenario.c_str(), "--out",
              dir.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    int status = 0;
    if (child < 0 || ::waitpid(child, &status, 0) != child || !WIFEXITED(status) ||
        WEXITSTATUS(status) != 0) {
      state.SkipWithError("twistbench run failed");
      break;
    }
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_ProcessRunKinematic)->Unit(benchmark::kMillisecond)->UseRealTime();

// the whole paper_path run on the Bullet robot (closed loop, odometry feedback, no file output)
// at a physics rate (rate_hz:0, the backend's default): its cost per physics step sets against
// BM_BulletRawStep, and the rates' accuracy is in docs/physics_convergence.md
void BM_PaperPathBulletRun(benchmark::State& state) {
  RunWholeScenario(state, PaperScenario("bullet", static_cast<int>(state.range(0))));
}
BENCHMARK(BM_PaperPathBulletRun)
    ->ArgName("rate_hz")
    ->Arg(0)
    ->Arg(500)
    ->Arg(1000)
    ->Arg(2000)
    ->Unit(benchmark::kMillisecond);

// the same on the MuJoCo robot at the default rate, against BM_MujocoRawStep
void BM_PaperPathMujocoRun(benchmark::State& state) {
  RunWholeScenario(state, PaperScenario("mujoco"));
}
BENCHMARK(BM_PaperPathMujocoRun)->Unit(benchmark::kMillisecond);

// a 200-run Monte-Carlo study of paper_path (initial pose sampled) on the kinematic (0) or the
// Bullet (1) backend with 1 or 2 workers; the parallel efficiency is runs_per_s at -j2 over
// twice that at -j1, from one `twistbench bench` invocation
tb::StudySpec Study200(bool bullet) {
  tb::StudySpec study;
  study.name = "bench";
  study.file = std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/studies/bench.yaml";
  study.bases = {std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/paper_path.yaml"};
  study.samples = 200;
  study.monte_carlo = {{"robot.initial_pose.x_m", tb::Distribution::kUniform, -1.0, -0.4}};
  if (bullet) study.overrides = {"robot.backend=bullet"};
  return study;
}

void BM_Study200(benchmark::State& state) {
  const bool bullet = state.range(0) == 1;
  const int jobs = static_cast<int>(state.range(1));
  const tb::StudySpec study = Study200(bullet);
  int runs = 0;
  for (auto _ : state) {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("twistbench_bench_study_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    tb::BatchOptions options;
    options.jobs = jobs;
    options.out_dir = dir;
    if (tb::RunBatch(study, options).outcome != tb::StudyOutcome::kOk)
      state.SkipWithError("the study failed");
    std::filesystem::remove_all(dir);
    runs += 200;
  }
  state.counters["runs_per_s"] = benchmark::Counter(runs, benchmark::Counter::kIsRate);
}
// what a batch pays before its first run to fingerprint the study (fingerprint.txt: every
// run's scenario loaded again for its record, the files hashed), for the same 200 runs; against
// BM_Study200's time per study in the same invocation
void BM_Study200Fingerprint(benchmark::State& state) {
  const tb::StudySpec study = Study200(state.range(0) == 1);
  for (auto _ : state) benchmark::DoNotOptimize(tb::StudyFingerprint(study));
}
// what a study's summary pays per paired comparison: the four bootstraps (mean, median, IQM,
// P(better)) and their jackknifes, at the default 10,000 resamples, over `pairs` draws in four
// strata; a 200-run, two-controller study makes one per metric of the table
void BM_PairedComparison(benchmark::State& state) {
  const auto n = static_cast<int>(state.range(0));
  std::vector<tb::PairedDraw> draws;
  for (int i = 0; i < n; ++i) {
    const double x = 0.001 * ((i * 7919) % 1000);
    draws.push_back({0.1 + x, 0.1 + 0.9 * x + 0.01, true, true, i % 4});
  }
  tb::BootstrapConfig config;
  for (auto _ : state) benchmark::DoNotOptimize(tb::ComparePaired(draws, config));
}
BENCHMARK(BM_PairedComparison)->ArgName("pairs")->Arg(20)->Arg(100)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_Study200Fingerprint)->ArgName("bullet")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_Study200)
    ->ArgNames({"bullet", "jobs"})
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace

int RunBenchmarks(std::vector<std::string> args) {
  std::vector<char*> argv;
  static std::string name = "twistbench bench";
  argv.push_back(name.data());
  for (std::string& a : args) argv.push_back(a.data());
  int argc = static_cast<int>(argv.size());
  benchmark::Initialize(&argc, argv.data());
  if (benchmark::ReportUnrecognizedArguments(argc, argv.data())) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
