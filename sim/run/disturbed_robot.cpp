#include "sim/run/disturbed_robot.hpp"

#include <cmath>

#include "sim/disturbances/disturbance_kind.hpp"
#include "sim/scenario/random_stream.hpp"

namespace twistbench {

DisturbedRobot::DisturbedRobot(RobotHardware& robot, SimulatedPlant& plant,
                               std::vector<DisturbanceSpec> specs, const DriveGeometry& geometry,
                               double period_s, double dt_s, std::uint64_t seed)
    : robot_(robot), plant_(plant), geometry_(geometry), period_s_(period_s), dt_s_(dt_s) {
  for (DisturbanceSpec& spec : specs) {
    if (IsPhysicsOnly(spec.type) || IsNoOp(spec)) continue;
    const DisturbanceKind& kind = KindOf(spec.type);
    has_velocity_input_ = has_velocity_input_ || kind.twist != nullptr;
    entries_.push_back(Entry{spec, &kind, std::mt19937_64(StreamSeed(seed, spec.stream))});
  }
}

HalStatus DisturbedRobot::Forward() {
  WheelSpeeds out = held_;
  if (has_velocity_input_) {
    // the velocity inputs on the commanded v and w, while in their windows
    const double t = Now();
    Twist2 twist = TwistFromWheelSpeeds(held_, geometry_);
    for (const Entry& e : entries_) {
      if (e.kind->twist != nullptr && e.spec.InWindow(t)) e.kind->twist(e.spec, t, twist);
    }
    out = WheelSpeedsFromTwist(twist, geometry_);
  }
  return robot_.Write(Now(), out);
}

void DisturbedRobot::Step(double dt_s) {
  // commands whose delay has run out reach the robot
  bool changed = false;
  while (!queue_.empty() && queue_.front().release_s <= Now() + 1e-12) {
    held_ = queue_.front().command;
    queue_.pop_front();
    changed = true;
  }
  if (changed || has_velocity_input_) Forward();

  // the gyro's extra bias and drift, integrated as the gyro integrates
  const double t = Now();
  for (const Entry& e : entries_) {
    if (e.kind->gyro_angle != nullptr && e.spec.InWindow(t)) {
      gyro_extra_rad_ += e.kind->gyro_angle(e.spec, t, dt_s);
    }
  }
  plant_.Step(dt_s);
  ++steps_;
}

HalStatus DisturbedRobot::DoRead(double t_s, SensorState& s) {
  const HalStatus status = robot_.Read(t_s, s);
  if (!status.ok || entries_.empty()) return status;
  // encoder slip and odometry noise: each wheel's rotation since the last read counted by a
  // factor (a random one for odometry noise, so that the error grows with distance)
  for (int i = 0; i < 2; ++i) {
    const double delta =
        has_read_ ? static_cast<double>(s.encoder_ticks[i] - last_in_ticks_[i]) : 0.0;
    if (!has_read_) counted_ticks_[i] = static_cast<double>(s.encoder_ticks[i]);
    double kept = 1.0;
    for (Entry& e : entries_) {
      if (e.kind->count_factor == nullptr || !e.spec.InWindow(t_s) || !Selects(e.spec.wheel, i)) {
        continue;
      }
      kept *= e.kind->count_factor(e.spec, e.rng);
    }
    counted_ticks_[i] += delta * kept;
    last_in_ticks_[i] = s.encoder_ticks[i];
  }
  has_read_ = true;
  // encoder noise on the reading (it does not accumulate), gyro bias and drift
  std::array<double, 2> ticks = counted_ticks_;
  for (Entry& e : entries_) {
    if (e.kind->reading != nullptr && e.spec.InWindow(t_s)) {
      e.kind->reading(e.spec, t_s, e.rng, ticks, s.gyro_z_radps);
    }
  }
  for (int i = 0; i < 2; ++i) s.encoder_ticks[i] = static_cast<std::int64_t>(std::floor(ticks[i]));
  s.gyro_angle_rad += gyro_extra_rad_;
  return status;
}

HalStatus DisturbedRobot::DoWrite(double t_s, const WheelSpeeds& command) {
  // every entry in its window draws, whatever the others drew (each its own stream); then a
  // dropped command never arrives and a delayed one waits in the queue
  CommandFate fate;
  for (Entry& e : entries_) {
    if (e.kind->command != nullptr && e.spec.InWindow(t_s)) {
      e.kind->command(e.spec, period_s_, e.rng, fate);
    }
  }
  if (fate.dropped) return HalStatus::Ok();
  const double delay_s = fate.delay_s;
  if (delay_s <= 0.0 && queue_.empty()) {
    held_ = command;
    return Forward();
  }
  // releases stay in order: a command never overtakes an earlier one
  const double release = std::max(t_s + delay_s, queue_.empty() ? 0.0 : queue_.back().release_s);
  queue_.push_back(Pending{release, command});
  return HalStatus::Ok();
}

}  // namespace twistbench
