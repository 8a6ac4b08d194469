// The scenario's robot: one factory per backend, found through one table, then the firmware and
// the command and sensor disturbances in front of a simulated one. The runner includes no
// backend; a new backend is its folder, its factory here and its name in the loader.
#include <memory>

#include "sim/arcos/arcos_robot.hpp"
#include "sim/bullet/bullet_robot.hpp"
#include "sim/kinematic/kinematic_robot.hpp"
#include "sim/mujoco/mujoco_robot.hpp"
#include "sim/run/runner.hpp"

namespace twistbench {

namespace {

// what a factory makes: the robot, and the same object as a plant when it is simulated
struct Made {
  std::unique_ptr<RobotHardware> robot;
  SimulatedPlant* plant = nullptr;
};

template <typename T>
Made Simulated(std::unique_ptr<T> robot) {
  Made m;
  m.plant = robot.get();
  m.robot = std::move(robot);
  return m;
}

Made MakeKinematic(const Scenario& scenario, const RobotModel& plant_model) {
  return Simulated(std::make_unique<KinematicRobot>(plant_model.geometry,
                                                    scenario.robot.initial_pose));
}

// what every physics engine's robot is built from
void FillPlant(const Scenario& scenario, const RobotModel& plant_model, PlantConfig& config) {
  config.model = plant_model;
  config.initial_pose = scenario.robot.initial_pose;
  config.physics_rate_hz = scenario.physics_rate_hz;
  config.sensors = scenario.robot.sensors;
  config.seed = scenario.seed;
  config.disturbances = scenario.disturbances;
  if (scenario.parameter_errors.inertia) {
    config.chassis_inertia_scale = scenario.parameter_errors.inertia->Apply(1.0);
  }
}

Made MakeBullet(const Scenario& scenario, const RobotModel& plant_model) {
  BulletRobotConfig config;
  FillPlant(scenario, plant_model, config);
  config.solver_iterations = scenario.robot.bullet.solver_iterations;
  return Simulated(std::make_unique<BulletRobot>(config));
}

Made MakeMujoco(const Scenario& scenario, const RobotModel& plant_model) {
  MujocoRobotConfig config;
  FillPlant(scenario, plant_model, config);
  return Simulated(std::make_unique<MujocoRobot>(config));
}

// a robot with its own world: no plant, no injected disturbances (the loader refuses them)
Made MakeArcos(const Scenario& scenario, const RobotModel& /*plant_model*/) {
  arcos::ArcosRobotConfig config;
  const ArcosSpec& spec = scenario.robot.arcos;
  config.host = spec.host;
  config.port = spec.port;
  config.device = spec.device;
  config.baud = spec.baud;
  config.timeout_s = spec.timeout_s;
  config.command =
      spec.command == ArcosCommand::kVel2 ? arcos::DriveCommand::kVel2 : arcos::DriveCommand::kVelRvel;
  config.geometry = scenario.robot.model.geometry;
  config.initial_pose = scenario.robot.initial_pose;
  if (scenario.robot.firmware.given) config.firmware_limits = scenario.robot.firmware.limits;
  Made m;
  m.robot = std::make_unique<arcos::ArcosRobot>(config);
  return m;
}

struct BackendEntry {
  BackendType type;
  Made (*make)(const Scenario&, const RobotModel&);
};

constexpr BackendEntry kBackends[] = {
    {BackendType::kKinematic, MakeKinematic},
    {BackendType::kBullet, MakeBullet},
    {BackendType::kMujoco, MakeMujoco},
    {BackendType::kArcos, MakeArcos},
};

}  // namespace

RobotModel PlantModel(const Scenario& scenario) {
  RobotModel m = scenario.robot.model;
  const ParameterErrors& e = scenario.parameter_errors;
  if (e.wheel_radius) m.geometry.wheel_radius_m = e.wheel_radius->Apply(m.geometry.wheel_radius_m);
  if (e.track) m.geometry.track_m = e.track->Apply(m.geometry.track_m);
  if (e.mass) m.mass_kg = e.mass->Apply(m.mass_kg);
  return m;
}

Backend MakeBackend(const Scenario& scenario, bool with_firmware) {
  Backend b;
  Made made;
  for (const BackendEntry& entry : kBackends) {
    if (entry.type == scenario.robot.backend) made = entry.make(scenario, PlantModel(scenario));
  }
  b.inner = std::move(made.robot);
  b.inner_plant = made.plant;
  if (made.plant == nullptr) {
    b.robot = b.inner.get();
    return b;
  }
  // the firmware between the link and the wheels' velocity loops; the command and sensor
  // paths' disturbances in front of both (a delayed command is delayed on the link)
  RobotHardware* robot = b.inner.get();
  SimulatedPlant* plant = b.inner_plant;
  if (with_firmware && !scenario.robot.firmware.ideal) {
    b.firmware = std::make_unique<FirmwareRobot>(*robot, *plant, scenario.robot.firmware.limits,
                                                 scenario.robot.model.geometry,
                                                 1.0 / scenario.physics_rate_hz);
    robot = b.firmware.get();
    plant = b.firmware.get();
  }
  b.disturbed = std::make_unique<DisturbedRobot>(
      *robot, *plant, scenario.disturbances, scenario.robot.model.geometry,
      scenario.controller.period_s, 1.0 / scenario.physics_rate_hz, scenario.seed);
  b.robot = b.disturbed.get();
  b.plant = b.disturbed.get();
  return b;
}

}  // namespace twistbench
