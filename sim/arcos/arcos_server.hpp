#pragma once
/// `twistbench serve`'s engine: a simulated robot (any HAL backend with its plant) behind the
/// robot side of ARCOS on a TCP socket, paced to wall-clock time times `speed`. One client at a
/// time; a second is refused with a log line. The world's clock starts at the first OPEN; the
/// record ends when duration_s of simulated time has passed, the serve when the client then
/// closes (at most linger_s later), at once when the record holds max_samples samples, or at
/// once when `stop` is set. A connection that does not complete the handshake within
/// handshake_timeout_s, or sends no packet for idle_timeout_s, is closed as a disconnect is, so
/// it never holds the one client slot for long.

#include <atomic>
#include <chrono>
#include <functional>
#include <string>

#include "sim/arcos/firmware.hpp"
#include "sim/arcos/packet.hpp"
#include "sim/hal/robot_hardware.hpp"

namespace twistbench::arcos {

/// The most samples a serve records (the same bound as a run's periods: about 600 MB of rows;
/// about 28 hours of simulated time at a SIP every 100 ms).
inline constexpr long kMaxRecordSamples = 1'000'000;

struct ServerConfig {
  std::string bind_address = "127.0.0.1";  ///< numeric IPv4 address to listen on
  int port = 8101;                         ///< 0: any free port (see ArcosServer::port())
  double speed = 1.0;                      ///< simulated seconds per wall-clock second, > 0
  /// no wall clock: after each SIP the robot waits for the client's PULSE, then advances one
  /// SIP period (`serve --lockstep`, for the arcos backend's `robot.arcos.clock: lockstep`)
  bool lockstep = false;
  double duration_s = 60.0;    ///< simulated time to serve after the first OPEN
  double physics_dt_s = 1e-3;  ///< plant step
  double sip_period_s = 0.1;   ///< a SIP every this much simulated time
  double linger_s = 5.0;       ///< after duration_s: served (not recorded) until
                               ///< the client closes, at most this long
  /// wall-clock s, > 0: a connection not open (SYNC0/1/2 and OPEN) this long after it
  /// connected, or after its CLOSE, is closed
  double handshake_timeout_s = 10.0;
  /// wall-clock s, > 0: a client that sends no well-formed packet (not even PULSE) for this
  /// long is closed, as a disconnect is
  double idle_timeout_s = 30.0;
  /// on_sample calls at most, in [1, kMaxRecordSamples]: the serve ends after the last one
  long max_samples = kMaxRecordSamples;
  FirmwareConfig firmware;  ///< its limits.cycle_s paces the ramps and HAL writes (rounded
                            ///< to a whole number of physics steps)
  std::function<void(const std::string&)> log;  ///< log lines (default: stderr)
};

/// One SIP's worth of record (what `serve` writes to log.csv).
struct ServerSample {
  double t_s = 0.0;
  Pose2 true_pose;    ///< the plant's pose in W
  Twist2 true_twist;  ///< the plant's body velocity
  PlantTelemetry telemetry;
  Pose2 reported_pose;       ///< the pose the SIP carried (odometry frame, SI units)
  Twist2 setpoint;           ///< the client's velocity set-point after the caps' inputs
  Twist2 commanded;          ///< the ramped velocity the motors were driven at
  WheelSpeeds wheels;        ///< the HAL command
  bool client_open = false;  ///< a client had the connection open
};

struct ServerStats {
  ReceiverStats wire;           ///< summed over every session
  FirmwareStats firmware;       ///< the last session's (watchdog and unknown counts summed)
  long sessions = 0;            ///< clients that connected
  long refused_clients = 0;     ///< second clients turned away
  long handshake_timeouts = 0;  ///< clients closed for not opening within handshake_timeout_s
  long idle_timeouts = 0;       ///< clients closed for sending nothing for idle_timeout_s
  long sips_sent = 0;           ///< SIPs sent to clients
  long samples = 0;             ///< on_sample calls
  bool record_full = false;     ///< the serve ended because samples reached max_samples
};

class ArcosServer {
 public:
  /// `robot` and `plant` are the same simulated robot; both must outlive the server.
  ArcosServer(ServerConfig config, RobotHardware& robot, SimulatedPlant& plant);
  ~ArcosServer();
  ArcosServer(const ArcosServer&) = delete;
  ArcosServer& operator=(const ArcosServer&) = delete;

  /// Binds and listens. Error when the address is bad or the port is taken.
  HalStatus Listen();
  /// The port listened on (after Listen()).
  int port() const { return port_; }

  /// Serves until duration_s of simulated time has passed since the first OPEN, max_samples
  /// samples are recorded, or `stop` becomes true. Calls on_sample at every SIP time once the
  /// clock runs.
  HalStatus Serve(const std::function<void(const ServerSample&)>& on_sample,
                  const std::atomic<bool>* stop = nullptr);

  const ServerStats& stats() const { return stats_; }

 private:
  struct Session;
  void Log(const std::string& line) const;
  void Accept();
  void ReadClient(double t_s);
  void Send(const Bytes& bytes);
  void DropClient(const std::string& why);
  void CheckTimeouts();
  Pose2 ReportedPose() const;

  ServerConfig config_;
  RobotHardware& robot_;
  SimulatedPlant& plant_;
  int listen_fd_ = -1;
  int client_fd_ = -1;
  int port_ = 0;
  std::string peer_;                                      // the client's address, for the log
  std::chrono::steady_clock::time_point not_open_since_;  // connected or CLOSEd, not yet OPEN
  std::chrono::steady_clock::time_point last_packet_;     // last well-formed packet received
  PacketReceiver receiver_;
  Firmware firmware_;
  Pose2 X_WO_;         // odometry origin in W (SETO moves it)
  long releases_ = 0;  // lockstep: PULSEs received since the last SIP period was served
  ServerStats stats_;
};

}  // namespace twistbench::arcos
