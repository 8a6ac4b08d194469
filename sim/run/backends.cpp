// The scenario's robot: its backend's factory (MakeRobot, generated from the backend folders),
// then the firmware and the command and sensor disturbances in front of a simulated one. The
// runner includes no backend.
#include <memory>

#include "sim/hal/backend_factory.hpp"
#include "sim/run/runner.hpp"

namespace twistbench {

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
  MadeRobot made = MakeRobot(scenario, PlantModel(scenario));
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
