#pragma once
/// What a backend's folder gives the runner: a factory that builds its robot from its own
/// config. Each backend folder (`sim/<name>/`, the one with a `backend.cpp`) defines
/// `const BackendFactory& <Name>Backend()` in its `backend.cpp`, fills its config from the
/// scenario in its `config.cpp` (`std::any <Name>ConfigOf(const Scenario&, const RobotModel&)`),
/// and declares its name, words and doc with `twistbench_add_backend()` in its `CMakeLists.txt`;
/// the enum `BackendType`, the loader's table `kBackendTraits` and the runner's table of
/// factories are generated from the folders (sim/CMakeLists.txt), so a backend is its folder
/// (docs/extending.md).

#include <any>
#include <memory>

#include "sim/hal/robot_hardware.hpp"

namespace twistbench {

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

/// What a backend's folder makes its robot from. The backend's library never sees a Scenario:
/// its own config struct (BulletRobotConfig, ArcosRobotConfig, ...) is filled from the scenario
/// by its folder's `config.cpp` (`<Name>ConfigOf`), which the runner links, and handed to
/// `make` in a std::any.
struct BackendFactory {
  /// The robot from the backend's own config (a std::any holding its config struct; another
  /// type is a programming error, std::bad_any_cast).
  MadeRobot (*make)(const std::any& config) = nullptr;
  /// A physics engine's robot from what every engine is built from, its own settings at their
  /// defaults: what the engine tests run on every engine of the table. Null on the others.
  MadeRobot (*make_engine)(const PlantConfig& config) = nullptr;
};

}  // namespace twistbench
