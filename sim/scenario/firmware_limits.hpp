#pragma once
/// The motion limits of the Pioneer's firmware (ARCOS): the set-point ramps and the velocity
/// caps, as the robot's configuration (p3dx.p) and the SETA/SETRA/SETV/SETRV commands set them.
/// Plain data; the model file gives the defaults (models/pioneer3dx.yaml).

#include <string_view>

#include "controller/schema_field.hpp"

namespace twistbench {

struct FirmwareLimits {
  double trans_accel_mps2 = 0.3;     ///< TransAccel: |v| set-point growth
  double trans_decel_mps2 = 0.3;     ///< TransDecel: |v| set-point decay (and reversal)
  double rot_accel_radps2 = 1.745;   ///< RotAccel: |w| set-point growth (100 deg/s^2)
  double rot_decel_radps2 = 1.745;   ///< RotDecel: |w| set-point decay
  double trans_vel_max_mps = 1.0;    ///< TransVelMax: cap on |v|
  double rot_vel_max_radps = 1.745;  ///< RotVelMax: cap on |w| (100 deg/s)
  double cycle_s = 0.005;            ///< the firmware's motion cycle: the ramps advance per cycle

  /// The ramps and caps, the keys of a scenario's `robot.firmware` map and of the model file
  /// (where each is required, and `firmware_cycle_s` follows them).
  template <typename Archive>
  void Serialize(Archive& a, bool required = false) {
    using schema::F;
    const auto k = [&](double& v, std::string_view key, std::string_view unit,
                       std::string_view doc) {
      a.Visit(F(v, {.key = key,
                    .unit = unit,
                    .rule = schema::Rule::kPositive,
                    .doc = doc,
                    .need = required ? schema::Need::kRequired : schema::Need::kOptional}));
    };
    k(trans_accel_mps2, "trans_accel_mps2", "m/s^2",
      "TransAccel: growth of the |v| set-point (the default of robot.firmware)");
    k(trans_decel_mps2, "trans_decel_mps2", "m/s^2",
      "TransDecel: decay (and reversal) of the |v| set-point");
    k(rot_accel_radps2, "rot_accel_radps2", "rad/s^2", "RotAccel: growth of the |w| set-point");
    k(rot_decel_radps2, "rot_decel_radps2", "rad/s^2", "RotDecel: decay of the |w| set-point");
    k(trans_vel_max_mps, "trans_vel_max_mps", "m/s", "TransVelMax: cap on |v|");
    k(rot_vel_max_radps, "rot_vel_max_radps", "rad/s", "RotVelMax: cap on |w|");
  }
};

/// What a scenario's `robot.firmware` says: the model's limits with its overrides, or `ideal`
/// (no ramps, no caps: wheel commands reach the wheels' velocity loops as written).
struct FirmwareSpec {
  bool ideal = false;
  FirmwareLimits limits;
  bool given = false;  ///< the scenario wrote a map (a real robot is sent it; see arcos)

  /// the keys of the map form (the loader reads `ideal`)
  template <typename Archive>
  void Serialize(Archive& a) {
    limits.Serialize(a);
  }
};

}  // namespace twistbench
