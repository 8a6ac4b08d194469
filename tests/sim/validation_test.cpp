// Physics validation of the Bullet Pioneer 3-DX (docs/validation.md). Each test checks one row
// against the robot's data (the ARCOS / MobileSim motion limits, the Webots top speed, the
// sourced geometry and masses of models/pioneer3dx.yaml) or against first principles computed
// here from the model file's constants, never against an earlier run of the code. Each prints
// its figures ("[ measured ] ...", the numbers in the doc) and says where its tolerance comes
// from. The robot is driven as the runner drives it: the plant at the default physics rate, behind
// the motion firmware (sim/firmware/) or alone (`robot.firmware: ideal`).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/config_fixtures.hpp"
#include "common/engines.hpp"
#include "common/pioneer_model.hpp"
#include "sim/firmware/firmware_robot.hpp"
#include "sim/loader/scenario_loader.hpp"

namespace twistbench {
namespace {

constexpr double kG = 9.81;  // the Bullet world's gravity, m/s^2

// How far a tyre's tread may creep over the floor while it transmits the ramps' traction
// (~1.7 N a wheel, 6 % of its friction): a rubber tyre's longitudinal slip stiffness is some
// 10-20 times its load per unit slip (typical of rubber tyres; none is published for the
// Pioneer's), i.e. 0.25-0.5 % slip at this traction; 0.5 % at the 0 -> 1 m/s ramp's mean
// speed, 0.5 m/s, is 2.5 mm/s. Rows 2, 3, 5a and 7 allow this much (Bullet's contact has no
// tyre model, but its friction solve leaves a creep of its own).
constexpr double kCreepAllowMps = 2.5e-3;

// The engine the current test runs on: every test runs on both (the fixture sets it before the
// test body), and each figure it prints is named after it
BackendType g_engine = BackendType::kBullet;

// the physics rate and step: the engine's default (its RATE_HZ)
double RateHz() { return TraitsOf(g_engine).default_rate_hz; }
double Dt() { return 1.0 / RateHz(); }

void Measured(const std::string& what, double value) {
  testing::Measured((std::string(BackendName(g_engine)) + ": " + what).c_str(), value);
}

class ValidationTest : public ::testing::TestWithParam<BackendType> {
 protected:
  void SetUp() override { g_engine = GetParam(); }
  static bool OnMujoco() { return g_engine == BackendType::kMujoco; }
};

using testing::PioneerModel;

// ---------------------------------------------------------------------------------------------
// First principles from the model file's constants
// ---------------------------------------------------------------------------------------------
struct Physics {
  explicit Physics(const RobotModel& m) : model(m) {
    r = m.geometry.wheel_radius_m;
    b = 0.5 * m.geometry.track_m;
    mass = m.mass_kg;
    // the whole robot's centre of mass: the chassis (mass less wheels and caster) at the
    // model's com_behind_axle_m and com_height_m, the wheels on the axle, the caster ball at
    // its contact point: 5.7 cm behind the axle, 15.0 cm up
    const double chassis = m.mass_kg - 2.0 * m.wheel_mass_kg - m.caster_mass_kg;
    caster_behind = m.caster_swivel_behind_axle_m + m.caster_trail_m;
    com_behind = (chassis * m.com_behind_axle_m + m.caster_mass_kg * caster_behind) / mass;
    com_height = (chassis * m.com_height_m + 2.0 * m.wheel_mass_kg * r +
                  m.caster_mass_kg * m.caster_wheel_radius_m) /
                 mass;
    // a drive wheel's inertia about its axle as built: the disc plus the rotor through the gear
    wheel_axial =
        0.5 * m.wheel_mass_kg * r * r + m.motor_rotor_inertia_kgm2 * m.gear_ratio * m.gear_ratio;
    // static loads, from the moments about the wheels' contact line
    caster_load = mass * kG * com_behind / caster_behind;
    wheels_load = mass * kG - caster_load;
    // the drive's net torque at the wheel: beta u - damping w - Coulomb (back-EMF and viscous
    // friction in `damping`)
    beta = m.gear_ratio * m.motor_torque_constant_nm_per_a / m.motor_resistance_ohm;
    damping = m.gear_ratio * m.gear_ratio * m.motor_torque_constant_nm_per_a *
                  m.motor_torque_constant_nm_per_a / m.motor_resistance_ohm +
              m.drive_viscous_friction_nm_per_radps;
    max_torque = m.gear_ratio * m.motor_torque_constant_nm_per_a * m.motor_current_limit_a;
  }

  // no-load wheel speed at the battery voltage: beta V = damping w + Coulomb friction
  double NoLoadWheelSpeed() const {
    return (beta * model.battery_voltage_v - model.drive_coulomb_friction_nm) / damping;
  }
  // The wheel's velocity loop (PI on the speed; plant beta / (J s + damping)) is of type 1: it
  // follows a ramp of its set-point at a constant lag 1 / K_v, K_v = beta ki / damping, which
  // does not depend on the inertia it drives.
  double LoopLagS() const { return damping / (beta * model.velocity_loop_ki_v_per_rad); }
  // The firmware's set-point is a staircase stepping at the start of each cycle: it leads the
  // continuous ramp by half a cycle.
  double RampLagS() const { return LoopLagS() - 0.5 * model.firmware.cycle_s; }
  // Decelerating with the wheels rolling, the caster's load (moments about the wheels' contact
  // line: gravity, the inertial force at the CoM height, the wheels' spin slowing down) is zero
  // at a = m g d / (m h + 2 I_axle / r).
  double TipDecelRolling() const {
    return mass * kG * com_behind / (mass * com_height + 2.0 * wheel_axial / r);
  }
  // the same without the wheels' spin (the classic rigid-body g d / h)
  double TipDecelRigid() const { return kG * com_behind / com_height; }
  // Nose-down pitch about the axle at which the body's front lower edge meets the floor: the
  // chassis box runs 0.210 m ahead of the axle (ARIA p3dx.p), its bottom com_height -
  // body_height / 2 above the floor.
  double NoseTouchPitchRad() const {
    const double x = 0.210, z = model.com_height_m - 0.5 * model.body_height_m - r;  // from axle
    // the edge's height above the axle after a pitch p, -x sin p + z cos p, reaches -r
    return std::asin(r / std::hypot(x, z)) - std::atan2(-z, x);
  }
  // pitch at which the CoM would pass above the wheels' contact line (tipping over forward)
  double TipOverPitchRad() const { return std::atan2(com_behind, com_height - r); }
  // The static lateral friction limit: the wheels' friction on their share of the weight (the
  // caster is a ball rolling freely every way: it holds nothing sideways).
  double LateralFrictionLimitN() const { return model.wheel_lateral_friction * wheels_load; }
  // A sideways force F at floor level under the axle leaves both wheels on the floor while the
  // roll moment of the net force at the CoM's height, (F - mu N_w) h, is below N_w b.
  double LateralRollThresholdN() const {
    return LateralFrictionLimitN() + wheels_load * b / com_height;
  }
  // Wheels sliding forward at a steady spin (their net torque all goes into the traction F, so
  // the spin angular momentum is constant): moments about the contact line give the caster
  // L N_c = m g d + F h, and F = mu (m g - N_c) gives F = mu m g (1 - d / L) / (1 + mu h / L).
  double SlidingTractionN() const {
    const double mu = model.wheel_friction, l = caster_behind;
    return mu * mass * kG * (1.0 - com_behind / l) / (1.0 + mu * com_height / l);
  }
  // the wheel's spin while it slides: its saturated drive's net torque equals F r / 2
  double SlidingWheelSpeed() const {
    return (beta * model.battery_voltage_v - model.drive_coulomb_friction_nm -
            0.5 * SlidingTractionN() * r) /
           damping;
  }

  RobotModel model;
  double r, b, mass, caster_behind, com_behind, com_height, wheel_axial;
  double caster_load, wheels_load, beta, damping, max_torque;
};

// ---------------------------------------------------------------------------------------------
// The robot: the Bullet plant, alone (firmware ideal) or behind the motion firmware, stepped at
// the default physics rate; the chassis pitch and the treads' speeds derived from what the public
// API gives
// ---------------------------------------------------------------------------------------------
class Rig {
 public:
  Rig(const RobotModel& model, std::optional<FirmwareLimits> firmware,
      std::vector<DisturbanceSpec> disturbances = {})
      : phys_(model) {
    config_.model = model;
    config_.physics_rate_hz = RateHz();
    config_.disturbances = std::move(disturbances);
    MadeRobot made = testing::MakeEngine(g_engine, config_);
    plant_ = made.plant;
    hal_ = std::move(made.robot);
    if (firmware) {
      firmware_ = std::make_unique<FirmwareRobot>(*hal_, *plant_, *firmware, model.geometry, Dt());
    }
    EXPECT_TRUE(Hal().Configure().ok);
    EXPECT_TRUE(Hal().Activate().ok);
  }

  RobotHardware& Hal() {
    if (firmware_) return *firmware_;
    return *hal_;
  }
  void Command(const Twist2& twist) {
    EXPECT_TRUE(Hal().Write(t(), WheelSpeedsFromTwist(twist, config_.model.geometry)).ok);
  }
  void CommandWheels(const WheelSpeeds& w) { EXPECT_TRUE(Hal().Write(t(), w).ok); }

  // steps for `seconds`, calling each() after every step
  void Run(double seconds, const std::function<void()>& each = {}) {
    const long n = std::lround(seconds / Dt());
    for (long k = 0; k < n; ++k) {
      if (firmware_) {
        firmware_->Step(Dt());
      } else {
        plant_->Step(Dt());
      }
      ++steps_;
      Derive();
      if (each) each();
    }
  }

  double t() const { return static_cast<double>(steps_) * Dt(); }
  // when the firmware takes up a command written now: at the start of its next cycle
  double NextCycleS() const {
    const long per = std::max(1L, std::lround(config_.model.firmware.cycle_s / Dt()));
    return static_cast<double>((steps_ + per - 1) / per * per) * Dt();
  }
  Pose2 Pose() const { return plant_->GroundTruthPose(); }
  Twist2 Twist() const { return plant_->GroundTruthTwist(); }
  PlantTelemetry Telemetry() const { return plant_->Telemetry(); }
  // the whole robot's centre of mass on the floor plane (world), from the axle's pose (level)
  std::array<double, 2> Com() const {
    const Pose2 p = Pose();
    return {p.x_m - phys_.com_behind * std::cos(p.theta_rad),
            p.y_m - phys_.com_behind * std::sin(p.theta_rad)};
  }
  // chassis pitch about the axle, positive nose down (the mean of the two wheels' estimates)
  double PitchRad() const { return 0.5 * (pitch_[0] + pitch_[1]); }
  double PitchDisagreementRad() const { return std::abs(pitch_[0] - pitch_[1]); }
  // each tread's speed over the floor, w R of the wheel's absolute spin, m/s [right, left]
  const std::array<double, 2>& Tread() const { return tread_; }
  double TreadV() const { return 0.5 * (tread_[0] + tread_[1]); }
  double TreadW() const { return (tread_[0] - tread_[1]) / (2.0 * phys_.b); }

 private:
  // The chassis pitch is not in the API: it is derived. A wheel's absolute spin about the axle
  // comes from its slip ratio, (w R - v_x) / max(|w R|, |v_x|, 1e-3), and its centre's forward
  // speed (the axle's, plus w b for the right wheel, minus for the left); its encoder gives its
  // rotation relative to the chassis. The spin summed as Bullet integrates it (post-step
  // velocity times the step) less the encoder angle is the chassis's own rotation about the
  // axle: the pitch, to an encoder tick (0.005 deg) in smooth motion; at an impact it is off by
  // the hinge's momentary stretch over the wheel radius (0.6 deg per mm).
  static double SurfaceSpeed(double slip, double vx) {
    const double scale = std::max(std::abs(vx), 1e-3);
    const double s = vx + slip * scale;  // the case |w R| <= max(|v_x|, 1e-3)
    if (std::abs(s) <= scale * (1.0 + 1e-9)) return s;
    return slip > 0.0 ? vx / (1.0 - slip) : vx / (1.0 + slip);  // |w R| larger: its sign is slip's
  }
  void Derive() {
    const PlantTelemetry tel = plant_->Telemetry();
    const Twist2 tw = plant_->GroundTruthTwist();
    SensorState s;
    EXPECT_TRUE(hal_->Read(t(), s).ok);
    for (int i = 0; i < 2; ++i) {
      const double vx = tw.v_mps + (i == 0 ? 1.0 : -1.0) * phys_.b * tw.w_radps;
      tread_[i] = SurfaceSpeed(tel.slip_ratio[i], vx);
      wheel_angle_[i] += tread_[i] / phys_.r * Dt();
      const double encoder =
          static_cast<double>(s.encoder_ticks[i]) * 2.0 * M_PI / s.ticks_per_wheel_rev;
      pitch_[i] = wheel_angle_[i] - encoder;
    }
  }

  Physics phys_;
  PlantConfig config_;
  std::unique_ptr<RobotHardware> hal_;
  SimulatedPlant* plant_ = nullptr;
  std::unique_ptr<FirmwareRobot> firmware_;
  long steps_ = 0;
  std::array<double, 2> wheel_angle_{};
  std::array<double, 2> pitch_{};
  std::array<double, 2> tread_{};
};

// mean of f() over the next `seconds` (averages the firmware's 5 ms staircase out)
double MeanOver(Rig& rig, double seconds, const std::function<double()>& f) {
  double sum = 0.0;
  long n = 0;
  rig.Run(seconds, [&] {
    sum += f();
    ++n;
  });
  return sum / static_cast<double>(n);
}

// least-squares slope of samples (t, y)
double Slope(const std::vector<std::array<double, 2>>& s) {
  double mt = 0, my = 0;
  for (const auto& p : s) mt += p[0], my += p[1];
  mt /= static_cast<double>(s.size());
  my /= static_cast<double>(s.size());
  double num = 0, den = 0;
  for (const auto& p : s) num += (p[0] - mt) * (p[1] - my), den += (p[0] - mt) * (p[0] - mt);
  return num / den;
}

// how late samples (t, y) run behind the ramp y = from + rate (t - t0), averaged
double LagBehind(const std::vector<std::array<double, 2>>& s, double t0, double from, double rate) {
  double sum = 0;
  for (const auto& p : s) sum += (p[0] - t0) - (p[1] - from) / rate;
  return sum / static_cast<double>(s.size());
}

// ---------------------------------------------------------------------------------------------
// 1. Top speed
// ---------------------------------------------------------------------------------------------
// Without the firmware's cap the wheels reach the motors' no-load speed at the battery voltage
// (the velocity loop's output clamped at 12 V): beta V = damping w + Coulomb, from the model's
// motor constants; a steady roll needs no traction (the drive's friction is inside the drive),
// so v = w R. The robot's data: Webots' "about 1.2 m/s" (12.3 rad/s). With the firmware,
// TransVelMax (1.0 m/s: MobileSim p3dx) caps it. From rest and from motion (0.5 m/s).
// Tolerances: 0.2 % against the no-load speed (no traction, so no slip: only the rig's joint
// errors, micrometres); +-0.05 m/s against Webots (two significant digits); 0.2 % on the cap
// (the PI loop has no steady error; 10.1 of the 12 V suffice at 1 m/s); the steady motor torque
// equals the drive friction b w + c within 2 % (all the motor works against).
TEST_P(ValidationTest, TopSpeedIsTheMotorsNoLoadSpeedAndTheFirmwareCapsIt) {
  const RobotModel model = PioneerModel();
  const Physics ph(model);
  const double v_nl = ph.NoLoadWheelSpeed() * ph.r;
  Measured("top speed from the motor constants (no load), m/s", v_nl);

  // firmware ideal, from rest: the Webots maximum wheel speed on both wheels
  Rig ideal(model, std::nullopt);
  ideal.CommandWheels({model.max_wheel_speed_radps, model.max_wheel_speed_radps});
  ideal.Run(3.0);
  const double v_ideal = MeanOver(ideal, 0.5, [&] { return ideal.Twist().v_mps; });
  const PlantTelemetry tel = ideal.Telemetry();
  const double w = v_ideal / ph.r;
  const double friction =
      model.drive_viscous_friction_nm_per_radps * w + model.drive_coulomb_friction_nm;
  Measured("top speed, firmware ideal, from rest, m/s", v_ideal);
  Measured("steady motor torque at top speed, N m", tel.motor_torque_nm[0]);
  Measured("drive friction b w + c at top speed, N m", friction);
  EXPECT_NEAR(v_ideal, v_nl, 0.002 * v_nl);
  EXPECT_NEAR(v_ideal, 1.2, 0.05);
  EXPECT_NEAR(tel.motor_torque_nm[0], friction, 0.02 * friction);
  EXPECT_NEAR(tel.motor_torque_nm[1], friction, 0.02 * friction);

  // the firmware with its cap lifted, from motion: 0.5 m/s, then 2 m/s asked
  FirmwareLimits lifted = model.firmware;
  lifted.trans_vel_max_mps = 10.0;
  Rig open(model, lifted);
  open.Command({0.5, 0.0});
  open.Run(3.0);
  ASSERT_NEAR(open.Twist().v_mps, 0.5, 0.002);
  open.Command({2.0, 0.0});
  open.Run(5.0);
  const double v_open = MeanOver(open, 0.5, [&] { return open.Twist().v_mps; });
  Measured("top speed, firmware cap lifted, from 0.5 m/s, m/s", v_open);
  EXPECT_NEAR(v_open, v_nl, 0.002 * v_nl);

  // the firmware as configured: 2 m/s asked, TransVelMax holds 1.0 m/s
  Rig capped(model, model.firmware);
  capped.Command({2.0, 0.0});
  capped.Run(5.0);
  const double v_cap = MeanOver(capped, 0.5, [&] { return capped.Twist().v_mps; });
  Measured("speed, firmware, 2 m/s asked (TransVelMax 1.0), m/s", v_cap);
  EXPECT_NEAR(v_cap, model.firmware.trans_vel_max_mps, 0.002 * model.firmware.trans_vel_max_mps);
}

// ---------------------------------------------------------------------------------------------
// 2. Step response under the ramps
// ---------------------------------------------------------------------------------------------
// A speed step goes through TransAccel / TransDecel (0.3 m/s^2: MobileSim p3dx, ARCOS P3-AT):
// the speed follows the ramp at its slope, late by the type-1 velocity loop's lag 1 / K_v =
// damping / (beta ki) (19.4 ms from the model's motor and PI constants) less the half cycle
// (2.5 ms) the staircase leads by: 16.9 ms, counted from the firmware cycle that takes the
// command up. From rest (0 -> 0.6 m/s) and from motion (0.6 -> 0.2 -> 0.6 m/s). The wheels'
// treads (their spin times R) carry the loop's lag; the body adds the tread's creep over the
// floor under the ramp's traction.
// Tolerances: the slope within 1 % (past the loop's transients, time constants <= 0.09 s, the
// lag is constant along the ramp); the treads' lag within 1 ms (the drive holds its torque over
// each physics step, 0.5 ms at the default rate); the body's lag between the treads' and the
// treads' plus the creep allowance over the ramp's slope (2.5 mm/s / 0.3 m/s^2 = 8.3 ms); the
// ramp's end overshoots by under 2 a / K_v (the integrator's charge along the ramp is worth a / K_v
// of speed error); the new speed is held to 0.2 %.
TEST_P(ValidationTest, StepResponseFollowsTheRampsFromRestAndFromMotion) {
  const RobotModel model = PioneerModel();
  const Physics ph(model);
  const double lag = ph.RampLagS();
  Measured("velocity loop lag 1/K_v, ms", 1e3 * ph.LoopLagS());
  Measured("expected lag behind the ramp (1/K_v - cycle/2), ms", 1e3 * lag);

  struct Segment {
    std::string name;
    double from, to;  // m/s
    double rate;      // m/s^2, signed
  };
  Rig rig(model, model.firmware);
  const std::vector<Segment> segments = {
      {"0 -> 0.6 m/s (from rest)", 0.0, 0.6, model.firmware.trans_accel_mps2},
      {"0.6 -> 0.2 m/s (from motion)", 0.6, 0.2, -model.firmware.trans_decel_mps2},
      {"0.2 -> 0.6 m/s (from motion)", 0.2, 0.6, model.firmware.trans_accel_mps2}};
  for (const Segment& s : segments) {
    rig.Command({s.to, 0.0});
    const double t0 = rig.NextCycleS();
    const double ramp_s = (s.to - s.from) / s.rate;
    // the ramp's middle: 0.25 s after its start to 0.1 s before its end
    rig.Run(0.25);
    std::vector<std::array<double, 2>> body, tread;
    rig.Run(ramp_s - 0.35, [&] {
      body.push_back({rig.t(), rig.Twist().v_mps});
      tread.push_back({rig.t(), rig.TreadV()});
    });
    const double slope = Slope(body);
    const double body_lag = LagBehind(body, t0, s.from, s.rate);
    const double tread_lag = LagBehind(tread, t0, s.from, s.rate);
    double overshoot = 0.0;
    rig.Run(2.0, [&] {
      overshoot = std::max(overshoot, (rig.Twist().v_mps - s.to) * (s.rate > 0 ? 1 : -1));
    });
    const double settled = MeanOver(rig, 0.5, [&] { return rig.Twist().v_mps; });
    Measured("ramp slope, " + s.name + ", m/s^2", slope);
    Measured("treads' lag behind the ramp, " + s.name + ", ms", 1e3 * tread_lag);
    Measured("body's lag behind the ramp, " + s.name + ", ms", 1e3 * body_lag);
    Measured("overshoot at the ramp's end, " + s.name + ", m/s", overshoot);
    EXPECT_NEAR(slope, s.rate, 0.01 * std::abs(s.rate)) << s.name;
    EXPECT_NEAR(tread_lag, lag, 0.001) << s.name;
    EXPECT_GT(body_lag, tread_lag - 0.0005) << s.name;
    EXPECT_LT(body_lag, tread_lag + kCreepAllowMps / std::abs(s.rate)) << s.name;
    EXPECT_LT(overshoot, 2.0 * std::abs(s.rate) * ph.LoopLagS()) << s.name;
    EXPECT_NEAR(settled, s.to, 0.002 * s.to) << s.name;
  }
}

// ---------------------------------------------------------------------------------------------
// 3. In-place spin
// ---------------------------------------------------------------------------------------------
// w = 1 rad/s asked from rest: the yaw rate ramps at RotAccel (100 deg/s^2: MobileSim, ARCOS)
// to 1 rad/s, late by the same loop lag as the translation (16.9 ms); then, from that spin,
// 3 rad/s asked: RotVelMax (100 deg/s = 1.745 rad/s) caps it. The axle centre stays put: it is
// the spin's instantaneous centre, and keeping the CoM (5.7 cm behind) on its circle takes
// m w^2 d = 1.6 N at the cap, 3 % of the wheels' lateral friction: no slide.
// Tolerances: over the ramp's last 0.2 s (its first 0.35 s hold the loop's transient), slope
// within 1 %, the treads' lag within 1 ms and the body's between it and the creep allowance
// (2 x 2.5 mm/s over the track, over RotAccel: 8.7 ms), as in row 2; the yaw rates within 0.5 %
// (the loops hold each wheel's speed exactly; 0.5 % is the spin-yaw bias docs/bullet.md allows
// its spin test, -0.11 % measured there); the axle centre within 2 mm of its start.
TEST_P(ValidationTest, SpinInPlaceRampsAtRotAccelAndCapsAtRotVelMax) {
  const RobotModel model = PioneerModel();
  const Physics ph(model);
  const FirmwareLimits& fw = model.firmware;
  Rig rig(model, fw);
  double wander = 0.0;
  auto track = [&] {
    const Pose2 p = rig.Pose();
    wander = std::max(wander, std::hypot(p.x_m, p.y_m));
  };
  rig.Command({0.0, 1.0});
  const double t0 = rig.NextCycleS();
  rig.Run(0.35, track);
  std::vector<std::array<double, 2>> body, tread;
  rig.Run(0.2, [&] {
    track();
    body.push_back({rig.t(), rig.Twist().w_radps});
    tread.push_back({rig.t(), rig.TreadW()});
  });
  rig.Run(1.5, track);
  const double w1 = MeanOver(rig, 0.5, [&] {
    track();
    return rig.Twist().w_radps;
  });
  rig.Command({0.0, 3.0});
  rig.Run(2.0, track);
  const double w_cap = MeanOver(rig, 1.0, [&] {
    track();
    return rig.Twist().w_radps;
  });
  const double slope = Slope(body);
  const double body_lag = LagBehind(body, t0, 0.0, fw.rot_accel_radps2);
  const double tread_lag = LagBehind(tread, t0, 0.0, fw.rot_accel_radps2);
  const double creep_lag = 2.0 * kCreepAllowMps / model.geometry.track_m / fw.rot_accel_radps2;
  Measured("spin-up slope, rad/s^2", slope);
  Measured("spin-up: treads' lag behind the ramp, ms", 1e3 * tread_lag);
  Measured("spin-up: body's lag behind the ramp, ms", 1e3 * body_lag);
  Measured("yaw rate, 1 rad/s asked, rad/s", w1);
  Measured("yaw rate, 3 rad/s asked (RotVelMax 1.745), rad/s", w_cap);
  Measured("axle centre's largest distance from its start, m", wander);
  Measured("centripetal force on the CoM at the cap, N",
           ph.mass * fw.rot_vel_max_radps * fw.rot_vel_max_radps * ph.com_behind);
  EXPECT_NEAR(slope, fw.rot_accel_radps2, 0.01 * fw.rot_accel_radps2);
  EXPECT_NEAR(tread_lag, ph.RampLagS(), 0.001);
  EXPECT_GT(body_lag, tread_lag - 0.0005);
  EXPECT_LT(body_lag, tread_lag + creep_lag);
  EXPECT_NEAR(w1, 1.0, 0.005);
  EXPECT_NEAR(w_cap, fw.rot_vel_max_radps, 0.005 * fw.rot_vel_max_radps);
  EXPECT_LT(wander, 0.002);
}

// ---------------------------------------------------------------------------------------------
// 4. Turning circle
// ---------------------------------------------------------------------------------------------
// From a straight run at 0.3 m/s, w = 0.3 rad/s added: a circle of radius v / w = 1 m. A full
// turn is recorded every 10 physics steps (5 ms at the default rate) once the rotation's ramp (0.17
// s) has settled; the centre is the mean of the points (evenly spaced on the circle), the radius
// each point's distance from it. Tolerance: 1 % on every point. The radius scales with the track
// the wheels really turn on (w = R (wR - wL) / track): the sources' tracks spread by 12 % (p2os
// 0.316 m, Webots 0.33 m, 0.357 m effective from ARIA's DiffConvFactor), and 1 % is a twelfth of
// that spread; the centripetal force (0.8 N) is 1.5 % of the wheels' lateral friction, so they do
// not slide.
TEST_P(ValidationTest, TurningCircleHasRadiusVOverW) {
  const RobotModel model = PioneerModel();
  Rig rig(model, model.firmware);
  rig.Command({0.3, 0.0});
  rig.Run(2.0);
  rig.Command({0.3, 0.3});
  rig.Run(1.0);
  std::vector<Pose2> trail;
  rig.Run(2.0 * M_PI / 0.3, [&] {
    if (std::lround(rig.t() / Dt()) % 10 == 0) trail.push_back(rig.Pose());
  });
  double cx = 0, cy = 0;
  for (const Pose2& p : trail) cx += p.x_m, cy += p.y_m;
  cx /= static_cast<double>(trail.size());
  cy /= static_cast<double>(trail.size());
  double lo = INFINITY, hi = 0, mean = 0;
  for (const Pose2& p : trail) {
    const double rad = std::hypot(p.x_m - cx, p.y_m - cy);
    lo = std::min(lo, rad);
    hi = std::max(hi, rad);
    mean += rad;
  }
  mean /= static_cast<double>(trail.size());
  Measured("turning circle radius (mean), m", mean);
  Measured("turning circle radius error (min), %", 100.0 * (lo - 1.0));
  Measured("turning circle radius error (max), %", 100.0 * (hi - 1.0));
  EXPECT_NEAR(lo, 1.0, 0.01);
  EXPECT_NEAR(hi, 1.0, 0.01);
}

// ---------------------------------------------------------------------------------------------
// 5a. Braking from top speed at TransDecel
// ---------------------------------------------------------------------------------------------
// From 1.0 m/s (TransVelMax), a zero command: the firmware brakes at TransDecel 0.3 m/s^2 and
// the robot stops in v^2 / (2 a) = 1.667 m (ARCOS data), plus the loop's lag: it keeps its
// speed 1 / K_v - cycle / 2 = 16.9 ms longer, +1.7 cm. It must not pitch: the caster unloads
// only at m g d / (m h + 2 I / R) = 3.2 m/s^2 (CoM 5.7 cm behind the axle and 15.0 cm up, the
// wheels' slowing spin included; g d / h = 3.7 m/s^2 without it), ten times TransDecel.
// Tolerances: the distance within the creep allowance over the braking time (2.5 mm/s x 3.3 s)
// plus a physics step's worth of speed (0.5 mm at the default rate): 9 mm; |pitch| under 0.05 deg
// (the caster keeps 21 of its 23 N; 0.05 deg lifts it by 0.2 mm); no heading change over 0.1 deg
// nor drift sideways over 1 mm (the braking is symmetric). The pitch is derived from the wheels'
// slip and encoders (Rig::PitchRad); the two wheels' estimates agree within 0.01 deg.
TEST_P(ValidationTest, BrakingFromTopSpeedAtTransDecelStopsInVSquaredOverTwoA) {
  const RobotModel model = PioneerModel();
  const Physics ph(model);
  const double v0 = model.firmware.trans_vel_max_mps, a = model.firmware.trans_decel_mps2;
  Measured("CoM behind the axle (whole robot), m", ph.com_behind);
  Measured("CoM height (whole robot), m", ph.com_height);
  Measured("static caster load, N", ph.caster_load);
  Measured("caster unloads at a deceleration, wheels rolling, m/s^2", ph.TipDecelRolling());
  Measured("caster unloads at a deceleration, rigid g d / h, m/s^2", ph.TipDecelRigid());
  EXPECT_GT(ph.TipDecelRolling(), 10.0 * a);

  Rig rig(model, model.firmware);
  rig.Command({v0, 0.0});
  rig.Run(5.0);
  double pitch_cruise = 0.0;
  rig.Run(1.0, [&] { pitch_cruise = std::max(pitch_cruise, std::abs(rig.PitchRad())); });
  ASSERT_NEAR(rig.Twist().v_mps, v0, 0.002);
  const Pose2 start = rig.Pose();
  const double expected = v0 * v0 / (2.0 * a) + v0 * ph.RampLagS();
  double pitch = 0.0, disagree = 0.0, lateral = 0.0, heading = 0.0;
  rig.Command({0.0, 0.0});
  rig.Run(5.0, [&] {
    const Pose2 p = rig.Pose();
    pitch = std::max(pitch, std::abs(rig.PitchRad()));
    disagree = std::max(disagree, rig.PitchDisagreementRad());
    lateral = std::max(lateral, std::abs(-(p.x_m - start.x_m) * std::sin(start.theta_rad) +
                                         (p.y_m - start.y_m) * std::cos(start.theta_rad)));
    heading = std::max(heading, std::abs(std::remainder(p.theta_rad - start.theta_rad, 2 * M_PI)));
  });
  const Pose2 end = rig.Pose();
  const double distance = std::hypot(end.x_m - start.x_m, end.y_m - start.y_m);
  const double tolerance = kCreepAllowMps * v0 / a + v0 * Dt();
  Measured("stopping distance from 1 m/s at TransDecel, m", distance);
  Measured("expected v^2/(2a) + v (1/K_v - cycle/2), m", expected);
  Measured("largest |pitch| cruising at 1 m/s, deg", RadToDeg(pitch_cruise));
  Measured("largest |pitch| braking, deg", RadToDeg(pitch));
  Measured("largest disagreement of the wheels' pitch estimates, deg", RadToDeg(disagree));
  Measured("largest sideways drift braking, m", lateral);
  Measured("largest heading change braking, deg", RadToDeg(heading));
  EXPECT_NEAR(distance, expected, tolerance);
  EXPECT_LT(RadToDeg(pitch), 0.05);
  EXPECT_LT(RadToDeg(pitch_cruise), 0.05);
  EXPECT_LT(RadToDeg(disagree), 0.01);
  EXPECT_LT(lateral, 1e-3);
  EXPECT_LT(RadToDeg(heading), 0.1);
  EXPECT_LT(std::abs(rig.Twist().v_mps), 1e-3);
}

// ---------------------------------------------------------------------------------------------
// 5b. Hard stop from top speed (no deceleration ramp)
// ---------------------------------------------------------------------------------------------
// From 1.0 m/s the set-point drops to zero at once (TransDecel infinite: an E-STOP, or the
// firmware ideal): both velocity loops saturate and the motors brake at the driver's limit,
// G k_t I_max = 4.98 N m each. Their reaction on the chassis, 2 x 4.98 N m nose down, exceeds
// the moment that keeps the chassis on its caster, m g d = 5.0 N m about the wheels' contact
// line, whatever the friction does: first principles say the caster leaves the floor and the
// chassis pitches nose down until the body's front lower edge (0.21 m ahead of the axle, 5 cm
// up) meets the floor, at 14.6 deg. It cannot tip over: the CoM would have to pass above the
// wheels' contact line, at 47 deg. Friction bounds the stop: no contact has more than mu = 0.9
// (the tyres; the caster 0.5, and the body's box, should its nose drag, Bullet's default 0.5),
// so the CoM's momentum m v0 cannot be taken off faster than 0.9 times the normal impulse,
// m (g T + the CoM's vertical velocity at T), T the time the CoM takes to stop.
// Expectations: the brake at the drive's limit (1 %); the caster lifts (pitch > 1 deg); the nose
// reaches the floor (peak pitch at least the nose-touch angle less 0.5 deg) and the pitch goes
// no further than the nose-touch angle plus 3 deg: pivoting on its nose, the robot can only rise
// as far as the nod's energy at the touch lifts it (the chassis's 0.27 kg m^2 about the axle at
// the measured ~1.3 rad/s: 0.24 J, 2.7 mm of CoM rise, about 0.6 deg), 3 deg is five times that;
// the CoM's stop within the friction bound; back on the caster 3 s later (|pitch| < 0.1 deg);
// straight (heading within 1 deg, sideways within 5 mm).
TEST_P(ValidationTest, HardStopFromTopSpeedNodsOntoItsNoseButDoesNotTipOver) {
  const RobotModel model = PioneerModel();
  const Physics ph(model);
  FirmwareLimits estop = model.firmware;
  estop.trans_decel_mps2 = INFINITY;
  Rig rig(model, estop);
  const double v0 = 1.0, mu_max = std::max({model.wheel_friction, model.wheel_lateral_friction,
                                            model.caster_friction});
  rig.Command({v0, 0.0});
  rig.Run(5.0);
  ASSERT_NEAR(rig.Twist().v_mps, v0, 0.002);
  const Pose2 start = rig.Pose();
  const double t0 = rig.t(), hp = ph.com_height - ph.r;  // CoM above the axle
  double pitch_max = 0.0, pitch_max_t = 0.0, torque_min = 0.0, lateral = 0.0, heading = 0.0;
  double travel = 0.0, axle_stop_t = NAN, com_stop_t = NAN, com_vz_at_stop = NAN, decel = 0.0;
  double touch_rate = NAN, last_phi = 0.0;
  std::vector<std::array<double, 3>> com;  // t, along the start's heading, height
  std::vector<double> v_hist;
  const auto w10 = static_cast<std::size_t>(std::lround(0.010 / Dt()));  // steps in 10 ms
  rig.Command({0.0, 0.0});
  rig.Run(3.0, [&] {
    const Pose2 p = rig.Pose();
    const double along = (p.x_m - start.x_m) * std::cos(start.theta_rad) +
                         (p.y_m - start.y_m) * std::sin(start.theta_rad);
    const double phi = rig.PitchRad(), v = rig.Twist().v_mps;
    com.push_back({rig.t() - t0, along - ph.com_behind * std::cos(phi) + hp * std::sin(phi),
                   hp * std::cos(phi) + ph.com_behind * std::sin(phi)});
    v_hist.push_back(v);
    if (v_hist.size() > w10) decel = std::max(decel, (v_hist[v_hist.size() - 1 - w10] - v) / 0.010);
    travel = std::max(travel, along);
    if (std::isnan(axle_stop_t) && v <= 0.0) axle_stop_t = rig.t() - t0;
    if (com.size() > w10 && std::isnan(com_stop_t)) {
      const auto& a = com[com.size() - 1 - w10];
      const auto& b = com.back();
      if (b[1] - a[1] <= 0.0) {  // the CoM's mean velocity over 10 ms reaches zero
        com_stop_t = 0.5 * (a[0] + b[0]);
        com_vz_at_stop = (b[2] - a[2]) / (b[0] - a[0]);
      }
    }
    if (phi > pitch_max) pitch_max = phi, pitch_max_t = rig.t() - t0;
    if (std::isnan(touch_rate) && phi >= ph.NoseTouchPitchRad()) {
      touch_rate = (phi - last_phi) / Dt();
    }
    last_phi = phi;
    const PlantTelemetry tel = rig.Telemetry();
    torque_min = std::min({torque_min, tel.motor_torque_nm[0], tel.motor_torque_nm[1]});
    lateral = std::max(lateral, std::abs(-(p.x_m - start.x_m) * std::sin(start.theta_rad) +
                                         (p.y_m - start.y_m) * std::cos(start.theta_rad)));
    heading = std::max(heading, std::abs(std::remainder(p.theta_rad - start.theta_rad, 2 * M_PI)));
  });
  const Pose2 end = rig.Pose();
  const double rest = (end.x_m - start.x_m) * std::cos(start.theta_rad) +
                      (end.y_m - start.y_m) * std::sin(start.theta_rad);
  const double com_decel = v0 / com_stop_t;
  const double com_decel_bound = mu_max * (kG + com_vz_at_stop / com_stop_t);
  Measured("motors' braking reaction 2 G k_t I_max, N m", 2.0 * ph.max_torque);
  Measured("moment holding the chassis on its caster m g d, N m", ph.mass * kG * ph.com_behind);
  Measured("nose-touch pitch, deg", RadToDeg(ph.NoseTouchPitchRad()));
  Measured("tip-over pitch (CoM above the wheels' contact), deg", RadToDeg(ph.TipOverPitchRad()));
  Measured("hard stop: peak braking motor torque, N m", torque_min);
  Measured("hard stop: peak pitch (nose down), deg", RadToDeg(pitch_max));
  Measured("hard stop: time of the peak pitch, s", pitch_max_t);
  Measured("hard stop: pitch rate as the nose reaches the floor, rad/s", touch_rate);
  Measured("hard stop: pitch 3 s later, deg", RadToDeg(rig.PitchRad()));
  Measured("hard stop: axle's peak deceleration (10 ms), m/s^2", decel);
  Measured("hard stop: axle's time to stop, s", axle_stop_t);
  Measured("hard stop: axle's forward travel, m", travel);
  Measured("hard stop: axle's rest position (after rolling back), m", rest);
  Measured("hard stop: CoM's time to stop, s", com_stop_t);
  Measured("hard stop: CoM's mean deceleration, m/s^2", com_decel);
  Measured("hard stop: friction bound on it mu (g + vz/T), m/s^2", com_decel_bound);
  Measured("hard stop: largest sideways drift, m", lateral);
  Measured("hard stop: largest heading change, deg", RadToDeg(heading));
  EXPECT_GT(2.0 * ph.max_torque, ph.mass * kG * ph.com_behind);  // the premise
  EXPECT_NEAR(torque_min, -ph.max_torque, 0.01 * ph.max_torque);
  EXPECT_GT(RadToDeg(pitch_max), 1.0);
  EXPECT_GT(pitch_max, ph.NoseTouchPitchRad() - DegToRad(0.5));
  EXPECT_LT(pitch_max, ph.NoseTouchPitchRad() + DegToRad(3.0));
  EXPECT_LT(pitch_max, ph.TipOverPitchRad());
  ASSERT_FALSE(std::isnan(com_stop_t));
  EXPECT_LE(com_decel, com_decel_bound);
  EXPECT_LT(RadToDeg(std::abs(rig.PitchRad())), 0.1);
  EXPECT_LT(lateral, 0.005);
  EXPECT_LT(RadToDeg(heading), 1.0);
}

// ---------------------------------------------------------------------------------------------
// 6. Lateral push below and above the friction limit
// ---------------------------------------------------------------------------------------------
// The wheels hold a sideways push up to their friction on their share of the weight,
// mu m g (1 - d / L) = 0.9 x 65.1 N = 58.6 N (the caster, 0.216 m behind the axle, carries
// 23.2 N and, a ball rolling every way, holds nothing sideways; mu m g on the whole weight would
// be 79 N). Below: 25 N and 80 % of the limit for 0.5 s at floor level under the axle, at rest
// and (25 N) driving at 0.3 m/s: no slide. Above, for 0.2 s: the wheels slide, and the CoM's
// sideways momentum after the push gives the friction that acted, f = F - m v / T, to set
// against mu N_w.
//  - Aimed at the point where the push has no moment about the CoM together with the wheels'
//    friction (x = -d (F - f) / F behind the axle, z = h (1 - f / F) up), the slide is a pure
//    translation: 125 % of the limit at rest, 150 N at rest and driving at 0.3 m/s. Expected
//    f = mu N_w.
//  - At floor level under the axle (125 % of the limit), the natural push: the CoM is 5.7 cm
//    behind the line the push and the friction act on, so the slide yaws the robot (about
//    2.6 rad/s^2); the slip at the wheels then turns, and a Coulomb friction cone can only give
//    less than mu N_w sideways: expected f <= mu N_w. (Past mu N_w + N_w b / h = 130 N such a
//    push would also lift the inner wheel, which is why 150 N is aimed.)
// Tolerances: below, under 1 mm of displacement and 0.1 deg of heading (static friction holds
// exactly: the rest test of docs/bullet.md measures micrometres); above, f within 2 % of
// mu N_w in the pure slide (mu to +-0.02, or the CoM to +-3 mm along the caster's 0.216 m; on
// MuJoCo 10 % at 150 N, whose slide is uneven: below); in the yawing slide, f at most 3 %
// above mu N_w on Bullet (its friction pyramid) and at most 0.5 % on MuJoCo (a Coulomb cone).
TEST_P(ValidationTest, LateralPushHoldsBelowTheFrictionLimitAndSlidesAbove) {
  const RobotModel model = PioneerModel();
  const Physics ph(model);
  const double limit = ph.LateralFrictionLimitN();
  Measured("lateral friction limit mu m g (1 - d/L), N", limit);
  Measured("mu m g on the whole weight, N", model.wheel_lateral_friction * ph.mass * kG);
  Measured("push at floor level that lifts a wheel, N", ph.LateralRollThresholdN());

  auto push = [](double force, double start, double duration, double x, double z) {
    return testing::Disturbance(
        fmt::format("{{type: force, profile: pulse, start_s: {}, duration_s: {}, force_n: [0, {}, "
                    "0], point_m: [{}, 0, {}]}}",
                    start, duration, force, x, z));
  };
  // how long the force acts: the robot's window test on t = k dt, [start, start + duration)
  auto acting_s = [](double start, double duration) {
    long n = 0;
    for (long k = 0; k < 100000; ++k) {
      const double t = static_cast<double>(k) * Dt();
      if (t >= start && t < start + duration) ++n;
    }
    return static_cast<double>(n) * Dt();
  };
  auto name_of = [](double f, double v, const char* where) {
    return std::to_string(static_cast<int>(std::lround(f))) + " N " + where + ", " +
           (v > 0.0 ? "driving at 0.3 m/s" : "at rest");
  };

  struct Case {
    double force, v;
  };
  for (const Case c : {Case{25.0, 0.0}, Case{0.8 * limit, 0.0}, Case{25.0, 0.3}}) {
    const double start = c.v > 0.0 ? 2.0 : 0.5;
    Rig rig(model, model.firmware, {push(c.force, start, 0.5, 0.0, 0.0)});
    rig.Command({c.v, 0.0});
    rig.Run(start - 0.1);
    const Pose2 p0 = rig.Pose();
    double side = 0.0, turn = 0.0;
    rig.Run(1.0, [&] {
      const Pose2 p = rig.Pose();
      side = std::max(side, std::abs(p.y_m - p0.y_m));
      turn = std::max(turn, std::abs(p.theta_rad - p0.theta_rad));
    });
    const std::string name = name_of(c.force, c.v, "under the axle");
    Measured("sideways displacement, " + name + ", m", side);
    Measured("heading change, " + name + ", deg", RadToDeg(turn));
    EXPECT_LT(side, 1e-3) << name;
    EXPECT_LT(RadToDeg(turn), 0.1) << name;
  }

  struct Slide {
    double force, v;
    bool aimed;  // at the moment-free point; else at floor level under the axle
  };
  for (const Slide c : {Slide{1.25 * limit, 0.0, true}, Slide{150.0, 0.0, true},
                        Slide{150.0, 0.3, true}, Slide{1.25 * limit, 0.0, false}}) {
    const double start = c.v > 0.0 ? 2.0 : 0.5, duration = 0.2;
    const double x = c.aimed ? -ph.com_behind * (c.force - limit) / c.force : 0.0;
    const double z = c.aimed ? ph.com_height * (1.0 - limit / c.force) : 0.0;
    Rig rig(model, model.firmware, {push(c.force, start, duration, x, z)});
    rig.Command({c.v, 0.0});
    rig.Run(start - 0.1);
    double vy = 0.0, turn = 0.0;
    std::array<double, 2> prev = rig.Com();
    const double theta0 = rig.Pose().theta_rad;
    rig.Run(0.1 + duration, [&] {  // to the push's end: the CoM's sideways velocity peaks there
      const std::array<double, 2> now = rig.Com();
      vy = std::max(vy, (now[1] - prev[1]) / Dt());
      prev = now;
      turn = std::max(turn, std::abs(rig.Pose().theta_rad - theta0));
    });
    const double T = acting_s(start, duration);
    const double friction = c.force - ph.mass * vy / T;
    const std::string name =
        name_of(c.force, c.v, c.aimed ? "at the moment-free point" : "under the axle");
    Measured("slide velocity after 0.2 s, " + name + ", m/s", vy);
    Measured("expected (F - mu N_w) T / m, " + name + ", m/s", (c.force - limit) * T / ph.mass);
    Measured("friction that acted, " + name + ", N", friction);
    Measured("friction over mu N_w - 1, " + name + ", %", 100.0 * (friction / limit - 1.0));
    Measured("heading change during the push, " + name + ", deg", RadToDeg(turn));
    if (c.aimed && OnMujoco() && c.force > 100.0) {
      // MuJoCo's slide under 150 N (2.6 times the limit) is uneven: the friction its momentum
      // gives is +0.05 % at 1 kHz, +2.8 % and +6.1 % at 2 kHz, -3.2 % and -0.7 % at 4 kHz,
      // +5.1 % and +4.2 % at 8 kHz (at rest and driving), where Bullet's stays at 1.2 %; a
      // mean over the push's last 10 ms or a fit over its second half spreads as much, so it
      // is the soft contact's slide itself, not the measurement. Held to 10 %: a friction on
      // the whole weight would be 36 % above
      EXPECT_NEAR(friction, limit, 0.10 * limit) << name;
    } else if (c.aimed) {
      EXPECT_NEAR(friction, limit, 0.02 * limit) << name;
    } else if (OnMujoco()) {
      // MuJoCo's elliptic cone is Coulomb's: at most mu N_w (0.5 % for the soft contact's load
      // transfer), and less once the slide yaws, since part of the tyres' friction then turns
      // the robot instead of holding it; measured -3.8 % (docs/validation.md)
      EXPECT_LE(friction, 1.005 * limit) << name;
      EXPECT_GE(friction, 0.9 * limit) << name;
    } else {
      // a Coulomb cone gives at most mu N_w; Bullet clamps its two friction directions one by
      // one (a pyramid), which lets a yawing slide take up to sqrt(2) mu N_w. Measured +2.06 %:
      // a known artefact of the engine (docs/validation.md), pinned here so that it cannot grow
      // unseen
      EXPECT_LE(friction, 1.03 * limit) << name;
      EXPECT_GE(friction, 0.97 * limit) << name;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// 7. Wheel slip at start-up
// ---------------------------------------------------------------------------------------------
// Under the firmware's ramp (0.3 m/s^2 to 1 m/s) a wheel transmits m a / 2 plus its spin-up,
// 1.7 N, against mu N = 29 N: the tyres stick; the tread may only creep (kCreepAllowMps). The
// slip ratio is that creep over the speed, so it is meaningless near standstill (the telemetry
// divides by at least 1 mm/s): the check is on the creep, and on the ratio once the speed has
// passed 0.25 m/s (where the allowance is 1 %). Without the firmware, a step to 1 m/s (from rest
// and from 0.5 m/s) saturates the loops; rolling would take 20-40 N a wheel, but the motors'
// reaction presses the chassis onto its caster and unloads the wheels: they spin up and slide.
// First principles (Physics::SlidingTractionN): F = mu m g (1 - d/L) / (1 + mu h / L) = 36 N, so
// the robot accelerates at F / m = 4.0 m/s^2 while the wheels spin at the speed where the
// saturated drive's net torque is F R / 2 (0.76 m/s at the tread); then they grip.
// Tolerances: the ramp's creep under kCreepAllowMps and its slip ratio under 1 % above
// 0.25 m/s; the step: the wheels slide (peak slip ratio over 5 %, five times the ramp's bound)
// and the peak stays under (tread - start) / tread plus 1 % (the most a tread spinning at the
// sliding speed can slip over a robot that has not yet moved); the
// sliding acceleration and tread speed within 5 % of the prediction (it neglects the caster's
// rolling inertia and the chassis's small pitch on its caster).
TEST_P(ValidationTest, WheelSlipAtStartUpIsSmallUnderTheRampAndLargeOnAStep) {
  const RobotModel model = PioneerModel();
  const Physics ph(model);
  const double a_ramp = model.firmware.trans_accel_mps2;
  Measured("traction needed per wheel under the ramp, N",
           0.5 * ph.mass * a_ramp + ph.wheel_axial * a_ramp / (ph.r * ph.r));
  Measured("friction available per wheel at rest mu N_w / 2, N",
           0.5 * model.wheel_friction * ph.wheels_load);

  auto peak_slip = [](const PlantTelemetry& t) {
    return std::max(std::abs(t.slip_ratio[0]), std::abs(t.slip_ratio[1]));
  };
  {
    Rig rig(model, model.firmware);
    rig.Command({1.0, 0.0});
    double peak = 0.0, peak_moving = 0.0, creep = 0.0, peak_t = 0.0;
    rig.Run(4.0, [&] {
      const double slip = peak_slip(rig.Telemetry());
      if (slip > peak) peak = slip, peak_t = rig.t();
      if (rig.Twist().v_mps > 0.25) peak_moving = std::max(peak_moving, slip);
      for (double s : rig.Tread()) creep = std::max(creep, std::abs(s - rig.Twist().v_mps));
    });
    Measured("ramp 0 -> 1 m/s: largest creep of a tread over the floor, m/s", creep);
    Measured("ramp 0 -> 1 m/s: peak slip ratio above 0.25 m/s", peak_moving);
    Measured("ramp 0 -> 1 m/s: peak slip ratio anywhere (speeds under 1 mm/s)", peak);
    Measured("ramp 0 -> 1 m/s: time of that peak, s", peak_t);
    EXPECT_LT(creep, kCreepAllowMps);
    EXPECT_LT(peak_moving, 0.01);
  }

  const double a_pred = ph.SlidingTractionN() / ph.mass;
  const double tread_pred = ph.SlidingWheelSpeed() * ph.r;
  Measured("predicted sliding traction, N", ph.SlidingTractionN());
  Measured("predicted sliding acceleration, m/s^2", a_pred);
  Measured("predicted tread speed while sliding, m/s", tread_pred);
  for (const double from : {0.0, 0.5}) {
    Rig rig(model, std::nullopt);
    if (from > 0.0) {
      rig.Command({from, 0.0});
      rig.Run(3.0);
      ASSERT_NEAR(rig.Twist().v_mps, from, 0.002);
    }
    rig.Command({1.0, 0.0});
    const double t0 = rig.t();
    // the slide's middle: from 40 % to 90 % of the way to the sliding tread speed
    const double v_lo = from + 0.4 * (tread_pred - from), v_hi = from + 0.9 * (tread_pred - from);
    double peak = 0.0, t_lo = NAN, t_hi = NAN, t_done = NAN, tread_sum = 0.0;
    long n = 0;
    rig.Run(1.5, [&] {
      peak = std::max(peak, peak_slip(rig.Telemetry()));
      const double v = rig.Twist().v_mps;
      if (std::isnan(t_lo) && v >= v_lo) t_lo = rig.t();
      if (std::isnan(t_hi) && v >= v_hi) t_hi = rig.t();
      if (!std::isnan(t_lo) && std::isnan(t_hi)) tread_sum += rig.TreadV(), ++n;
      if (std::isnan(t_done) && v >= 0.99) t_done = rig.t() - t0;
    });
    ASSERT_FALSE(std::isnan(t_hi));
    const double a = (v_hi - v_lo) / (t_hi - t_lo), tread = tread_sum / static_cast<double>(n);
    const double slip_bound = (tread_pred - from) / tread_pred;
    const std::string name = from > 0.0 ? "step 0.5 -> 1 m/s" : "step 0 -> 1 m/s";
    Measured(name + ": peak slip ratio", peak);
    Measured(name + ": slip bound (tread - start) / tread", slip_bound);
    Measured(name + ": sliding acceleration, m/s^2", a);
    Measured(name + ": tread speed while sliding, m/s", tread);
    Measured(name + ": time to 0.99 m/s, s", t_done);
    EXPECT_GT(peak, 0.05) << name;
    EXPECT_LT(peak, slip_bound + 0.01) << name;
    EXPECT_NEAR(a, a_pred, 0.05 * a_pred) << name;
    // MuJoCo's treads turn 4-7 % slower than the rigid-contact prediction while they slide
    // (its acceleration, and so the traction, is within 5 %): not explained (docs/validation.md);
    // held at 8 % there so that it cannot grow unseen
    EXPECT_NEAR(tread, tread_pred, (OnMujoco() ? 0.08 : 0.05) * tread_pred) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(Engines, ValidationTest, ::testing::ValuesIn(testing::Engines()),
                         testing::EngineName);

}  // namespace
}  // namespace twistbench
