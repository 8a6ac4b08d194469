#include "serve_command.hpp"

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_checks.hpp"
#include "controller/error_model.hpp"
#include "sim/arcos/arcos_server.hpp"
#include "sim/io/atomic_file.hpp"
#include "sim/loader/scenario_loader.hpp"
#include "sim/run/recorder.hpp"
#include "sim/run/runner.hpp"
#include "stop_signal.hpp"

namespace twistbench::cli {

namespace {

constexpr int kExitOk = 0;
constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;

}  // namespace

struct ServeCommand {
  CLI::App* serve = nullptr;
  std::string scenario_file, out_dir, bind = "127.0.0.1";
  std::vector<std::string> sets;
  int port = 8101;
  double speed = 1.0;
  bool lockstep = false;
  double handshake_timeout_s = 10.0;
  double idle_timeout_s = 30.0;
  long max_rows = arcos::kMaxRecordSamples;
  bool quiet = false;
};

std::shared_ptr<ServeCommand> AddServeCommand(CLI::App& app) {
  auto c = std::make_shared<ServeCommand>();
  c->serve = app.add_subcommand(
      "serve", "Serve the scenario's simulated robot over ARCOS (TCP) for ARIA programs");
  c->serve
      ->add_option("SCENARIO", c->scenario_file,
                   "Scenario YAML file of a simulated backend (" +
                       BackendsTaking(schema::Backends::Simulated()) + ")")
      ->required();
  c->serve->add_option("--port", c->port, "TCP port (0: any free port; default 8101)")
      ->check(CLI::Range(0, 65535));
  c->serve->add_option("--bind", c->bind, "Address to listen on (default 127.0.0.1)");
  CLI::Option* speed =
      c->serve
          ->add_option("--speed", c->speed, "Simulated seconds per wall-clock second (default 1)")
          ->check(FinitePositive());
  c->serve
      ->add_flag("--lockstep", c->lockstep,
                 "No wall clock: after each SIP the robot waits for the client's PULSE, then "
                 "advances one SIP period (for robot.arcos.clock: lockstep)")
      ->excludes(speed);
  c->serve
      ->add_option("--out", c->out_dir,
                   "Output folder (default runs/serve_NAME), checked before serving")
      ->check(NonEmptyPath());
  c->serve
      ->add_option("--handshake-timeout-s", c->handshake_timeout_s,
                   "Close a connection not open (SYNC0/1/2, OPEN) this many wall-clock seconds "
                   "after it connected or sent CLOSE (default 10)")
      ->check(FinitePositive());
  c->serve
      ->add_option("--idle-timeout-s", c->idle_timeout_s,
                   "Close a client that sends no packet (not even PULSE) for this many "
                   "wall-clock seconds (default 30)")
      ->check(FinitePositive());
  c->serve
      ->add_option("--max-rows", c->max_rows,
                   "Most rows the record keeps, one per SIP (default and at most 1000000); the "
                   "serve ends there and writes them")
      ->check(CLI::Range(1L, arcos::kMaxRecordSamples));
  c->serve->add_option("--set", c->sets, "Override a scalar: key.path=value (repeatable)")
      ->allow_extra_args(false);
  c->serve->add_flag("-q,--quiet", c->quiet, "Print no summary");
  return c;
}

std::optional<int> RunServeCommand(const ServeCommand& c) {
  if (!c.serve->parsed()) return std::nullopt;
  LoadResult loaded = LoadScenario(c.scenario_file, c.sets);
  if (!loaded.errors.empty()) {
    for (const ConfigError& e : loaded.errors) fmt::print(stderr, "{}\n", e.Format());
    fmt::print(stderr, "twistbench: {} error{} in {}; nothing was run\n", loaded.errors.size(),
               loaded.errors.size() == 1 ? "" : "s", c.scenario_file);
    return kExitBadInput;
  }
  const Scenario& sc = *loaded.scenario;
  if (!IsSimulated(sc.robot.backend)) {
    fmt::print(stderr,
               "twistbench serve: {}: robot.backend is {}; serve needs a simulated robot ({})\n",
               c.scenario_file, BackendName(sc.robot.backend),
               BackendsTaking(schema::Backends::Simulated()));
    return kExitBadInput;
  }
  const std::filesystem::path dir = !c.out_dir.empty()
                                        ? std::filesystem::path(c.out_dir)
                                        : std::filesystem::path("runs") / ("serve_" + sc.name);
  if (std::string why = CheckWritableFolder(dir, RunFolderEntries()); !why.empty()) {
    fmt::print(stderr, "twistbench serve: --out{}: {}; nothing was served\n",
               c.out_dir.empty() ? " (not given)" : "", why);
    return kExitBadInput;
  }

  // the world: the scenario's backend with its disturbances, behind the ARCOS firmware
  Backend backend = MakeBackend(sc, /*with_firmware=*/false);
  arcos::ServerConfig config;
  config.bind_address = c.bind;
  config.port = c.port;
  config.speed = c.speed;
  config.lockstep = c.lockstep;
  config.duration_s = sc.duration_s;
  config.physics_dt_s = 1.0 / sc.physics_rate_hz;
  config.handshake_timeout_s = c.handshake_timeout_s;
  config.idle_timeout_s = c.idle_timeout_s;
  config.max_samples = c.max_rows;
  const RobotModel& model = sc.robot.model;
  config.firmware.geometry = model.geometry;
  // the firmware's ramps and caps are the ARCOS firmware's here, so the backend is built
  // without its own; `robot.firmware: ideal` serves set-points at once and uncapped until the
  // client sends SETA/SETRA/SETV/SETRV
  config.firmware.limits = sc.robot.firmware.limits;
  if (sc.robot.firmware.ideal) {
    const double unlimited = std::numeric_limits<double>::infinity();
    FirmwareLimits& l = config.firmware.limits;
    l.trans_accel_mps2 = l.trans_decel_mps2 = l.rot_accel_radps2 = l.rot_decel_radps2 = unlimited;
    l.trans_vel_max_mps = l.rot_vel_max_radps = unlimited;
  }
  config.firmware.robot_name = sc.name;
  arcos::ArcosServer server(config, *backend.robot, *backend.plant);
  if (HalStatus st = server.Listen(); !st.ok) {
    fmt::print(stderr, "twistbench serve: {}\n", st.message);
    return kExitBadInput;
  }
  const std::string clock =
      c.lockstep ? std::string("in lockstep") : fmt::format("{:g} x real time", c.speed);
  std::printf("twistbench serve: listening on %s:%d (ARCOS, %s, %g s from OPEN)\n", c.bind.c_str(),
              server.port(), clock.c_str(), sc.duration_s);
  std::fflush(stdout);

  // the record: one row per SIP, measured against the scenario's reference as any run
  const std::unique_ptr<Reference> reference = MakeReference(sc.reference);
  const double true_d_m =
      sc.parameter_errors.d ? sc.parameter_errors.d->Apply(sc.controller.d_m) : sc.controller.d_m;
  ErrorModel truth(sc.formation, true_d_m);
  RunResult result;
  // the client drives: serve cannot stop it, but a lost robot makes the record's status
  LostDetector lost(sc.limits, sc.formation.Lh_d_m);
  std::string lost_reason;
  const auto on_sample = [&](const arcos::ServerSample& s) {
    LogRow row;
    row.t_s = s.t_s;
    row.true_pose = s.true_pose;
    row.feedback_pose = s.reported_pose;
    row.odometry_pose = s.reported_pose;
    row.telemetry = s.telemetry;
    row.robot_twist = s.true_twist;
    row.reference = reference->Sample(s.t_s);
    row.true_error = truth.Evaluate(s.true_pose, row.reference);
    row.control.error = row.true_error;
    row.control.command_unsaturated = s.setpoint;
    row.control.command = s.commanded;
    row.control.wheels = s.wheels;
    if (std::string why = lost.Check(s.t_s, row.true_error.e(0));
        !why.empty() && lost_reason.empty()) {
      lost_reason = std::move(why);
    }
    result.rows.push_back(row);
  };
  HalStatus served;
  {
    const StopOnSignal signals;
    served = server.Serve(on_sample, signals.stop());
  }
  if (!served.ok) {
    result.status = RunStatus::kFailed;
    result.reason = served.message;
  } else if (result.rows.empty()) {
    result.status = RunStatus::kFailed;
    result.reason = "no client opened the connection";
  } else if (!lost_reason.empty()) {
    result.status = RunStatus::kLost;
    result.reason = lost_reason;
  }
  if (server.stats().record_full) {
    const std::string cut =
        fmt::format("the record reached --max-rows = {} at t = {:g} s of duration_s = {:g} s",
                    c.max_rows, result.rows.back().t_s, sc.duration_s);
    fmt::print(stderr, "twistbench serve: {}; serve ended, writing what was recorded\n", cut);
    if (result.reason.empty()) result.reason = cut;
  }
  std::vector<PeriodRecord> records;
  for (const LogRow& row : result.rows) {
    records.push_back(
        {row.t_s, {row.true_error.e(0), row.true_error.e(1)}, {}, row.control.command, false});
  }
  result.metrics = ComputeMetrics(records, sc.metrics, config.sip_period_s);
  result.feedback_metrics = result.metrics;
  result.warnings = RunWarnings(sc, result.rows);
  if (std::string err = WriteRunOutputs(dir, sc, loaded.effective_yaml, result); !err.empty()) {
    fmt::print(stderr, "twistbench: {}\n", err);
    return kExitRunFailed;
  }
  const arcos::ServerStats& st = server.stats();
  if (!c.quiet) {
    fmt::print(
        "twistbench serve: {}{}; {} SIPs, {} session(s), {} refused, {} handshake and {} idle "
        "timeouts; dropped: {} bad checksums, {} bad counts, {} truncated, {} stray bytes; {} "
        "unknown commands, {} watchdog stops\n  log: {}\n",
        RunStatusName(result.status),
        result.status == RunStatus::kOk ? "" : " (" + result.reason + ")", st.sips_sent,
        st.sessions, st.refused_clients, st.handshake_timeouts, st.idle_timeouts,
        st.wire.bad_checksums, st.wire.bad_counts, st.wire.truncated, st.wire.skipped_bytes,
        st.firmware.unknown_commands, st.firmware.watchdog_stops, (dir / "log.csv").string());
  }
  return result.status == RunStatus::kOk ? kExitOk : kExitRunFailed;
}

}  // namespace twistbench::cli
