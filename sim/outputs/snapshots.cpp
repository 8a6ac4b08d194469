#include "sim/outputs/snapshots.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "render/image.hpp"
#include "sim/disturbances/disturbance_kind.hpp"
#include "sim/io/csv.hpp"
#include "sim/io/read_file.hpp"
#include "sim/loader/yaml_tree.hpp"

namespace twistbench::snapshots {

namespace fs = std::filesystem;
namespace tbr = twistbench::render;

namespace {

// colours of the flat layers and the solids
constexpr tbr::Rgba kDesiredColour{0.12f, 0.12f, 0.12f, 1.0f};
constexpr tbr::Rgba kTrueColour{0.10f, 0.35f, 0.90f, 1.0f};
constexpr tbr::Rgba kOdometryColour{0.95f, 0.55f, 0.10f, 1.0f};
constexpr tbr::Rgba kSlipperyColour{0.55f, 0.78f, 0.95f, 0.6f};
constexpr tbr::Rgba kGrippyColour{0.85f, 0.70f, 0.30f, 0.6f};
constexpr tbr::Rgba kSlopeColour{0.60f, 0.60f, 0.66f, 0.7f};
constexpr tbr::Rgba kObstacleColour{0.55f, 0.55f, 0.60f, 1.0f};
constexpr tbr::Rgba kPushColour{1.0f, 0.45f, 0.0f, 1.0f};
constexpr double kPushArrowLength_m = 0.5;
constexpr double kDesiredDash_m = 0.10;       // dash (and gap) of the desired path
constexpr double kOdometryDash_m = 0.06;      // dash (and gap) of the odometry trail
constexpr double kTopMargin_m = 0.8;          // around the run in a top view: the robot and 0.5 m
constexpr double kPushArrowStandoff_m = 0.3;  // tip this far from the point: outside the body

tbr::PlanarPose Planar(const Pose2& p) { return tbr::PlanarPose{p.x_m, p.y_m, p.theta_rad}; }

// true when entry `index` acted in the row
bool IsActive(const std::vector<int>& active, int index) {
  return std::find(active.begin(), active.end(), index) != active.end();
}

// the colour of a region on the floor
tbr::Rgba RegionColour(RegionStyle style) {
  switch (style) {
    case RegionStyle::kSlippery:
      return kSlipperyColour;
    case RegionStyle::kGrippy:
      return kGrippyColour;
    case RegionStyle::kSlope:
      return kSlopeColour;
  }
  return kSlopeColour;
}

// the terrain of the scenario, as each type marks it (friction patches as regions, ramps as a
// flat top with two slope footprints, bumps as boxes)
void AddTerrain(const Scenario& scenario, tbr::Scene& scene) {
  TerrainMarks marks;
  for (const DisturbanceSpec& d : scenario.disturbances) {
    const DisturbanceKind& kind = KindOf(d.type);
    if (kind.terrain_marks != nullptr) {
      kind.terrain_marks(d, scenario.robot.model.wheel_friction, marks);
    }
  }
  for (TerrainMarks::Region& region : marks.regions) {
    scene.regions.push_back({std::move(region.polygon_m), RegionColour(region.style)});
  }
  for (const TerrainMarks::Box& box : marks.obstacles) {
    scene.obstacles.push_back({box.centre_m, box.size_m, box.yaw_rad, kObstacleColour});
  }
}

// an arrow for each push acting in the row's period, pointing at the point of application
// and stopping short of it, so that its head shows beside the robot
void AddPushes(const Scenario& scenario, const TrackRow& row, tbr::Scene& scene) {
  if (row.active.empty()) return;
  const Pose2& pose = row.true_pose;
  for (const DisturbanceSpec& d : scenario.disturbances) {
    const DisturbanceKind& kind = KindOf(d.type);
    if (kind.push == nullptr || !IsActive(row.active, d.index)) continue;
    const PushMark push = kind.push(d, pose, row.t_s);
    Eigen::Vector3d direction = push.direction_W;
    if (!(direction.norm() > 0.0)) continue;
    direction.normalize();
    const Eigen::Vector2d point_xy =
        Eigen::Vector2d(pose.x_m, pose.y_m) + Rotated(pose.theta_rad, push.point_R.head<2>());
    const Eigen::Vector3d tip =
        Eigen::Vector3d(point_xy.x(), point_xy.y(), std::max(push.point_R.z(), 0.05)) -
        kPushArrowStandoff_m * direction;
    tbr::Arrow arrow;
    arrow.origin_m = tip - kPushArrowLength_m * direction;
    arrow.direction = direction;
    arrow.length_m = kPushArrowLength_m;
    arrow.shaft_radius_m = 0.02;
    arrow.colour = kPushColour;
    scene.arrows.push_back(arrow);
  }
}

// `line` cut into dashes of `dash_m` with gaps of the same length along its arc length, each a
// solid polyline (GL's line stipple depends on the frames drawn before; dashes in metres do not)
void AddDashed(const tbr::Polyline& line, double dash_m, std::vector<tbr::Polyline>& out) {
  const std::vector<Eigen::Vector2d>& p = line.points_m;
  if (p.size() < 2) return;
  tbr::Polyline piece{{}, line.colour, line.width_px, false};
  double s = 0.0;  // arc length from the start of the current dash-gap period
  bool on = true;
  piece.points_m.push_back(p[0]);
  for (std::size_t i = 1; i < p.size(); ++i) {
    Eigen::Vector2d from = p[i - 1];
    double left = (p[i] - from).norm();
    const Eigen::Vector2d along =
        left > 0.0 ? Eigen::Vector2d((p[i] - from) / left) : Eigen::Vector2d::Zero();
    // switch between dash and gap wherever the period ends within this segment
    while (left > 0.0 && s + left >= dash_m) {
      const double step = dash_m - s;
      from += step * along;
      left -= step;
      s = 0.0;
      if (on) {
        piece.points_m.push_back(from);
        out.push_back(piece);
      }
      piece.points_m.assign(1, from);
      on = !on;
    }
    s += left;
    if (on) piece.points_m.push_back(p[i]);
  }
  if (on && piece.points_m.size() >= 2) out.push_back(piece);
}

// a field of log.csv as a double (shortest round-trip text: the recorded value exactly)
bool ParseDouble(std::string_view text, double& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end;
}

}  // namespace

std::vector<TrackRow> TrackFromRun(const RunResult& result) {
  std::vector<TrackRow> rows;
  rows.reserve(result.rows.size());
  for (const LogRow& r : result.rows) {
    rows.push_back({r.t_s, r.true_pose, r.odometry_pose, r.reference.pose, r.active});
  }
  return rows;
}

TrackReadResult ReadTrack(const fs::path& log_csv) {
  TrackReadResult result;
  // a FIFO or a device is never read: it may never answer, or never end
  if (std::string why = RegularFileProblem(log_csv, kMaxLogFileBytes, "a log"); !why.empty()) {
    result.error = fmt::format("{}: {}", log_csv.string(), why);
    return result;
  }
  std::ifstream in(log_csv, std::ios::binary);
  if (!in) {
    result.error = fmt::format("{}: cannot be read", log_csv.string());
    return result;
  }
  std::string line;
  if (!std::getline(in, line)) {
    result.error = fmt::format("{}: empty file", log_csv.string());
    return result;
  }
  // the columns by name
  std::map<std::string, std::size_t, std::less<>> index;
  const std::vector<std::string> header = csv::SplitLineTexts(line);
  for (std::size_t i = 0; i < header.size(); ++i) index.emplace(header[i], i);
  constexpr const char* kPoseColumns[] = {
      "t_s",  "x_m",  "y_m",       "theta_rad", "x_odom_m", "y_odom_m", "theta_odom_rad",
      "xd_m", "yd_m", "thetad_rad"};
  std::vector<std::size_t> columns;
  std::string missing;
  for (const char* name : kPoseColumns) {
    const auto it = index.find(name);
    if (it == index.end()) {
      missing += missing.empty() ? name : std::string(", ") + name;
    } else {
      columns.push_back(it->second);
    }
  }
  const auto active = index.find("active_disturbances");
  if (active == index.end())
    missing += missing.empty() ? "active_disturbances" : ", active_disturbances";
  if (!missing.empty()) {
    result.error = fmt::format("{}:1: missing columns {}", log_csv.string(), missing);
    return result;
  }
  // one row per line; blank lines are skipped
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const std::vector<csv::Field> fields = csv::SplitLine(line);
    if (fields.size() != header.size()) {
      result.error = fmt::format("{}:{}: expected {} fields (got {})", log_csv.string(), line_no,
                                 header.size(), fields.size());
      return result;
    }
    double v[std::size(kPoseColumns)];
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const csv::Field& field = fields[columns[c]];
      if (!ParseDouble(field.text, v[c]) || !std::isfinite(v[c])) {
        result.error = fmt::format(
            "{}:{}:{}: {}: expected a finite number (got {})", log_csv.string(), line_no,
            field.column, kPoseColumns[c],
            field.text.empty() ? std::string("nothing") : yaml_read::Excerpt(field.text));
        return result;
      }
    }
    if (!result.rows.empty() && !(v[0] > result.rows.back().t_s)) {
      result.error = fmt::format(
          "{}:{}:{}: t_s: times must increase from row to row (got {} "
          "after {})",
          log_csv.string(), line_no, fields[columns[0]].column, v[0], result.rows.back().t_s);
      return result;
    }
    // active_disturbances: indices joined by '+'
    std::vector<int> acting;
    const std::string_view joined = fields[active->second].text;
    for (std::size_t from = 0; from < joined.size();) {
      const std::size_t to = std::min(joined.find('+', from), joined.size());
      int entry = 0;
      const auto [end, err] = std::from_chars(joined.data() + from, joined.data() + to, entry);
      if (err != std::errc() || end != joined.data() + to) {
        result.error = fmt::format(
            "{}:{}:{}: active_disturbances: expected indices joined by + "
            "(got {})",
            log_csv.string(), line_no, fields[active->second].column, yaml_read::Excerpt(joined));
        return result;
      }
      acting.push_back(entry);
      from = to + 1;
    }
    result.rows.push_back({v[0], Pose2{v[1], v[2], v[3]}, Pose2{v[4], v[5], v[6]},
                           Pose2{v[7], v[8], v[9]}, std::move(acting)});
  }
  if (result.rows.empty()) result.error = fmt::format("{}: no rows", log_csv.string());
  return result;
}

fs::path MeshPath(const Scenario& scenario) {
  return scenario.robot.model_file.parent_path() / "pioneer3dx.obj";
}

std::vector<Eigen::Vector2d> DesiredPath(const Scenario& scenario, double step_s) {
  const std::unique_ptr<Reference> reference = MakeReference(scenario.reference);
  std::vector<Eigen::Vector2d> path;
  const auto n = static_cast<long>(std::floor(scenario.duration_s / step_s + 1e-9));
  for (long k = 0; k <= n; ++k) {
    const Pose2 p = reference->Sample(static_cast<double>(k) * step_s).pose;
    path.emplace_back(p.x_m, p.y_m);
  }
  return path;
}

std::vector<double> SnapshotTimes(const SnapshotSpec& spec, double duration_s) {
  if (!(spec.every_s > 0.0)) return spec.times_s;
  std::vector<double> times;
  const auto n = static_cast<long>(std::floor(duration_s / spec.every_s + 1e-9));
  for (long k = 0; k <= n; ++k) times.push_back(static_cast<double>(k) * spec.every_s);
  return times;
}

std::optional<std::size_t> NearestRow(const std::vector<TrackRow>& rows, double t_s,
                                      double period_s) {
  if (rows.empty() || !std::isfinite(t_s)) return std::nullopt;
  const double slack = 0.5 * period_s + 1e-9;
  if (t_s < rows.front().t_s - slack || t_s > rows.back().t_s + slack) return std::nullopt;
  // the first row at or after t, against the one before it
  const auto after = std::lower_bound(rows.begin(), rows.end(), t_s,
                                      [](const TrackRow& r, double t) { return r.t_s < t; });
  if (after == rows.end()) return rows.size() - 1;
  const auto i = static_cast<std::size_t>(after - rows.begin());
  if (i > 0 && t_s - rows[i - 1].t_s <= after->t_s - t_s) return i - 1;
  return i;
}

const char* CameraName(SnapshotCamera camera) {
  switch (camera) {
    case SnapshotCamera::kTop:
      return "top";
    case SnapshotCamera::kChase:
      return "chase";
    case SnapshotCamera::kFree:
      return "free";
  }
  return "?";
}

std::string SnapshotFileName(double t_s, SnapshotCamera camera) {
  return fmt::format("t{:05.1f}s_{}.png", t_s, CameraName(camera));
}

tbr::Scene BuildScene(const Scenario& scenario, const std::vector<Eigen::Vector2d>& desired,
                      const std::vector<TrackRow>& rows, std::size_t row, const SnapshotSpec& view,
                      const fs::path& mesh) {
  tbr::Scene scene;
  scene.width_px = view.size_px[0];
  scene.height_px = view.size_px[1];

  // terrain under the paths
  AddTerrain(scenario, scene);

  // the desired path over the whole run, the trails up to this row
  tbr::Polyline desired_line{desired, kDesiredColour, 2.0f, false};
  tbr::Polyline true_line{{}, kTrueColour, 2.5f, false};
  tbr::Polyline odometry_line{{}, kOdometryColour, 1.5f, false};
  for (std::size_t k = 0; k <= row && k < rows.size(); ++k) {
    true_line.points_m.emplace_back(rows[k].true_pose.x_m, rows[k].true_pose.y_m);
    odometry_line.points_m.emplace_back(rows[k].odometry_pose.x_m, rows[k].odometry_pose.y_m);
  }
  AddDashed(desired_line, kDesiredDash_m, scene.polylines);
  AddDashed(odometry_line, kOdometryDash_m, scene.polylines);
  scene.polylines.push_back(true_line);

  // the robot, then the virtual robot as a ghost
  const TrackRow& now = rows.at(row);
  scene.robots.push_back({Planar(now.true_pose), mesh.string()});
  tbr::RobotInstance ghost{Planar(now.reference_pose), mesh.string()};
  ghost.ghost = true;
  scene.robots.push_back(ghost);

  AddPushes(scenario, now, scene);

  // the camera; a top view frames the whole run (every row of both trails)
  switch (view.camera) {
    case SnapshotCamera::kTop: {
      // the terrain, the desired path and every pose of the run, with room for the robot
      tbr::Scene fixed;
      fixed.regions = scene.regions;
      fixed.obstacles = scene.obstacles;
      fixed.polylines = {desired_line};
      Eigen::AlignedBox2d bounds = tbr::ContentBounds(fixed);
      for (const TrackRow& r : rows) {
        for (const Pose2* p : {&r.true_pose, &r.odometry_pose, &r.reference_pose}) {
          bounds.extend(Eigen::Vector2d(p->x_m, p->y_m));
        }
      }
      scene.camera = tbr::TopDownCamera(
          bounds, kTopMargin_m,
          static_cast<double>(view.size_px[0]) / static_cast<double>(view.size_px[1]));
      break;
    }
    case SnapshotCamera::kChase:
      scene.camera = tbr::ChaseCamera(Planar(now.true_pose));
      break;
    case SnapshotCamera::kFree:
      scene.camera = tbr::FreeCamera(view.eye_m, view.target_m, Eigen::Vector3d::UnitZ(),
                                     view.fov_rad * 180.0 / std::numbers::pi);
      break;
  }
  return scene;
}

std::string RenderSnapshot(const Scenario& scenario, const std::vector<Eigen::Vector2d>& desired,
                           const std::vector<TrackRow>& rows, double t_s, const SnapshotSpec& view,
                           const fs::path& png_path, tbr::Renderer& renderer, bool* write_failed) {
  const auto cannot_write = [&](std::string why) {
    if (write_failed != nullptr) *write_failed = true;
    return why;
  };
  const std::optional<std::size_t> row = NearestRow(rows, t_s, scenario.controller.period_s);
  if (!row) {
    if (rows.empty()) return "the log has no rows";
    return fmt::format("t = {} s is outside the log ({} .. {} s)", t_s, rows.front().t_s,
                       rows.back().t_s);
  }
  const tbr::Scene scene = BuildScene(scenario, desired, rows, *row, view, MeshPath(scenario));
  std::error_code ec;
  if (!png_path.parent_path().empty()) fs::create_directories(png_path.parent_path(), ec);
  if (ec) {
    return cannot_write(
        fmt::format("cannot create {}: {}", png_path.parent_path().string(), ec.message()));
  }
  // llvmpipe draws thin lines slightly differently in a context's very first frame: that frame
  // is drawn and dropped, so an image depends on its scene alone and `twistbench render`
  // reproduces a run's snapshot pixel for pixel
  if (renderer.gl_description().empty()) {
    if (std::string error = renderer.Render(scene).error; !error.empty()) return error;
  }
  const tbr::RenderResult image = renderer.Render(scene);
  if (!image.ok()) return image.error;
  if (std::string error = tbr::WritePng(image.image, png_path); !error.empty()) {
    return cannot_write(std::move(error));
  }
  return {};
}

SnapshotsResult WriteSnapshots(const Scenario& scenario, const std::vector<TrackRow>& rows,
                               const fs::path& run_dir, tbr::Renderer& renderer) {
  SnapshotsResult result;
  if (!scenario.snapshots) return result;
  const SnapshotSpec& spec = *scenario.snapshots;
  const std::vector<Eigen::Vector2d> desired = DesiredPath(scenario);
  const fs::path dir = run_dir / "snapshots";
  for (const double t : SnapshotTimes(spec, scenario.duration_s)) {
    // a run that ended early has no rows for the later times
    if (!rows.empty() && !NearestRow(rows, t, scenario.controller.period_s)) {
      result.skipped.push_back(fmt::format("t = {} s (the run ended at {} s)", t, rows.back().t_s));
      continue;
    }
    const fs::path file = dir / SnapshotFileName(t, spec.camera);
    if (std::string error =
            RenderSnapshot(scenario, desired, rows, t, spec, file, renderer, &result.write_failed);
        !error.empty()) {
      result.error = std::move(error);
      return result;
    }
    result.files.push_back(file);
  }
  return result;
}

}  // namespace twistbench::snapshots
