// `twistbench bench --benchmark_filter=BulletRig`: the same minimal Pioneer-like rig built with
// btRigidBody + constraints and with btMultiBody, timed per step and measured for accuracy.
// The decision and the measured table are in docs/bullet_choice.md.
#include <benchmark/benchmark.h>

// bullet's headers come in through -isystem; the guard keeps them quiet if that ever changes
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "sim/bullet/bullet_headers.hpp"

namespace {

// rig geometry and masses (models/pioneer3dx.yaml, docs/bullet_choice.md); z up, x forward
constexpr double kDt_s = 1e-3;         // fixed physics step
constexpr int kSolverIterations = 20;  // same for both worlds
constexpr double kGravity_mps2 = 9.81;
constexpr double kChassisMass_kg = 8.0;
constexpr double kChassisLength_m = 0.45;  // box x
constexpr double kChassisWidth_m = 0.38;   // box y
constexpr double kChassisHeight_m = 0.20;  // box z
constexpr double kComBehindAxle_m = 0.06;
constexpr double kComHeight_m = 0.16;
constexpr double kWheelMass_kg = 0.5;
constexpr double kWheelRadius_m = 0.0975;
constexpr double kWheelWidth_m = 0.045;
constexpr double kTrack_m = 0.33;
constexpr double kCasterMass_kg = 0.2;  // assumption: a small wheel and fork
constexpr double kCasterRadius_m = 0.0375;
constexpr double kCasterBehindAxle_m = 0.19;
constexpr double kWheelFriction = 0.9;  // bullet multiplies the two bodies' values
constexpr double kCasterFriction = 0.1;
constexpr double kGroundFriction = 1.0;
constexpr double kWheelMargin_m = 0.002;    // bullet's 0.04 default is wider than the wheel
constexpr double kMaxWheelTorque_nm = 5.0;  // p2os Gazebo plugin
constexpr double kPiKp = 2.0;               // N m per rad/s of wheel speed error
constexpr double kPiKi = 20.0;              // N m per rad of integrated error

// frames: C chassis com frame, W world; the axle centre and the caster centre in C
const btVector3 kP_CAxle(kComBehindAxle_m, 0.0, kWheelRadius_m - kComHeight_m);
const btVector3 kP_CCaster(kComBehindAxle_m - kCasterBehindAxle_m, 0.0,
                           kCasterRadius_m - kComHeight_m);

enum class RigKind { kRigid, kMultiBody };

/// The wheel's collision shape: the 0.045 m wide cylinder, or a sphere of the wheel's radius
/// (one contact point under the wheel centre; mass and inertia stay the cylinder's).
enum class WheelShape { kCylinder, kSphere };

std::unique_ptr<btCollisionShape> MakeWheelShape(WheelShape shape) {
  if (shape == WheelShape::kSphere) return std::make_unique<btSphereShape>(kWheelRadius_m);
  auto cylinder = std::make_unique<btCylinderShape>(
      btVector3(kWheelRadius_m, kWheelWidth_m / 2, kWheelRadius_m));
  cylinder->setMargin(kWheelMargin_m);
  return cylinder;
}

/// Wheel index 0 is the left wheel (+y), 1 the right wheel (-y).
btVector3 WheelPivotInChassis(int wheel) {
  const double side = wheel == 0 ? 1.0 : -1.0;
  return kP_CAxle + btVector3(0.0, side * kTrack_m / 2.0, 0.0);
}

btVector3 ChassisInertia() {
  const double x = kChassisLength_m, y = kChassisWidth_m, z = kChassisHeight_m;
  return btVector3(kChassisMass_kg * (y * y + z * z) / 12.0,
                   kChassisMass_kg * (x * x + z * z) / 12.0,
                   kChassisMass_kg * (x * x + y * y) / 12.0);
}

// solid cylinder about its own y axis
btVector3 WheelInertia() {
  const double r = kWheelRadius_m, h = kWheelWidth_m;
  const double across = kWheelMass_kg * (3.0 * r * r + h * h) / 12.0;
  return btVector3(across, kWheelMass_kg * r * r / 2.0, across);
}

btVector3 CasterInertia() {
  const double i = 0.4 * kCasterMass_kg * kCasterRadius_m * kCasterRadius_m;
  return btVector3(i, i, i);
}

// the chassis pose at rest on level ground, axle above the origin
btTransform InitialChassisPose() {
  return btTransform(btQuaternion::getIdentity(), btVector3(-kComBehindAxle_m, 0.0, kComHeight_m));
}

// the angle between two unit vectors, accurate near zero
double AngleBetween(const btVector3& a, const btVector3& b) {
  return std::atan2(a.cross(b).length(), a.dot(b));
}

double WrapPi(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

/// Largest joint violation seen: wheel centre to its axle point, wheel axis to chassis y, and
/// caster centre to its pivot.
struct JointError {
  double wheel_pos_m = 0.0;
  double wheel_axis_rad = 0.0;
  double caster_pos_m = 0.0;
};

void KeepMax(JointError& acc, const JointError& e) {
  acc.wheel_pos_m = std::max(acc.wheel_pos_m, e.wheel_pos_m);
  acc.wheel_axis_rad = std::max(acc.wheel_axis_rad, e.wheel_axis_rad);
  acc.caster_pos_m = std::max(acc.caster_pos_m, e.caster_pos_m);
}

// joint error from the world poses of chassis, wheels and caster
JointError MeasureJointError(const btTransform& X_WC, const std::array<btTransform, 2>& X_WWheel,
                             const btTransform& X_WCaster) {
  JointError e;
  const btVector3 y_C = X_WC.getBasis().getColumn(1);
  for (int i = 0; i < 2; ++i) {
    const btVector3 axle_W = X_WC * WheelPivotInChassis(i);
    e.wheel_pos_m = std::max(e.wheel_pos_m, (axle_W - X_WWheel[i].getOrigin()).length());
    e.wheel_axis_rad =
        std::max(e.wheel_axis_rad, AngleBetween(y_C, X_WWheel[i].getBasis().getColumn(1)));
  }
  e.caster_pos_m = (X_WC * kP_CCaster - X_WCaster.getOrigin()).length();
  return e;
}

/// The rig as the benchmark sees it: wheel joint speed in, wheel torque out, poses for metrics.
class Rig {
 public:
  virtual ~Rig() = default;
  /// Wheel speed relative to the chassis about the axle (+y), rad/s.
  virtual double WheelSpeed(int wheel) const = 0;
  /// Unwrapped wheel angle relative to the chassis, rad (what an encoder reads).
  virtual double WheelAngle(int wheel) const = 0;
  /// Torque from the motor on the wheel (and its reaction on the chassis) for the next step, N m.
  virtual void SetWheelTorque(int wheel, double torque_nm) = 0;
  virtual void Step() = 0;
  virtual btTransform ChassisPose() const = 0;
  virtual JointError CurrentJointError() const = 0;
};

// (a) btRigidBody chassis, wheels on btHingeConstraint, caster sphere on btPoint2PointConstraint
class RigidRig final : public Rig {
 public:
  explicit RigidRig(WheelShape wheel_shape) {
    config_ = std::make_unique<btDefaultCollisionConfiguration>();
    dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
    broadphase_ = std::make_unique<btDbvtBroadphase>();
    solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
    world_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                       solver_.get(), config_.get());
    world_->setGravity(btVector3(0, 0, -kGravity_mps2));
    world_->getSolverInfo().m_numIterations = kSolverIterations;

    // shapes
    ground_shape_ = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0);
    chassis_shape_ = std::make_unique<btBoxShape>(
        btVector3(kChassisLength_m / 2, kChassisWidth_m / 2, kChassisHeight_m / 2));
    wheel_shape_ = MakeWheelShape(wheel_shape);
    caster_shape_ = std::make_unique<btSphereShape>(kCasterRadius_m);

    // bodies
    const btTransform X_WC = InitialChassisPose();
    ground_ = MakeBody(0.0, btVector3(0, 0, 0), ground_shape_.get(), btTransform::getIdentity(),
                       kGroundFriction);
    chassis_ = MakeBody(kChassisMass_kg, ChassisInertia(), chassis_shape_.get(), X_WC, 0.5);
    for (int i = 0; i < 2; ++i) {
      wheels_[i] = MakeBody(kWheelMass_kg, WheelInertia(), wheel_shape_.get(),
                            btTransform(btQuaternion::getIdentity(), X_WC * WheelPivotInChassis(i)),
                            kWheelFriction);
    }
    caster_ =
        MakeBody(kCasterMass_kg, CasterInertia(), caster_shape_.get(),
                 btTransform(btQuaternion::getIdentity(), X_WC * kP_CCaster), kCasterFriction);

    // joints; linked bodies do not collide (the wheels overlap the chassis box)
    for (int i = 0; i < 2; ++i) {
      hinges_[i] = std::make_unique<btHingeConstraint>(*chassis_, *wheels_[i],
                                                       WheelPivotInChassis(i), btVector3(0, 0, 0),
                                                       btVector3(0, 1, 0), btVector3(0, 1, 0));
      world_->addConstraint(hinges_[i].get(), true);
    }
    ball_ = std::make_unique<btPoint2PointConstraint>(*chassis_, *caster_, kP_CCaster,
                                                      btVector3(0, 0, 0));
    world_->addConstraint(ball_.get(), true);
    for (int i = 0; i < 2; ++i) last_hinge_angle_[i] = hinges_[i]->getHingeAngle();
  }

  ~RigidRig() override {
    // constraints, then bodies, then the world and what it uses
    world_->removeConstraint(ball_.get());
    for (auto& h : hinges_) world_->removeConstraint(h.get());
    for (btRigidBody* b :
         {caster_.get(), wheels_[1].get(), wheels_[0].get(), chassis_.get(), ground_.get()}) {
      world_->removeRigidBody(b);
    }
    ball_.reset();
    for (auto& h : hinges_) h.reset();
    caster_.reset();
    for (auto& w : wheels_) w.reset();
    chassis_.reset();
    ground_.reset();
    world_.reset();
  }

  double WheelSpeed(int wheel) const override {
    const btVector3 axis_W = chassis_->getWorldTransform().getBasis().getColumn(1);
    return (wheels_[wheel]->getAngularVelocity() - chassis_->getAngularVelocity()).dot(axis_W);
  }

  double WheelAngle(int wheel) const override { return wheel_angle_[wheel]; }

  void SetWheelTorque(int wheel, double torque_nm) override {
    const btVector3 t_W = chassis_->getWorldTransform().getBasis().getColumn(1) * torque_nm;
    wheels_[wheel]->applyTorque(t_W);
    chassis_->applyTorque(-t_W);
  }

  void Step() override {
    world_->stepSimulation(kDt_s, 0);
    // getHingeAngle() is wrapped to [-pi, pi] and, with useReferenceFrameA false, is minus the
    // wheel's rotation about +y: unwrap it and flip the sign for the encoder
    for (int i = 0; i < 2; ++i) {
      const double a = hinges_[i]->getHingeAngle();
      wheel_angle_[i] -= WrapPi(a - last_hinge_angle_[i]);
      last_hinge_angle_[i] = a;
    }
  }

  btTransform ChassisPose() const override { return chassis_->getWorldTransform(); }

  JointError CurrentJointError() const override {
    return MeasureJointError(chassis_->getWorldTransform(),
                             {wheels_[0]->getWorldTransform(), wheels_[1]->getWorldTransform()},
                             caster_->getWorldTransform());
  }

 private:
  std::unique_ptr<btRigidBody> MakeBody(double mass_kg, const btVector3& inertia,
                                        btCollisionShape* shape, const btTransform& X_WB,
                                        double friction) {
    btRigidBody::btRigidBodyConstructionInfo info(mass_kg, nullptr, shape, inertia);
    info.m_friction = friction;
    info.m_startWorldTransform = X_WB;
    auto body = std::make_unique<btRigidBody>(info);
    body->setActivationState(DISABLE_DEACTIVATION);
    world_->addRigidBody(body.get());
    return body;
  }

  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  std::unique_ptr<btStaticPlaneShape> ground_shape_;
  std::unique_ptr<btBoxShape> chassis_shape_;
  std::unique_ptr<btCollisionShape> wheel_shape_;
  std::unique_ptr<btSphereShape> caster_shape_;
  std::unique_ptr<btRigidBody> ground_;
  std::unique_ptr<btRigidBody> chassis_;
  std::array<std::unique_ptr<btRigidBody>, 2> wheels_;
  std::unique_ptr<btRigidBody> caster_;
  std::array<std::unique_ptr<btHingeConstraint>, 2> hinges_;
  std::unique_ptr<btPoint2PointConstraint> ball_;
  std::array<double, 2> wheel_angle_{};       // unwrapped, rad
  std::array<double, 2> last_hinge_angle_{};  // as bullet returns it, rad
};

// (b) btMultiBody: chassis base, two revolute wheel links, the caster sphere as a spherical link
class MultiBodyRig final : public Rig {
 public:
  explicit MultiBodyRig(WheelShape wheel_shape) {
    config_ = std::make_unique<btDefaultCollisionConfiguration>();
    dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
    broadphase_ = std::make_unique<btDbvtBroadphase>();
    solver_ = std::make_unique<btMultiBodyConstraintSolver>();
    world_ = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                        solver_.get(), config_.get());
    world_->setGravity(btVector3(0, 0, -kGravity_mps2));
    world_->getSolverInfo().m_numIterations = kSolverIterations;

    // shapes, the same as the rigid rig's
    ground_shape_ = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0);
    chassis_shape_ = std::make_unique<btBoxShape>(
        btVector3(kChassisLength_m / 2, kChassisWidth_m / 2, kChassisHeight_m / 2));
    wheel_shape_ = MakeWheelShape(wheel_shape);
    caster_shape_ = std::make_unique<btSphereShape>(kCasterRadius_m);

    // the static ground is an ordinary rigid body
    btRigidBody::btRigidBodyConstructionInfo ground_info(0.0, nullptr, ground_shape_.get());
    ground_info.m_friction = kGroundFriction;
    ground_ = std::make_unique<btRigidBody>(ground_info);
    world_->addRigidBody(ground_.get());

    // the tree: links 0, 1 wheels (revolute about y), link 2 caster (spherical at its centre)
    body_ = std::make_unique<btMultiBody>(3, kChassisMass_kg, ChassisInertia(), false, false);
    for (int i = 0; i < 2; ++i) {
      body_->setupRevolute(i, kWheelMass_kg, WheelInertia(), -1, btQuaternion::getIdentity(),
                           btVector3(0, 1, 0), WheelPivotInChassis(i), btVector3(0, 0, 0), true);
    }
    body_->setupSpherical(2, kCasterMass_kg, CasterInertia(), -1, btQuaternion::getIdentity(),
                          kP_CCaster, btVector3(0, 0, 0), true);
    body_->finalizeMultiDof();
    const btTransform X_WC = InitialChassisPose();
    body_->setBaseWorldTransform(X_WC);
    // bullet's multibody defaults are 0.04 linear and angular damping; the rigid rig has none
    body_->setLinearDamping(0.0);
    body_->setAngularDamping(0.0);
    body_->setHasSelfCollision(false);
    body_->setCanSleep(false);
    world_->addMultiBody(body_.get());

    // one collider per link, placed at the q = 0 pose
    base_collider_ = MakeCollider(-1, chassis_shape_.get(), X_WC, 0.5);
    body_->setBaseCollider(base_collider_.get());
    for (int i = 0; i < 2; ++i) {
      link_colliders_[i] = MakeCollider(
          i, wheel_shape_.get(),
          btTransform(btQuaternion::getIdentity(), X_WC * WheelPivotInChassis(i)), kWheelFriction);
      body_->getLink(i).m_collider = link_colliders_[i].get();
    }
    link_colliders_[2] =
        MakeCollider(2, caster_shape_.get(),
                     btTransform(btQuaternion::getIdentity(), X_WC * kP_CCaster), kCasterFriction);
    body_->getLink(2).m_collider = link_colliders_[2].get();
  }

  ~MultiBodyRig() override {
    // colliders and the multibody, then the world and what it uses
    for (auto& c : link_colliders_) world_->removeCollisionObject(c.get());
    world_->removeCollisionObject(base_collider_.get());
    world_->removeMultiBody(body_.get());
    world_->removeRigidBody(ground_.get());
    for (auto& c : link_colliders_) c.reset();
    base_collider_.reset();
    body_.reset();
    ground_.reset();
    world_.reset();
  }

  double WheelSpeed(int wheel) const override { return body_->getJointVel(wheel); }

  double WheelAngle(int wheel) const override { return body_->getJointPos(wheel); }

  void SetWheelTorque(int wheel, double torque_nm) override {
    body_->addJointTorque(wheel, torque_nm);
  }

  void Step() override { world_->stepSimulation(kDt_s, 0); }

  btTransform ChassisPose() const override { return body_->getBaseWorldTransform(); }

  // from the colliders' poses, which bullet derives from the joint coordinates
  JointError CurrentJointError() const override {
    return MeasureJointError(
        body_->getBaseWorldTransform(),
        {link_colliders_[0]->getWorldTransform(), link_colliders_[1]->getWorldTransform()},
        link_colliders_[2]->getWorldTransform());
  }

 private:
  std::unique_ptr<btMultiBodyLinkCollider> MakeCollider(int link, btCollisionShape* shape,
                                                        const btTransform& X_WL, double friction) {
    auto c = std::make_unique<btMultiBodyLinkCollider>(body_.get(), link);
    c->setCollisionShape(shape);
    c->setWorldTransform(X_WL);
    c->setFriction(friction);
    c->setActivationState(DISABLE_DEACTIVATION);
    world_->addCollisionObject(c.get(), btBroadphaseProxy::DefaultFilter,
                               btBroadphaseProxy::AllFilter);
    return c;
  }

  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
  std::unique_ptr<btStaticPlaneShape> ground_shape_;
  std::unique_ptr<btBoxShape> chassis_shape_;
  std::unique_ptr<btCollisionShape> wheel_shape_;
  std::unique_ptr<btSphereShape> caster_shape_;
  std::unique_ptr<btRigidBody> ground_;
  std::unique_ptr<btMultiBody> body_;
  std::unique_ptr<btMultiBodyLinkCollider> base_collider_;
  std::array<std::unique_ptr<btMultiBodyLinkCollider>, 3> link_colliders_;
};

std::unique_ptr<Rig> MakeRig(RigKind kind, WheelShape wheel_shape) {
  if (kind == RigKind::kRigid) return std::make_unique<RigidRig>(wheel_shape);
  return std::make_unique<MultiBodyRig>(wheel_shape);
}

/// PI loop on one wheel's joint speed, saturated at the motor torque limit, with clamping
/// anti-windup.
class WheelPi {
 public:
  double Update(double target_radps, double measured_radps) {
    const double error = target_radps - measured_radps;
    const double candidate = integral_ + error * kDt_s;
    const double unclamped = kPiKp * error + kPiKi * candidate;
    const double torque = std::clamp(unclamped, -kMaxWheelTorque_nm, kMaxWheelTorque_nm);
    if (torque == unclamped) integral_ = candidate;
    return torque;
  }

 private:
  double integral_ = 0.0;  // rad
};

/// A rig with its two wheel loops.
class DrivenRig {
 public:
  DrivenRig(RigKind kind, WheelShape wheel_shape) : rig_(MakeRig(kind, wheel_shape)) {}

  /// One 1 kHz step with the wheel loops tracking left and right wheel speeds, rad/s.
  void Step(double left_radps, double right_radps) {
    rig_->SetWheelTorque(0, pi_[0].Update(left_radps, rig_->WheelSpeed(0)));
    rig_->SetWheelTorque(1, pi_[1].Update(right_radps, rig_->WheelSpeed(1)));
    rig_->Step();
    KeepMax(max_joint_error_, rig_->CurrentJointError());
  }

  void Run(double duration_s, double left_radps, double right_radps) {
    const long n = std::lround(duration_s / kDt_s);
    for (long k = 0; k < n; ++k) Step(left_radps, right_radps);
  }

  Rig& rig() { return *rig_; }
  const JointError& max_joint_error() const { return max_joint_error_; }

 private:
  std::unique_ptr<Rig> rig_;
  std::array<WheelPi, 2> pi_;
  JointError max_joint_error_;
};

/// Planar pose of the axle centre, the point whose speed is v.
struct AxlePose {
  double x_m;
  double y_m;
  double yaw_rad;
};

AxlePose AxlePoseOf(const btTransform& X_WC) {
  const btVector3 p = X_WC * kP_CAxle;
  const btVector3 fwd = X_WC.getBasis().getColumn(0);
  return {p.x(), p.y(), std::atan2(fwd.y(), fwd.x())};
}

/// Wheel speeds for a body twist.
std::array<double, 2> WheelSpeedsFor(double v_mps, double w_radps) {
  return {(v_mps - w_radps * kTrack_m / 2) / kWheelRadius_m,
          (v_mps + w_radps * kTrack_m / 2) / kWheelRadius_m};
}

// every accuracy run: 1 s at rest to settle, 1 s at the command to reach steady state, then
// the measured window
constexpr double kSettle_s = 1.0;
constexpr double kSpinUp_s = 1.0;

/// What one measured window saw.
struct Window {
  std::vector<AxlePose> poses;  // every 10 ms, first and last included
  double yaw_change_rad = 0.0;  // unwrapped
  std::array<double, 2> wheel_angle_change_rad{};
  JointError max_joint_error;  // over the whole run
};

Window RunWindow(RigKind kind, WheelShape shape, double v_mps, double w_radps, double window_s) {
  DrivenRig rig(kind, shape);
  const auto wheels = WheelSpeedsFor(v_mps, w_radps);
  rig.Run(kSettle_s, 0.0, 0.0);
  rig.Run(kSpinUp_s, wheels[0], wheels[1]);

  Window out;
  const std::array<double, 2> angle0{rig.rig().WheelAngle(0), rig.rig().WheelAngle(1)};
  AxlePose last = AxlePoseOf(rig.rig().ChassisPose());
  out.poses.push_back(last);
  const long n = std::lround(window_s / kDt_s);
  for (long k = 1; k <= n; ++k) {
    rig.Step(wheels[0], wheels[1]);
    const AxlePose p = AxlePoseOf(rig.rig().ChassisPose());
    out.yaw_change_rad += WrapPi(p.yaw_rad - last.yaw_rad);
    last = p;
    if (k % 10 == 0 || k == n) out.poses.push_back(p);
  }
  for (int i = 0; i < 2; ++i) out.wheel_angle_change_rad[i] = rig.rig().WheelAngle(i) - angle0[i];
  out.max_joint_error = rig.max_joint_error();
  return out;
}

/// Least-squares circle through points (Kasa fit): the radius, m.
double FitCircleRadius(const std::vector<AxlePose>& poses) {
  // centre the data for conditioning
  double mx = 0, my = 0;
  for (const auto& p : poses) mx += p.x_m, my += p.y_m;
  mx /= static_cast<double>(poses.size());
  my /= static_cast<double>(poses.size());
  // normal equations of x^2 + y^2 + D x + E y + F = 0
  double a[3][4] = {};
  for (const auto& p : poses) {
    const double x = p.x_m - mx, y = p.y_m - my, z = -(x * x + y * y);
    const double row[3] = {x, y, 1.0};
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) a[r][c] += row[r] * row[c];
      a[r][3] += row[r] * z;
    }
  }
  // gauss-jordan with partial pivoting
  for (int c = 0; c < 3; ++c) {
    int piv = c;
    for (int r = c + 1; r < 3; ++r) {
      if (std::abs(a[r][c]) > std::abs(a[piv][c])) piv = r;
    }
    for (int k = 0; k < 4; ++k) std::swap(a[c][k], a[piv][k]);
    for (int r = 0; r < 3; ++r) {
      if (r == c) continue;
      const double f = a[r][c] / a[c][c];
      for (int k = c; k < 4; ++k) a[r][k] -= f * a[c][k];
    }
  }
  const double d = a[0][3] / a[0][0], e = a[1][3] / a[1][1], f = a[2][3] / a[2][2];
  return std::sqrt(d * d / 4 + e * e / 4 - f);
}

void ReportJointError(benchmark::State& state, const JointError& e) {
  state.counters["joint_pos_err_m"] = e.wheel_pos_m;
  state.counters["joint_axis_err_rad"] = e.wheel_axis_rad;
  state.counters["caster_pos_err_m"] = e.caster_pos_m;
}

// benchmark names: /rigid and /multibody with the cylinder wheels, *_sphere_wheels with spheres
#define TWISTBENCH_RIG_CASES(func, unit_opts)                                                   \
  BENCHMARK_CAPTURE(func, rigid, RigKind::kRigid, WheelShape::kCylinder) unit_opts;             \
  BENCHMARK_CAPTURE(func, multibody, RigKind::kMultiBody, WheelShape::kCylinder) unit_opts;     \
  BENCHMARK_CAPTURE(func, rigid_sphere_wheels, RigKind::kRigid, WheelShape::kSphere) unit_opts; \
  BENCHMARK_CAPTURE(func, multibody_sphere_wheels, RigKind::kMultiBody, WheelShape::kSphere)    \
  unit_opts

// one 1 kHz step while driving straight at 0.5 m/s (after settling)
void BM_BulletRig_Step(benchmark::State& state, RigKind kind, WheelShape shape) {
  DrivenRig rig(kind, shape);
  const auto wheels = WheelSpeedsFor(0.5, 0.0);
  rig.Run(kSettle_s, 0.0, 0.0);
  rig.Run(2.0, wheels[0], wheels[1]);
  for (auto _ : state) rig.Step(wheels[0], wheels[1]);
  benchmark::DoNotOptimize(rig.rig().ChassisPose());
}
TWISTBENCH_RIG_CASES(BM_BulletRig_Step, ->Unit(benchmark::kMicrosecond));

// both rigs stepped in alternating 200-step blocks, so that a shared, noisy cpu hits both alike
void BM_BulletRig_StepRatio(benchmark::State& state, WheelShape shape) {
  DrivenRig rigid(RigKind::kRigid, shape);
  DrivenRig multi(RigKind::kMultiBody, shape);
  const auto wheels = WheelSpeedsFor(0.5, 0.0);
  for (DrivenRig* r : {&rigid, &multi}) {
    r->Run(kSettle_s, 0.0, 0.0);
    r->Run(2.0, wheels[0], wheels[1]);
  }
  using Clock = std::chrono::steady_clock;
  Clock::duration t_rigid{}, t_multi{};
  for (auto _ : state) {
    const auto t0 = Clock::now();
    rigid.Run(0.2, wheels[0], wheels[1]);
    const auto t1 = Clock::now();
    multi.Run(0.2, wheels[0], wheels[1]);
    const auto t2 = Clock::now();
    t_rigid += t1 - t0;
    t_multi += t2 - t1;
  }
  const double steps = 200.0 * static_cast<double>(state.iterations());
  const double rigid_s = std::chrono::duration<double>(t_rigid).count();
  const double multi_s = std::chrono::duration<double>(t_multi).count();
  state.counters["rigid_us_per_step"] = 1e6 * rigid_s / steps;
  state.counters["multibody_us_per_step"] = 1e6 * multi_s / steps;
  state.counters["multibody_over_rigid"] = multi_s / rigid_s;
}
BENCHMARK_CAPTURE(BM_BulletRig_StepRatio, cylinder_wheels, WheelShape::kCylinder)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK_CAPTURE(BM_BulletRig_StepRatio, sphere_wheels, WheelShape::kSphere)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

// straight at 0.3 m/s for 10 s: distance against omega R t, lateral and heading drift
void BM_BulletRig_Straight(benchmark::State& state, RigKind kind, WheelShape shape) {
  constexpr double kV_mps = 0.3, kWindow_s = 10.0;
  Window w;
  for (auto _ : state) w = RunWindow(kind, shape, kV_mps, 0.0, kWindow_s);
  const AxlePose& a = w.poses.front();
  const AxlePose& b = w.poses.back();
  const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  const double along = dx * std::cos(a.yaw_rad) + dy * std::sin(a.yaw_rad);
  const double across = -dx * std::sin(a.yaw_rad) + dy * std::cos(a.yaw_rad);
  const double commanded = kV_mps * kWindow_s;  // omega R t
  const double encoder =
      kWheelRadius_m * (w.wheel_angle_change_rad[0] + w.wheel_angle_change_rad[1]) / 2.0;
  state.counters["dist_err_pct"] = 100.0 * (along - commanded) / commanded;
  state.counters["dist_vs_encoder_pct"] = 100.0 * (along - encoder) / encoder;
  state.counters["lateral_drift_m"] = across;
  state.counters["heading_drift_rad"] = w.yaw_change_rad;
  ReportJointError(state, w.max_joint_error);
}
TWISTBENCH_RIG_CASES(BM_BulletRig_Straight, ->Unit(benchmark::kMillisecond)->Iterations(1));

// turn at v = 0.3 m/s, w = 0.5 rad/s for 10 s: fitted radius against v / w
void BM_BulletRig_Turn(benchmark::State& state, RigKind kind, WheelShape shape) {
  constexpr double kV_mps = 0.3, kW_radps = 0.5, kWindow_s = 10.0;
  Window w;
  for (auto _ : state) w = RunWindow(kind, shape, kV_mps, kW_radps, kWindow_s);
  const double expected_m = kV_mps / kW_radps;
  state.counters["radius_err_pct"] = 100.0 * (FitCircleRadius(w.poses) - expected_m) / expected_m;
  state.counters["yaw_rate_err_pct"] = 100.0 * (w.yaw_change_rad / kWindow_s - kW_radps) / kW_radps;
  ReportJointError(state, w.max_joint_error);
}
TWISTBENCH_RIG_CASES(BM_BulletRig_Turn, ->Unit(benchmark::kMillisecond)->Iterations(1));

// spin in place at 0.5 rad/s for 4 pi / w s: yaw against 4 pi, and how far the axle centre wanders
void BM_BulletRig_Spin(benchmark::State& state, RigKind kind, WheelShape shape) {
  constexpr double kW_radps = 0.5;
  const double window_s = 4.0 * std::numbers::pi / kW_radps;
  Window w;
  for (auto _ : state) w = RunWindow(kind, shape, 0.0, kW_radps, window_s);
  const double expected_rad = 4.0 * std::numbers::pi;
  state.counters["yaw_err_pct"] = 100.0 * (w.yaw_change_rad - expected_rad) / expected_rad;
  double wander_m = 0.0;
  for (const auto& p : w.poses) {
    wander_m =
        std::max(wander_m, std::hypot(p.x_m - w.poses.front().x_m, p.y_m - w.poses.front().y_m));
  }
  state.counters["axle_wander_m"] = wander_m;
  ReportJointError(state, w.max_joint_error);
}
TWISTBENCH_RIG_CASES(BM_BulletRig_Spin, ->Unit(benchmark::kMillisecond)->Iterations(1));

#undef TWISTBENCH_RIG_CASES

}  // namespace
