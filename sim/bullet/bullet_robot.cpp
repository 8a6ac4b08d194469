#include "sim/bullet/bullet_robot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "controller/check.hpp"
#include "sim/bullet/bullet_headers.hpp"
#include "sim/disturbances/disturbance_kind.hpp"
#include "sim/plant/drive_train.hpp"
#include "sim/plant/plant_bodies.hpp"
#include "sim/plant/plant_sensors.hpp"
#include "sim/scenario/random_stream.hpp"

namespace twistbench {

namespace {

constexpr int kRight = 0;
constexpr int kLeft = 1;
// collision margins, m: small against the 22.5 mm half-width of a tyre
constexpr double kMargin = 0.001;

btVector3 V(double x, double y, double z) { return btVector3(x, y, z); }

// The robot's world: Bullet's discrete world without its predictive contacts. Those are for
// continuous collision detection, which no body here has (no CCD motion threshold), so they never
// make a contact; Bullet still integrates every body a second time per step to find that out.
// Without them each step's result is the same to the bit (GoldenTest's logs) and cheaper.
class RobotWorld final : public btDiscreteDynamicsWorld {
 public:
  using btDiscreteDynamicsWorld::btDiscreteDynamicsWorld;

 protected:
  void createPredictiveContacts(btScalar /*time_step*/) override {}
};

// Collision groups: the robot's parts (chassis, wheels, caster) touch only static bodies (the
// floor, ramps, bumps). They cannot touch one another (hinges and the caster's joint hold them
// apart), so the broadphase need not pair them at all.
constexpr int kPartGroup = btBroadphaseProxy::DefaultFilter;
constexpr int kPartMask = btBroadphaseProxy::StaticFilter;

}  // namespace

struct BulletRobot::Impl {
  BulletRobotConfig config;
  double dt_s = 1e-3;

  // the world (declaration order is construction order; destruction runs in reverse)
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  RobotWorld world{&dispatcher, &broadphase, &solver, &collision_config};

  std::unique_ptr<btCollisionShape> ground_shape;
  std::unique_ptr<btBoxShape> body_box;
  std::unique_ptr<btCompoundShape> chassis_shape;
  std::unique_ptr<btCollisionShape> wheel_shape;
  std::unique_ptr<btSphereShape> caster_shape;
  std::unique_ptr<btRigidBody> ground, chassis, caster;
  std::array<std::unique_ptr<btRigidBody>, 2> wheels;
  std::array<std::unique_ptr<btHingeConstraint>, 2> hinges;
  std::unique_ptr<btPoint2PointConstraint> caster_joint;

  // axle centre in the chassis (centre-of-mass) frame
  btVector3 axle_in_chassis;

  // drive train and its set-points
  std::array<WheelDrive, 2> drives;
  WheelSpeeds command;  // as written through the HAL: the velocity loops' set-points
  std::array<double, 2> net_torque_nm{};

  // sensors
  std::array<double, 2> wheel_angle_rad{};  // unwrapped hinge angles
  std::array<double, 2> last_hinge_rad{};
  long step_count = 0;
  PlantSensors sensors;

  // physics disturbances and their state
  struct Entry {
    DisturbanceSpec spec;
    const DisturbanceKind* kind = nullptr;  // its physics hooks
    PhysicsState state;
    // payload
    std::unique_ptr<btBoxShape> shape;
    std::unique_ptr<btRigidBody> body;
    std::unique_ptr<btFixedConstraint> joint;
  };
  std::vector<Entry> entries;
  std::vector<std::unique_ptr<btCollisionShape>> terrain_shapes;
  std::vector<std::unique_ptr<btRigidBody>> terrain;
  btVector3 com_in_R;                    // chassis centre of mass in the robot frame
  std::array<double, 3> friction_now{};  // wheels R, L and caster: current coefficient
  std::array<double, 3> lateral_now{};

  explicit Impl(const BulletRobotConfig& c)
      : config(c),
        drives{WheelDrive(c.model), WheelDrive(c.model)},
        sensors(c.model, c.sensors, c.physics_rate_hz, c.seed) {
    dt_s = 1.0 / c.physics_rate_hz;
    Build();
    for (const DisturbanceSpec& spec : c.disturbances) {
      if (!IsPhysicsOnly(spec.type) || IsNoOp(spec)) continue;
      Entry& e = entries.emplace_back();
      e.spec = spec;
      e.kind = &KindOf(spec.type);
      e.state.rng.seed(StreamSeed(c.seed, spec.stream));
    }
    BuildTerrain();
  }

  ~Impl() {
    // constraints before bodies, bodies before the world
    for (Entry& e : entries) {
      if (e.joint) world.removeConstraint(e.joint.get());
      if (e.body) world.removeRigidBody(e.body.get());
    }
    for (auto& b : terrain) world.removeRigidBody(b.get());
    world.removeConstraint(caster_joint.get());
    for (auto& h : hinges) world.removeConstraint(h.get());
    for (btRigidBody* b :
         {ground.get(), chassis.get(), caster.get(), wheels[0].get(), wheels[1].get()}) {
      world.removeRigidBody(b);
    }
  }

  // A body without a motion state: nothing reads an interpolated "graphics" transform, so
  // Bullet need not write one for every body after every step. A robot's part touches only
  // static bodies; a static body (mass 0) takes Bullet's own groups.
  std::unique_ptr<btRigidBody> MakeBody(double mass, btCollisionShape* shape,
                                        const btTransform& X_W, const btVector3& inertia) {
    btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape, inertia);
    info.m_startWorldTransform = X_W;
    auto body = std::make_unique<btRigidBody>(info);
    body->setActivationState(DISABLE_DEACTIVATION);  // no sleeping
    if (mass > 0.0) {
      world.addRigidBody(body.get(), kPartGroup, kPartMask);
    } else {
      world.addRigidBody(body.get());
    }
    return body;
  }

  void Build() {
    const RobotModel& m = config.model;
    world.setGravity(V(0, 0, -9.81));
    world.getSolverInfo().m_numIterations = config.solver_iterations;
    world.getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;

    // ground: a plane with friction 1, so a pair's coefficient is the other body's
    ground_shape = std::make_unique<btStaticPlaneShape>(V(0, 0, 1), 0.0);
    ground = MakeBody(0.0, ground_shape.get(), btTransform::getIdentity(), V(0, 0, 0));
    ground->setFriction(1.0);
    ground->setRollingFriction(0.0);

    // robot frame R: origin at the axle centre on the floor, x forward, z up
    const btTransform X_WR(btQuaternion(V(0, 0, 1), config.initial_pose.theta_rad),
                           V(config.initial_pose.x_m, config.initial_pose.y_m, 0.0));
    const double r = m.geometry.wheel_radius_m;

    // chassis: a box of the body's size (sim/plant/plant_bodies.hpp), the body's frame at its
    // centre of mass
    const PlantBodies bodies = MakePlantBodies(m);
    const double chassis_mass = bodies.chassis_mass_kg;
    com_in_R = V(bodies.com_in_R.x(), bodies.com_in_R.y(), bodies.com_in_R.z());
    const btVector3 box_centre_in_R(bodies.box_centre_in_R.x(), bodies.box_centre_in_R.y(),
                                    bodies.box_centre_in_R.z());
    body_box = std::make_unique<btBoxShape>(
        V(bodies.box_half_m.x(), bodies.box_half_m.y(), bodies.box_half_m.z()));
    body_box->setMargin(kMargin);
    chassis_shape = std::make_unique<btCompoundShape>();
    chassis_shape->addChildShape(
        btTransform(btQuaternion::getIdentity(), box_centre_in_R - com_in_R), body_box.get());
    btVector3 chassis_inertia;
    body_box->calculateLocalInertia(chassis_mass, chassis_inertia);  // uniform box about the COM
    chassis_inertia *= config.chassis_inertia_scale;

    // drive wheels' inertia about the axle: a solid disc of the tyre's radius and width, plus the
    // motor rotor seen through the gear. The hinge locks a wheel to the chassis about its radial
    // axes, where only the sum of the two is physical: each wheel gets its axial inertia about
    // them too and the chassis gives the same up about its x and z, so the robot's inertia and
    // exact dynamics do not change. With the disc's radial inertia (8.8 times less) the tilt that
    // the tyre's lateral friction drives is too light for 10 solver iterations: hinges and
    // saturated friction stay locked against each other and the robot creeps at rest
    // (docs/bullet.md, "Wheel inertia about the radial axes").
    const double disc_radial = bodies.wheel_disc_radial_kgm2;
    const double axial = bodies.wheel_disc_axial_kgm2 + bodies.rotor_at_wheel_kgm2;
    // at most a quarter of the chassis's smaller inertia moves (keeps it positive and physical)
    const double moved =
        std::min(axial - disc_radial, 0.25 * std::min(chassis_inertia.x(), chassis_inertia.z()));
    const btVector3 wheel_inertia(disc_radial + moved, axial, disc_radial + moved);
    chassis_inertia -= V(2.0 * moved, 0.0, 2.0 * moved);
    chassis = MakeBody(chassis_mass, chassis_shape.get(),
                       X_WR * btTransform(btQuaternion::getIdentity(), com_in_R), chassis_inertia);
    axle_in_chassis = V(0, 0, r) - com_in_R;

    // drive wheels: contact at the tyre's mid-plane (see docs/bullet.md), inertia above
    wheel_shape = std::make_unique<btSphereShape>(r);
    for (int i : {kRight, kLeft}) {
      const double y = (i == kRight ? -0.5 : 0.5) * m.geometry.track_m;
      wheels[i] =
          MakeBody(m.wheel_mass_kg, wheel_shape.get(),
                   X_WR * btTransform(btQuaternion::getIdentity(), V(0, y, r)), wheel_inertia);
      wheels[i]->setFriction(m.wheel_friction);
      wheels[i]->setRollingFriction(m.wheel_rolling_friction_m);
      if (m.wheel_lateral_friction != m.wheel_friction) {
        // friction along the wheel's local y (the axle) scaled against the rolling direction
        wheels[i]->setAnisotropicFriction(V(1.0, m.wheel_lateral_friction / m.wheel_friction, 1.0),
                                          btCollisionObject::CF_ANISOTROPIC_FRICTION);
      }
      // hinge about the axle (y in both frames); the pair does not collide
      hinges[i] = std::make_unique<btHingeConstraint>(
          *chassis, *wheels[i], axle_in_chassis + V(0, y, 0), V(0, 0, 0), V(0, 1, 0), V(0, 1, 0));
      world.addConstraint(hinges[i].get(), true);
    }

    // caster: a ball on a ball joint where the caster wheel touches the floor (swivel plus
    // trail behind the axle); it rolls and turns freely in every direction, as a swivel caster
    // does once it has swung round (docs/bullet.md)
    const double rc = m.caster_wheel_radius_m;
    const btVector3 caster_in_R(bodies.caster_in_R.x(), bodies.caster_in_R.y(),
                                bodies.caster_in_R.z());
    caster_shape = std::make_unique<btSphereShape>(rc);
    btVector3 caster_inertia;
    caster_shape->calculateLocalInertia(m.caster_mass_kg, caster_inertia);
    caster = MakeBody(m.caster_mass_kg, caster_shape.get(),
                      X_WR * btTransform(btQuaternion::getIdentity(), caster_in_R), caster_inertia);
    caster->setFriction(m.caster_friction);
    caster->setRollingFriction(m.caster_rolling_friction_m);
    caster_joint = std::make_unique<btPoint2PointConstraint>(*chassis, *caster,
                                                             caster_in_R - com_in_R, V(0, 0, 0));
    world.addConstraint(caster_joint.get(), true);

    for (int i : {kRight, kLeft}) last_hinge_rad[i] = HingeAngle(i);
    friction_now = {m.wheel_friction, m.wheel_friction, m.caster_friction};
    lateral_now = {m.wheel_lateral_friction, m.wheel_lateral_friction, m.caster_friction};
  }

  // one entry's view of the robot for its physics hooks; `friction`, `lateral` and `faults`
  // are this step's, set by the hooks (none while building)
  class EntryPhysics final : public DisturbancePhysics {
   public:
    EntryPhysics(Impl& impl, Entry& entry, std::array<double, 3>* friction,
                 std::array<double, 3>* lateral, std::array<DriveFaults, 2>* faults)
        : impl_(impl), entry_(entry), friction_(friction), lateral_(lateral), faults_(faults) {}

    double dt_s() const override { return impl_.dt_s; }

    void PushChassis(const Eigen::Vector3d& vector, DisturbanceFrame frame,
                     const Eigen::Vector3d& point_R, bool impulse) override {
      const btTransform& X_WC = impl_.chassis->getWorldTransform();
      const btVector3 w = InWorld(vector, frame);
      const btVector3 p_C = V(point_R.x(), point_R.y(), point_R.z()) - impl_.com_in_R;
      const btVector3 r_W = X_WC.getBasis() * p_C;
      if (impulse) {
        impl_.chassis->applyImpulse(w, r_W);
      } else {
        impl_.chassis->applyForce(w, r_W);
      }
    }

    void TwistChassis(const Eigen::Vector3d& vector, DisturbanceFrame frame,
                      bool impulse) override {
      const btVector3 w = InWorld(vector, frame);
      if (impulse) {
        impl_.chassis->applyTorqueImpulse(w);
      } else {
        impl_.chassis->applyTorque(w);
      }
    }

    Eigen::Vector2d PartXY(int part) const override {
      const btVector3& p = Part(part)->getCenterOfMassPosition();
      return Eigen::Vector2d(p.x(), p.y());
    }

    void SetFriction(int part, double friction, double lateral) override {
      TB_DEMAND(friction_ != nullptr && part >= 0 && part < 3);
      (*friction_)[part] = friction;
      (*lateral_)[part] = lateral;
    }

    DriveFaults& Faults(int wheel) override {
      TB_DEMAND(faults_ != nullptr && (wheel == kRight || wheel == kLeft));
      return (*faults_)[wheel];
    }

    void HoldPayload(bool on) override { impl_.UpdatePayload(entry_, on); }

    void AddStaticBox(const Pose2& pose, const Eigen::Vector3d& size_m) override {
      auto box =
          std::make_unique<btBoxShape>(V(0.5 * size_m.x(), 0.5 * size_m.y(), 0.5 * size_m.z()));
      box->setMargin(kMargin);
      const btTransform X_WS =
          OnFloor(pose) * btTransform(btQuaternion::getIdentity(), V(0, 0, 0.5 * size_m.z()));
      impl_.AddTerrain(std::move(box), X_WS);
    }

    void AddStaticHull(const Pose2& pose, const std::vector<Eigen::Vector3d>& points_m) override {
      auto hull = std::make_unique<btConvexHullShape>();
      for (const Eigen::Vector3d& p : points_m) hull->addPoint(V(p.x(), p.y(), p.z()), false);
      hull->recalcLocalAabb();
      hull->setMargin(kMargin);
      impl_.AddTerrain(std::move(hull), OnFloor(pose));
    }

   private:
    // a vector in W, from W or the chassis frame
    btVector3 InWorld(const Eigen::Vector3d& v, DisturbanceFrame frame) const {
      btVector3 w = V(v.x(), v.y(), v.z());
      if (frame == DisturbanceFrame::kBody) w = impl_.chassis->getWorldTransform().getBasis() * w;
      return w;
    }
    // the frame on the floor at `pose`
    static btTransform OnFloor(const Pose2& pose) {
      return btTransform(btQuaternion(V(0, 0, 1), pose.theta_rad), V(pose.x_m, pose.y_m, 0.0));
    }
    const btRigidBody* Part(int part) const {
      TB_DEMAND(part >= 0 && part < 3);
      return part == 2 ? impl_.caster.get() : impl_.wheels[part].get();
    }

    Impl& impl_;
    Entry& entry_;
    std::array<double, 3>* friction_;
    std::array<double, 3>* lateral_;
    std::array<DriveFaults, 2>* faults_;
  };

  // a static body on the floor, friction 1 like the floor
  void AddTerrain(std::unique_ptr<btCollisionShape> shape, const btTransform& X_WS) {
    auto body = MakeBody(0.0, shape.get(), X_WS, V(0, 0, 0));
    body->setFriction(1.0);
    terrain_shapes.push_back(std::move(shape));
    terrain.push_back(std::move(body));
  }

  // the entries' static bodies (ramps, bumps), once
  void BuildTerrain() {
    for (Entry& e : entries) {
      if (e.kind->build == nullptr) continue;
      EntryPhysics physics(*this, e, nullptr, nullptr, nullptr);
      e.kind->build(e.spec, physics);
    }
  }

  // the entries' physics hooks (forces, torques, payloads, friction patches, motor faults),
  // before each step at time t
  void ApplyDisturbances(double t, std::array<DriveFaults, 2>& faults) {
    std::array<double, 3> friction = {config.model.wheel_friction, config.model.wheel_friction,
                                      config.model.caster_friction};
    std::array<double, 3> lateral = {config.model.wheel_lateral_friction,
                                     config.model.wheel_lateral_friction,
                                     config.model.caster_friction};
    for (Entry& e : entries) {
      if (e.kind->physics == nullptr) continue;
      EntryPhysics physics(*this, e, &friction, &lateral, &faults);
      e.kind->physics(e.spec, t, e.state, physics);
    }
    SetFriction(friction, lateral);
  }

  // a payload is a body fixed to the chassis while its window lasts; it touches nothing
  void UpdatePayload(Entry& e, bool on) {
    if (on == static_cast<bool>(e.joint)) return;
    if (!on) {
      world.removeConstraint(e.joint.get());
      world.removeRigidBody(e.body.get());
      e.joint.reset();
      e.body.reset();
      return;
    }
    TB_DEMAND(e.kind->payload != nullptr && "a type that holds a payload says which");
    const PayloadMass s = e.kind->payload(e.spec);
    const double side = 0.1;  // m, a compact load
    e.shape = std::make_unique<btBoxShape>(V(0.5 * side, 0.5 * side, 0.5 * side));
    btVector3 inertia;
    e.shape->calculateLocalInertia(s.mass_kg, inertia);
    const btTransform X_CP(btQuaternion::getIdentity(),
                           V(s.offset_m.x(), s.offset_m.y(), s.offset_m.z()) - com_in_R);
    const btTransform X_WP = chassis->getWorldTransform() * X_CP;
    btRigidBody::btRigidBodyConstructionInfo info(s.mass_kg, nullptr, e.shape.get(), inertia);
    info.m_startWorldTransform = X_WP;
    e.body = std::make_unique<btRigidBody>(info);
    e.body->setActivationState(DISABLE_DEACTIVATION);
    e.body->setLinearVelocity(
        chassis->getVelocityInLocalPoint(X_WP.getOrigin() - chassis->getCenterOfMassPosition()));
    e.body->setAngularVelocity(chassis->getAngularVelocity());
    world.addRigidBody(e.body.get(), 0, 0);  // no collision group: it touches nothing
    e.joint =
        std::make_unique<btFixedConstraint>(*chassis, *e.body, X_CP, btTransform::getIdentity());
    world.addConstraint(e.joint.get(), true);
  }

  // sets the wheels' and the caster's friction, and that of their existing contact points
  void SetFriction(const std::array<double, 3>& friction, const std::array<double, 3>& lateral) {
    if (friction == friction_now && lateral == lateral_now) return;
    const std::array<btRigidBody*, 3> parts = {wheels[kRight].get(), wheels[kLeft].get(),
                                               caster.get()};
    for (int i = 0; i < 3; ++i) {
      if (friction[i] == friction_now[i] && lateral[i] == lateral_now[i]) continue;
      parts[i]->setFriction(friction[i]);
      if (i < 2) {
        parts[i]->setAnisotropicFriction(V(1.0, lateral[i] / friction[i], 1.0),
                                         lateral[i] != friction[i]
                                             ? btCollisionObject::CF_ANISOTROPIC_FRICTION
                                             : btCollisionObject::CF_ANISOTROPIC_FRICTION_DISABLED);
      }
      for (int k = 0; k < dispatcher.getNumManifolds(); ++k) {
        btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(k);
        if (manifold->getBody0() != parts[i] && manifold->getBody1() != parts[i]) continue;
        for (int j = 0; j < manifold->getNumContacts(); ++j) {
          manifold->getContactPoint(j).m_combinedFriction =
              friction[i] *
              (manifold->getBody0() == parts[i] ? manifold->getBody1() : manifold->getBody0())
                  ->getFriction();
        }
      }
    }
    friction_now = friction;
    lateral_now = lateral;
  }

  // wheel rotation relative to the chassis, positive rolling forward
  double HingeAngle(int i) const { return -hinges[i]->getHingeAngle(); }

  // world direction of the axle (the chassis's y)
  btVector3 AxleDir() const { return chassis->getWorldTransform().getBasis().getColumn(1); }

  // wheel spin relative to the chassis about the axle, positive rolling forward
  double WheelSpeed(int i) const {
    const btVector3 rel = wheels[i]->getAngularVelocity() - chassis->getAngularVelocity();
    return rel.dot(AxleDir());
  }

  void ApplyDrive(const std::array<DriveFaults, 2>& faults) {
    // the written wheel speeds are the velocity loops' set-points (the motion firmware's
    // ramps and caps sit in front of this robot: sim/firmware/)
    const WheelSpeeds& set = command;
    const btVector3 axle = AxleDir();
    // a wheel rolls forward turning about +y (the top moves to +x); the motor pushes the
    // wheel one way and the chassis the other
    for (int i : {kRight, kLeft}) {
      const double target = i == kRight ? set.right_radps : set.left_radps;
      net_torque_nm[i] = drives[i].Step(target, WheelSpeed(i), dt_s, faults[i]);
      wheels[i]->applyTorque(net_torque_nm[i] * axle);
      chassis->applyTorque(-net_torque_nm[i] * axle);
    }
  }

  void UpdateSensors() {
    // wheel angles from the hinge, unwrapped
    for (int i : {kRight, kLeft}) {
      const double a = HingeAngle(i);
      wheel_angle_rad[i] += WrapAngle(a - last_hinge_rad[i]);
      last_hinge_rad[i] = a;
    }
    ++step_count;
    const btVector3 w_body =
        chassis->getAngularVelocity() * chassis->getWorldTransform().getBasis();
    sensors.Update(wheel_angle_rad, w_body.z());
  }

  btVector3 AxlePosition() const { return chassis->getWorldTransform() * axle_in_chassis; }
};

BulletRobot::BulletRobot(const BulletRobotConfig& config) : impl_(std::make_unique<Impl>(config)) {}

BulletRobot::~BulletRobot() = default;

void BulletRobot::Step(double dt_s) {
  TB_DEMAND(std::abs(dt_s - impl_->dt_s) <= 1e-12 * impl_->dt_s);
  std::array<DriveFaults, 2> faults{};
  if (!impl_->entries.empty()) {
    impl_->ApplyDisturbances(static_cast<double>(impl_->step_count) * impl_->dt_s, faults);
  }
  impl_->ApplyDrive(faults);
  impl_->world.stepSimulation(impl_->dt_s, 0, impl_->dt_s);
  impl_->UpdateSensors();
}

void BulletRobot::StepBulletOnly(double dt_s) { impl_->world.stepSimulation(dt_s, 0, dt_s); }

Pose2 BulletRobot::GroundTruthPose() const {
  const btVector3 p = impl_->AxlePosition();
  const btMatrix3x3& basis = impl_->chassis->getWorldTransform().getBasis();
  return Pose2{p.x(), p.y(), std::atan2(basis[1][0], basis[0][0])};
}

Twist2 BulletRobot::GroundTruthTwist() const {
  const btRigidBody& c = *impl_->chassis;
  const btVector3 forward = c.getWorldTransform().getBasis().getColumn(0);
  const btVector3 axle_offset = impl_->AxlePosition() - c.getCenterOfMassPosition();
  const btVector3 v_axle = c.getVelocityInLocalPoint(axle_offset);
  return Twist2{v_axle.dot(forward), c.getAngularVelocity().z()};
}

PlantTelemetry BulletRobot::Telemetry() const {
  PlantTelemetry t;
  const btVector3 axle = impl_->AxleDir();
  const btVector3 forward = impl_->chassis->getWorldTransform().getBasis().getColumn(0);
  const double r = impl_->config.model.geometry.wheel_radius_m;
  for (int i : {kRight, kLeft}) {
    const btRigidBody& w = *impl_->wheels[i];
    t.motor_torque_nm[i] = impl_->drives[i].motor_torque_nm();
    // the tyre's surface speed against the ground speed of the wheel centre
    const double v_x = w.getLinearVelocity().dot(forward);
    const double surface = w.getAngularVelocity().dot(axle) * r;
    t.slip_ratio[i] = SlipRatio(surface, v_x);
    t.lateral_slip_mps[i] = w.getLinearVelocity().dot(axle);
  }
  return t;
}

HalStatus BulletRobot::DoDeactivate() {
  impl_->command = {};
  return HalStatus::Ok();
}

HalStatus BulletRobot::DoRead(double t_s, SensorState& s) {
  impl_->sensors.Read(t_s, s);
  return HalStatus::Ok();
}

HalStatus BulletRobot::DoWrite(double /*t_s*/, const WheelSpeeds& command) {
  return HoldWheelCommand(command, impl_->command);
}

}  // namespace twistbench
