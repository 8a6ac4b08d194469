#include "sim/plant/plant_bodies.hpp"

#include "controller/check.hpp"

namespace twistbench {

PlantBodies MakePlantBodies(const RobotModel& m) {
  PlantBodies b;
  const double r = m.geometry.wheel_radius_m;
  b.chassis_mass_kg = ChassisMassKg(m);
  TB_DEMAND(b.chassis_mass_kg > 0.0);
  b.com_in_R = Eigen::Vector3d(-m.com_behind_axle_m, 0.0, m.com_height_m);
  b.box_centre_in_R = Eigen::Vector3d(0.210 - 0.5 * m.body_length_m, 0.0, m.com_height_m);
  b.box_half_m =
      Eigen::Vector3d(0.5 * m.body_length_m, 0.5 * m.body_width_m, 0.5 * m.body_height_m);
  b.wheel_disc_radial_kgm2 = m.wheel_mass_kg * (3 * r * r + m.wheel_width_m * m.wheel_width_m) / 12;
  b.wheel_disc_axial_kgm2 = 0.5 * m.wheel_mass_kg * r * r;
  b.rotor_at_wheel_kgm2 = m.motor_rotor_inertia_kgm2 * m.gear_ratio * m.gear_ratio;
  b.caster_in_R = Eigen::Vector3d(-(m.caster_swivel_behind_axle_m + m.caster_trail_m), 0.0,
                                  m.caster_wheel_radius_m);
  return b;
}

}  // namespace twistbench
