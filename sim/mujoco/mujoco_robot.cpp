#include "sim/mujoco/mujoco_robot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "controller/check.hpp"
#include "sim/disturbances/disturbance_kind.hpp"
#include "sim/plant/drive_train.hpp"
#include "sim/plant/plant_bodies.hpp"
#include "sim/plant/plant_sensors.hpp"
#include "sim/scenario/random_stream.hpp"

namespace twistbench {

namespace {

constexpr int kRight = 0;
constexpr int kLeft = 1;
constexpr int kParts = 3;  // the right wheel, the left wheel, the caster

// the name of the virtual file the model is compiled from
constexpr const char* kModelFile = "pioneer3dx.xml";

// MuJoCo reports a warning through a global hook, printing it by default; a run reads the
// counters in mjData instead (an unstable step fails the run), so the hook is silenced once
void SilenceWarnings() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = [](const char*) {}; });
}

// numbers written so that the compiled model holds exactly the double we mean
std::string N(double v) { return fmt::format("{:.17g}", v); }

std::string YawQuat(double theta_rad) {
  return fmt::format("{} 0 0 {}", N(std::cos(0.5 * theta_rad)), N(std::sin(0.5 * theta_rad)));
}

using Vec3 = Eigen::Vector3d;

}  // namespace

struct MujocoRobot::Impl {
  MujocoRobotConfig config;
  double dt_s = 1e-3;
  std::string mjcf;
  mjModel* m = nullptr;
  mjData* d = nullptr;

  // ids in the compiled model
  int chassis = -1;                     // body
  int chassis_qpos = -1;                // the free joint's first qpos
  std::array<int, kParts> part_body{};  // wheels and caster
  std::array<int, kParts> part_geom{};
  std::array<int, 2> wheel_qpos{}, wheel_dof{};
  int chassis_dof = -1;

  std::array<WheelDrive, 2> drives;
  WheelSpeeds command;  // as written through the HAL: the velocity loops' set-points
  PlantSensors sensors;
  long step_count = 0;
  std::string failure;         // why the simulation can no longer go on (empty while it can)
  bool model_changed = false;  // a hook changed a friction or a mass this step

  // physics disturbances and their state
  struct Entry {
    DisturbanceSpec spec;
    const DisturbanceKind* kind = nullptr;
    PhysicsState state;
    int payload_body = -1;  // the entry's payload, a massless body fixed to the chassis
  };
  std::vector<Entry> entries;
  std::array<double, kParts> friction_now{};

  // terrain collected from the entries' build hooks, written into the MJCF
  std::string terrain_assets, terrain_geoms;
  int hulls = 0;

  explicit Impl(const MujocoRobotConfig& c)
      : config(c),
        drives{WheelDrive(c.model), WheelDrive(c.model)},
        sensors(c.model, c.sensors, c.physics_rate_hz, c.seed) {
    TB_DEMAND(c.physics_rate_hz > 0.0);
    TB_DEMAND(c.model.wheel_lateral_friction == c.model.wheel_friction);
    dt_s = 1.0 / c.physics_rate_hz;
    for (const DisturbanceSpec& spec : c.disturbances) {
      if (!IsPhysicsOnly(spec.type) || IsNoOp(spec)) continue;
      Entry& e = entries.emplace_back();
      e.spec = spec;
      e.kind = &KindOf(spec.type);
      e.state.rng.seed(StreamSeed(c.seed, spec.stream));
    }
    for (Entry& e : entries) {
      if (e.kind->build == nullptr) continue;
      EntryPhysics physics(*this, e, nullptr, nullptr);
      e.kind->build(e.spec, physics);
    }
    mjcf = Mjcf();
    Compile();
    const RobotModel& mo = c.model;
    friction_now = {mo.wheel_friction, mo.wheel_friction, mo.caster_friction};
  }

  ~Impl() {
    if (d != nullptr) mj_deleteData(d);
    if (m != nullptr) mj_deleteModel(m);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  // The model. Frames: the chassis body's origin is the axle centre (at wheel-radius height),
  // x forward, z up; the robot frame R of the disturbances is the same on the floor.
  std::string Mjcf() const {
    const RobotModel& mo = config.model;
    const double r = mo.geometry.wheel_radius_m;
    const double b = 0.5 * mo.geometry.track_m;
    const Pose2& p0 = config.initial_pose;

    // the bodies as every engine builds them (sim/plant/plant_bodies.hpp); MuJoCo's own: the
    // box's inertia about the centre of mass, and the motor rotor seen through the gear as the
    // hinge's armature (inertia about the axle alone)
    const PlantBodies bodies = MakePlantBodies(mo);
    const double chassis_mass = bodies.chassis_mass_kg;
    const Vec3 size = 2.0 * bodies.box_half_m;
    const double L = size.x(), W = size.y(), H = size.z();
    const double s = config.chassis_inertia_scale * chassis_mass / 12.0;
    const Vec3 chassis_inertia(s * (W * W + H * H), s * (L * L + H * H), s * (L * L + W * W));
    const double wm = mo.wheel_mass_kg;
    const double radial = bodies.wheel_disc_radial_kgm2;
    const double axial = bodies.wheel_disc_axial_kgm2;
    const double armature = bodies.rotor_at_wheel_kgm2;
    const double rc = mo.caster_wheel_radius_m;
    const double caster_i = 0.4 * mo.caster_mass_kg * rc * rc;
    // the chassis body's frame is the axle centre at wheel height: R raised by r
    const Vec3 lift(0.0, 0.0, r);
    const Vec3 com = bodies.com_in_R - lift, box = bodies.box_centre_in_R - lift;
    const Vec3 caster = bodies.caster_in_R - lift;

    std::string payloads;
    for (const Entry& e : entries) {
      if (e.kind->payload == nullptr) continue;
      const Vec3 o = e.kind->payload(e.spec).offset_m;
      payloads += fmt::format(
          "      <body name=\"payload{}\" pos=\"{} {} {}\">\n"
          "        <inertial pos=\"0 0 0\" mass=\"0\" diaginertia=\"0 0 0\"/>\n"
          "      </body>\n",
          e.spec.index, N(o.x()), N(o.y()), N(o.z() - r));
    }
    // the parts touch the floor and the terrain with their own coefficient (priority 1 over
    // the static geoms'), as the Bullet floor's coefficient of 1 leaves the part's; rolling
    // resistance as a lever arm (condim 6; no torsional friction)
    const auto part = [&](double friction, double rolling) {
      return fmt::format("friction=\"{} 0 {}\" condim=\"6\" priority=\"1\"", N(friction),
                         N(rolling));
    };
    const auto wheel = [&](const char* name, double y) {
      return fmt::format(
          "      <body name=\"{0}\" pos=\"0 {1} 0\">\n"
          "        <joint name=\"{0}\" type=\"hinge\" axis=\"0 1 0\" armature=\"{2}\"/>\n"
          "        <inertial pos=\"0 0 0\" mass=\"{3}\" diaginertia=\"{4} {5} {4}\"/>\n"
          "        <geom name=\"{0}\" type=\"sphere\" size=\"{6}\" {7}/>\n"
          "      </body>\n",
          name, N(y), N(armature), N(wm), N(radial), N(axial), N(r),
          part(mo.wheel_friction, mo.wheel_rolling_friction_m));
    };
    return fmt::format(
        "<mujoco model=\"{name}\">\n"
        "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
        "  <option timestep=\"{dt}\" gravity=\"0 0 -9.81\" integrator=\"Euler\" "
        "cone=\"elliptic\"/>\n"
        "  <size njmax=\"600\" nconmax=\"150\"/>\n"
        // stiff contacts: MuJoCo's default (solref 0.02 s, solimp 0.9 0.95) lets a tyre sink
        // 0.15 mm, so it rolls 0.15 % short of its radius (the odometry drifts), and creep
        // 2.4 mm sideways under a 47 N push that Coulomb friction holds; a 4 ms time constant
        // (MuJoCo's floor at 1 kHz is 2 steps) and impedance 0.99 leave 0.013 % and 0.05 mm
        // (docs/mujoco.md, "Contact")
        "  <default><geom solref=\"0.004 1\" solimp=\"0.99 0.99 0.001\"/></default>\n"
        "  <asset>\n{assets}  </asset>\n"
        "  <worldbody>\n"
        "    <geom name=\"floor\" type=\"plane\" size=\"0 0 1\" friction=\"1 0 0\"/>\n"
        "{terrain}"
        "    <body name=\"chassis\" pos=\"{x} {y} {r}\" quat=\"{quat}\">\n"
        "      <freejoint name=\"chassis\"/>\n"
        "      <inertial pos=\"{comx} 0 {comz}\" mass=\"{mc}\" diaginertia=\"{ix} {iy} {iz}\"/>\n"
        "      <geom name=\"body\" type=\"box\" pos=\"{boxx} 0 {boxz}\" size=\"{hl} {hw} {hh}\" "
        "friction=\"0.5 0 0\" condim=\"3\" priority=\"1\"/>\n"
        "{right}{left}"
        "      <body name=\"caster\" pos=\"{cx} 0 {cz}\">\n"
        "        <joint name=\"caster\" type=\"ball\"/>\n"
        "        <inertial pos=\"0 0 0\" mass=\"{cm}\" diaginertia=\"{ci} {ci} {ci}\"/>\n"
        "        <geom name=\"caster\" type=\"sphere\" size=\"{rc}\" {cpart}/>\n"
        "      </body>\n"
        "{payloads}"
        "    </body>\n"
        "  </worldbody>\n"
        "</mujoco>\n",
        fmt::arg("name", mo.name.empty() ? "robot" : mo.name), fmt::arg("dt", N(dt_s)),
        fmt::arg("assets", terrain_assets), fmt::arg("terrain", terrain_geoms),
        fmt::arg("x", N(p0.x_m)), fmt::arg("y", N(p0.y_m)), fmt::arg("r", N(r)),
        fmt::arg("quat", YawQuat(p0.theta_rad)), fmt::arg("comx", N(com.x())),
        fmt::arg("comz", N(com.z())), fmt::arg("boxz", N(box.z())), fmt::arg("mc", N(chassis_mass)),
        fmt::arg("ix", N(chassis_inertia.x())), fmt::arg("iy", N(chassis_inertia.y())),
        fmt::arg("iz", N(chassis_inertia.z())), fmt::arg("boxx", N(box.x())),
        fmt::arg("hl", N(bodies.box_half_m.x())), fmt::arg("hw", N(bodies.box_half_m.y())),
        fmt::arg("hh", N(bodies.box_half_m.z())), fmt::arg("right", wheel("wheel_right", -b)),
        fmt::arg("left", wheel("wheel_left", b)), fmt::arg("cx", N(caster.x())),
        fmt::arg("cz", N(caster.z())), fmt::arg("cm", N(mo.caster_mass_kg)),
        fmt::arg("ci", N(caster_i)), fmt::arg("rc", N(rc)),
        fmt::arg("cpart", part(mo.caster_friction, mo.caster_rolling_friction_m)),
        fmt::arg("payloads", payloads));
  }

  void Compile() {
    SilenceWarnings();
    // the file system holds 2000 names of 1000 characters: on the heap, not a worker's stack
    const auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    TB_DEMAND(mj_makeEmptyFileVFS(vfs.get(), kModelFile, static_cast<int>(mjcf.size())) == 0);
    const int file = mj_findFileVFS(vfs.get(), kModelFile);
    std::copy(mjcf.begin(), mjcf.end(), static_cast<char*>(vfs->filedata[file]));
    char error[1000] = "";
    m = mj_loadXML(kModelFile, vfs.get(), error, sizeof error);
    mj_deleteVFS(vfs.get());
    if (m == nullptr) throw std::runtime_error(fmt::format("mujoco: model refused: {}", error));
    d = mj_makeData(m);
    TB_DEMAND(d != nullptr);

    chassis = mj_name2id(m, mjOBJ_BODY, "chassis");
    chassis_dof = m->jnt_dofadr[m->body_jntadr[chassis]];
    chassis_qpos = m->jnt_qposadr[m->body_jntadr[chassis]];
    const std::array<const char*, kParts> names = {"wheel_right", "wheel_left", "caster"};
    for (int i = 0; i < kParts; ++i) {
      part_body[i] = mj_name2id(m, mjOBJ_BODY, names[i]);
      part_geom[i] = mj_name2id(m, mjOBJ_GEOM, names[i]);
      TB_DEMAND(part_body[i] >= 0 && part_geom[i] >= 0);
    }
    for (int i : {kRight, kLeft}) {
      const int joint = mj_name2id(m, mjOBJ_JOINT, names[i]);
      wheel_qpos[i] = m->jnt_qposadr[joint];
      wheel_dof[i] = m->jnt_dofadr[joint];
    }
    for (Entry& e : entries) {
      if (e.kind->payload == nullptr) continue;
      e.payload_body = mj_name2id(m, mjOBJ_BODY, fmt::format("payload{}", e.spec.index).c_str());
      TB_DEMAND(e.payload_body >= 0);
    }
  }

  // the chassis's orientation from the free joint's quaternion (fresh after a step, unlike
  // mjData's xmat, which mj_step1 computes at the start of the next)
  Eigen::Matrix3d Rotation() const {
    mjtNum R[9];
    mju_quat2Mat(R, d->qpos + chassis_qpos + 3);
    Eigen::Matrix3d out;
    out << R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8];
    return out;
  }
  Vec3 Origin() const {
    const mjtNum* q = d->qpos + chassis_qpos;
    return Vec3(q[0], q[1], q[2]);
  }
  // the free joint's velocity: the origin's in W, the angular one in the chassis frame
  Vec3 OriginVelocity() const {
    return Vec3(d->qvel[chassis_dof], d->qvel[chassis_dof + 1], d->qvel[chassis_dof + 2]);
  }
  Vec3 BodyRate() const {
    return Vec3(d->qvel[chassis_dof + 3], d->qvel[chassis_dof + 4], d->qvel[chassis_dof + 5]);
  }

  // one entry's view of the robot for its physics hooks (see BulletRobot's); `friction` and
  // `faults` are this step's, none while building
  class EntryPhysics final : public DisturbancePhysics {
   public:
    EntryPhysics(Impl& impl, Entry& entry, std::array<double, kParts>* friction,
                 std::array<DriveFaults, 2>* faults)
        : impl_(impl), entry_(entry), friction_(friction), faults_(faults) {}

    double dt_s() const override { return impl_.dt_s; }

    void PushChassis(const Vec3& vector, DisturbanceFrame frame, const Vec3& point_R,
                     bool impulse) override {
      // a force at the point is the force at the centre of mass and its moment about it; an
      // impulse is the force that gives it over this one step
      const Eigen::Matrix3d R = impl_.Rotation();
      const Vec3 f = InWorld(vector, frame, R) / (impulse ? impl_.dt_s : 1.0);
      const double r = impl_.config.model.geometry.wheel_radius_m;
      const Vec3 p_W = impl_.Origin() + R * (point_R - Vec3(0, 0, r));
      const Vec3 com_W(impl_.d->xipos + 3 * impl_.chassis);
      const Vec3 moment = (p_W - com_W).cross(f);
      mjtNum* x = impl_.d->xfrc_applied + 6 * impl_.chassis;
      for (int k = 0; k < 3; ++k) x[k] += f[k], x[3 + k] += moment[k];
    }

    void TwistChassis(const Vec3& vector, DisturbanceFrame frame, bool impulse) override {
      const Vec3 t = InWorld(vector, frame, impl_.Rotation()) / (impulse ? impl_.dt_s : 1.0);
      mjtNum* x = impl_.d->xfrc_applied + 6 * impl_.chassis;
      for (int k = 0; k < 3; ++k) x[3 + k] += t[k];
    }

    Eigen::Vector2d PartXY(int part) const override {
      TB_DEMAND(part >= 0 && part < kParts);
      const mjtNum* p = impl_.d->xpos + 3 * impl_.part_body[part];
      return Eigen::Vector2d(p[0], p[1]);
    }

    void SetFriction(int part, double friction, double lateral) override {
      // the loader refuses an anisotropic patch on this engine
      TB_DEMAND(friction_ != nullptr && part >= 0 && part < kParts && lateral == friction);
      (*friction_)[part] = friction;
    }

    DriveFaults& Faults(int wheel) override {
      TB_DEMAND(faults_ != nullptr && (wheel == kRight || wheel == kLeft));
      return (*faults_)[wheel];
    }

    void HoldPayload(bool on) override {
      // the payload body is always there, fixed to the chassis; it has its mass only while on
      const int body = entry_.payload_body;
      TB_DEMAND(body >= 0);
      const double mass = on ? entry_.kind->payload(entry_.spec).mass_kg : 0.0;
      const double side = 0.1;  // m, a compact load (the Bullet robot's box)
      const double i = mass * side * side / 6.0;
      if (impl_.m->body_mass[body] == mass) return;
      impl_.m->body_mass[body] = mass;
      for (int k = 0; k < 3; ++k) impl_.m->body_inertia[3 * body + k] = i;
      impl_.model_changed = true;
    }

    void AddStaticBox(const Pose2& pose, const Vec3& size_m) override {
      impl_.terrain_geoms += fmt::format(
          "    <geom type=\"box\" pos=\"{} {} {}\" quat=\"{}\" size=\"{} {} {}\" "
          "friction=\"1 0 0\"/>\n",
          N(pose.x_m), N(pose.y_m), N(0.5 * size_m.z()), YawQuat(pose.theta_rad),
          N(0.5 * size_m.x()), N(0.5 * size_m.y()), N(0.5 * size_m.z()));
    }

    void AddStaticHull(const Pose2& pose, const std::vector<Vec3>& points_m) override {
      // MuJoCo collides with a mesh's convex hull: the points are the hull's
      const std::string name = fmt::format("hull{}", impl_.hulls++);
      std::string vertices;
      for (const Vec3& p : points_m) {
        vertices +=
            fmt::format("{}{} {} {}", vertices.empty() ? "" : " ", N(p.x()), N(p.y()), N(p.z()));
      }
      impl_.terrain_assets +=
          fmt::format("    <mesh name=\"{}\" vertex=\"{}\"/>\n", name, vertices);
      impl_.terrain_geoms += fmt::format(
          "    <geom type=\"mesh\" mesh=\"{}\" pos=\"{} {} 0\" quat=\"{}\" friction=\"1 0 0\"/>\n",
          name, N(pose.x_m), N(pose.y_m), YawQuat(pose.theta_rad));
    }

   private:
    static Vec3 InWorld(const Vec3& v, DisturbanceFrame frame, const Eigen::Matrix3d& R) {
      return frame == DisturbanceFrame::kBody ? Vec3(R * v) : v;
    }

    Impl& impl_;
    Entry& entry_;
    std::array<double, kParts>* friction_;
    std::array<DriveFaults, 2>* faults_;
  };

  void ApplyDisturbances(double t, std::array<DriveFaults, 2>& faults) {
    const RobotModel& mo = config.model;
    std::array<double, kParts> friction = {mo.wheel_friction, mo.wheel_friction,
                                           mo.caster_friction};
    for (Entry& e : entries) {
      if (e.kind->physics == nullptr) continue;
      EntryPhysics physics(*this, e, &friction, &faults);
      e.kind->physics(e.spec, t, e.state, physics);
    }
    for (int i = 0; i < kParts; ++i) {
      if (friction[i] == friction_now[i]) continue;
      m->geom_friction[3 * part_geom[i]] = friction[i];
      model_changed = true;
    }
    friction_now = friction;
  }

  // a step that MuJoCo had to reset (a non-finite acceleration) or could not hold every
  // contact for ends the simulation: the run fails with why
  void CheckWarnings() {
    if (!failure.empty()) return;
    const double t = static_cast<double>(step_count) * dt_s;
    for (const auto& [warning, what] :
         {std::pair{mjWARN_BADQACC, "a non-finite acceleration (the step was unstable)"},
          std::pair{mjWARN_BADQVEL, "a non-finite velocity"},
          std::pair{mjWARN_BADQPOS, "a non-finite position"},
          std::pair{mjWARN_CONTACTFULL, "more contacts than the model holds"},
          std::pair{mjWARN_CNSTRFULL, "more constraints than the model holds"}}) {
      if (d->warning[warning].number > 0) {
        failure = fmt::format("mujoco: {} at t = {:.6g} s", what, t);
        return;
      }
    }
  }

  std::array<double, 2> WheelAngles() const {
    return {d->qpos[wheel_qpos[kRight]], d->qpos[wheel_qpos[kLeft]]};
  }
};

MujocoRobot::MujocoRobot(const MujocoRobotConfig& config) : impl_(std::make_unique<Impl>(config)) {}

MujocoRobot::~MujocoRobot() = default;

const std::string& MujocoRobot::Mjcf() const { return impl_->mjcf; }

void MujocoRobot::Step(double dt_s) {
  Impl& s = *impl_;
  TB_DEMAND(std::abs(dt_s - s.dt_s) <= 1e-12 * s.dt_s);
  // positions and velocities first (mj_step1), so that the hooks read this step's state;
  // forces, the solve and the integration after (mj_step2): one Euler step, as mj_step
  mj_step1(s.m, s.d);
  mju_zero(s.d->xfrc_applied, 6 * s.m->nbody);
  std::array<DriveFaults, 2> faults{};
  if (!s.entries.empty()) {
    s.model_changed = false;
    s.ApplyDisturbances(static_cast<double>(s.step_count) * s.dt_s, faults);
    // a new friction or mass acts in this very step, as it does in the Bullet world: mj_step1
    // made this step's contacts and mass matrix with the old ones, so they are made again
    if (s.model_changed) mj_step1(s.m, s.d);
  }
  // the written wheel speeds are the velocity loops' set-points; a hinge's generalised force
  // turns the wheel one way and the chassis the other
  for (int i : {kRight, kLeft}) {
    const double target = i == kRight ? s.command.right_radps : s.command.left_radps;
    s.d->qfrc_applied[s.wheel_dof[i]] =
        s.drives[i].Step(target, s.d->qvel[s.wheel_dof[i]], s.dt_s, faults[i]);
  }
  mj_step2(s.m, s.d);
  ++s.step_count;
  // MuJoCo checks the new positions and velocities only at the next step's start: check them
  // now, so that a step gone bad fails the run here and never reaches the sensors
  mj_checkPos(s.m, s.d);
  mj_checkVel(s.m, s.d);
  s.CheckWarnings();
  if (s.failure.empty()) s.sensors.Update(s.WheelAngles(), s.BodyRate().z());
}

void MujocoRobot::StepMujocoOnly() {
  // no drive torque and no disturbance: the world coasts, as the Bullet world does in
  // BulletRobot::StepBulletOnly (Bullet clears its forces after every step)
  mju_zero(impl_->d->qfrc_applied, impl_->m->nv);
  mju_zero(impl_->d->xfrc_applied, 6 * impl_->m->nbody);
  mj_step(impl_->m, impl_->d);
}

Pose2 MujocoRobot::GroundTruthPose() const {
  const Eigen::Matrix3d R = impl_->Rotation();
  const Vec3 p = impl_->Origin();
  return Pose2{p.x(), p.y(), std::atan2(R(1, 0), R(0, 0))};
}

Twist2 MujocoRobot::GroundTruthTwist() const {
  const Eigen::Matrix3d R = impl_->Rotation();
  return Twist2{impl_->OriginVelocity().dot(R.col(0)), (R * impl_->BodyRate()).z()};
}

PlantTelemetry MujocoRobot::Telemetry() const {
  const Impl& s = *impl_;
  PlantTelemetry t;
  const Eigen::Matrix3d R = s.Rotation();
  const Vec3 omega_W = R * s.BodyRate();
  const double r = s.config.model.geometry.wheel_radius_m;
  const double b = 0.5 * s.config.model.geometry.track_m;
  for (int i : {kRight, kLeft}) {
    t.motor_torque_nm[i] = s.drives[i].motor_torque_nm();
    // the tyre's surface speed against the ground speed of the wheel centre
    const Vec3 centre_offset = R * Vec3(0.0, i == kRight ? -b : b, 0.0);
    const Vec3 v_centre = s.OriginVelocity() + omega_W.cross(centre_offset);
    const double v_x = v_centre.dot(R.col(0));
    const double surface = (omega_W.dot(R.col(1)) + s.d->qvel[s.wheel_dof[i]]) * r;
    t.slip_ratio[i] = SlipRatio(surface, v_x);
    t.lateral_slip_mps[i] = v_centre.dot(R.col(1));
  }
  return t;
}

HalStatus MujocoRobot::DoDeactivate() {
  impl_->command = {};
  return HalStatus::Ok();
}

HalStatus MujocoRobot::DoRead(double t_s, SensorState& s) {
  impl_->sensors.Read(t_s, s);
  if (!impl_->failure.empty()) return HalStatus::Error(impl_->failure);
  return HalStatus::Ok();
}

HalStatus MujocoRobot::DoWrite(double /*t_s*/, const WheelSpeeds& command) {
  return HoldWheelCommand(command, impl_->command);
}

}  // namespace twistbench
