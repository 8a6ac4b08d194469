#pragma once
/// Snapshots of a run: scenes built from a run's recorded rows (in the run, from RunResult; later,
/// from RUN_DIR/log.csv) and drawn by the off-screen renderer. The simulator never sees them,
/// so taking snapshots cannot change the log. One scene builder serves `twistbench run` and
/// `twistbench render`.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "controller/types.hpp"
#include "render/renderer.hpp"
#include "render/scene.hpp"
#include "sim/run/runner.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench::snapshots {

/// One control period as a snapshot needs it (a subset of log.csv's columns).
struct TrackRow {
  double t_s = 0.0;         ///< t_k
  Pose2 true_pose;          ///< x_m, y_m, theta_rad
  Pose2 odometry_pose;      ///< x_odom_m, y_odom_m, theta_odom_rad
  Pose2 reference_pose;     ///< xd_m, yd_m, thetad_rad: the virtual robot
  std::vector<int> active;  ///< active_disturbances: the indices of the entries acting
};

/// The rows of a finished run, as recorded.
std::vector<TrackRow> TrackFromRun(const RunResult& result);

/// The rows of a log.csv, read by column name, or why not ("FILE: ...").
struct TrackReadResult {
  std::vector<TrackRow> rows;
  std::string error;  ///< empty on success
  bool ok() const { return error.empty(); }
};
TrackReadResult ReadTrack(const std::filesystem::path& log_csv);

/// The robot mesh: pioneer3dx.obj in the folder of the scenario's model file.
std::filesystem::path MeshPath(const Scenario& scenario);

/// The virtual robot's path over the whole run, sampled every `step_s` from the scenario's
/// reference.
std::vector<Eigen::Vector2d> DesiredPath(const Scenario& scenario, double step_s = 0.1);

/// The times a spec asks for, in order: times_s as given, or 0, every_s, 2 every_s, ...
/// up to duration_s.
std::vector<double> SnapshotTimes(const SnapshotSpec& spec, double duration_s);

/// The row nearest to `t_s` (the earlier one on a tie); nothing when `t_s` lies more than half
/// a period (`period_s`) outside the rows' times or there are no rows.
std::optional<std::size_t> NearestRow(const std::vector<TrackRow>& rows, double t_s,
                                      double period_s);

/// "top", "chase", "free".
const char* CameraName(SnapshotCamera camera);

/// "t030.0s_top.png": the time with one decimal, zero-padded to three integer digits.
std::string SnapshotFileName(double t_s, SnapshotCamera camera);

/// The scene of row `row` of `rows`: the desired path, the true and odometry trails up to the
/// row, the robot at its true pose, the virtual robot as a ghost at the reference pose, the
/// scenario's friction patches (regions), ramps and bumps (obstacles), arrows for the pushes
/// acting in that period, seen from `view`'s camera at `view`'s size (its times are ignored).
/// A top camera frames the whole run, so every snapshot of a run has the same framing.
render::Scene BuildScene(const Scenario& scenario, const std::vector<Eigen::Vector2d>& desired,
                         const std::vector<TrackRow>& rows, std::size_t row,
                         const SnapshotSpec& view, const std::filesystem::path& mesh);

/// Renders the row nearest to `t_s` into `png_path`. Returns an empty string or the reason
/// there is no image ("render: mesh FILE: no such file", "t = 80 s is outside the log ...");
/// `write_failed`, when given, is set when the reason is the file that could not be written.
std::string RenderSnapshot(const Scenario& scenario, const std::vector<Eigen::Vector2d>& desired,
                           const std::vector<TrackRow>& rows, double t_s, const SnapshotSpec& view,
                           const std::filesystem::path& png_path, render::Renderer& renderer,
                           bool* write_failed = nullptr);

/// What WriteSnapshots did.
struct SnapshotsResult {
  std::vector<std::filesystem::path> files;  ///< written, in time order
  std::vector<std::string> skipped;          ///< times past the end of a run that ended early
  std::string error;                         ///< why the rest were not written (empty: none)
  /// the error is a file that could not be written (a full disk), not a scene that could not
  /// be drawn (no mesh, no GL)
  bool write_failed = false;
};

/// Writes every snapshot of `scenario.snapshots` into `run_dir`/snapshots/. Stops at the first
/// render error (a missing mesh, no GL): the images before it stay.
SnapshotsResult WriteSnapshots(const Scenario& scenario, const std::vector<TrackRow>& rows,
                               const std::filesystem::path& run_dir, render::Renderer& renderer);

}  // namespace twistbench::snapshots
