#pragma once
/// The rigid bodies of the robot as every physics engine builds them, derived once from the
/// model file: the masses, where the parts sit in the robot frame R (the axle centre on the
/// floor, x forward, z up) and the inertias that follow from the parts' shapes. An engine adds
/// only what is its own (how it represents the rotor, its inertia of a box).

#include <Eigen/Core>

#include "sim/scenario/scenario.hpp"

namespace twistbench {

struct PlantBodies {
  double chassis_mass_kg = 0.0;  ///< mass_kg less the two wheels and the caster
  Eigen::Vector3d com_in_R;      ///< the chassis's centre of mass
  /// the body's box: the footprint runs 0.210 m ahead and 0.301 m behind the axle (ARIA
  /// p3dx.p), so its centre sits 0.0455 m behind it, at the centre of mass's height
  Eigen::Vector3d box_centre_in_R;
  Eigen::Vector3d box_half_m;           ///< half its length, width and height
  double wheel_disc_radial_kgm2 = 0.0;  ///< a drive wheel, a solid disc, about a diameter
  double wheel_disc_axial_kgm2 = 0.0;   ///< the same disc about the axle
  double rotor_at_wheel_kgm2 = 0.0;     ///< the motor rotor seen through the gear: J G^2
  Eigen::Vector3d caster_in_R;  ///< the caster ball's centre: swivel plus trail behind the axle
};

/// Preconditions: a validated model whose wheels and caster weigh less than the robot.
PlantBodies MakePlantBodies(const RobotModel& model);

}  // namespace twistbench
