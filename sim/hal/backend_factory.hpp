#pragma once
/// What a backend's folder gives the runner: a factory that builds its robot from the scenario.
/// Each backend folder (`sim/<name>/`, the one with a `backend.cpp`) defines
/// `const BackendFactory& <Name>Backend()` in its `backend.cpp` and declares its name, words and
/// doc with `twistbench_add_backend()` in its `CMakeLists.txt`; the enum `BackendType`, the
/// loader's table `kBackendTraits` and the runner's table of factories are generated from the
/// folders (sim/CMakeLists.txt), so a backend is its folder (docs/extending.md).

#include <memory>

#include "sim/hal/robot_hardware.hpp"

namespace twistbench {

struct Scenario;
struct RobotModel;
struct PlantConfig;

/// What a factory makes: the robot, and the same object as a plant when it is simulated (the
/// runner steps it, and puts the firmware and the command and sensor disturbances in front).
struct MadeRobot {
  std::unique_ptr<RobotHardware> robot;
  SimulatedPlant* plant = nullptr;

  template <typename T>
  static MadeRobot Simulated(std::unique_ptr<T> made) {
    MadeRobot m;
    m.plant = made.get();
    m.robot = std::move(made);
    return m;
  }
};

struct BackendFactory {
  /// The scenario's robot; `plant_model` is the model file's with the parameter errors applied.
  MadeRobot (*make)(const Scenario& scenario, const RobotModel& plant_model) = nullptr;
  /// A physics engine's robot from what every engine is built from, its own settings at their
  /// defaults: what the engine tests run on every engine of the table. Null on the others.
  MadeRobot (*make_engine)(const PlantConfig& config) = nullptr;
};

}  // namespace twistbench
