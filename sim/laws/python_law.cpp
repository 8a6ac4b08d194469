#include "sim/laws/python_law.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <bit>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <regex>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sim/laws/plugin_law.hpp"

extern char** environ;  // NOLINT(readability-redundant-declaration): POSIX declares it nowhere

namespace twistbench {

extern const std::string_view kLawHostScript;  // law_host.py (generated: law_host.cpp)

namespace {

static_assert(std::endian::native == std::endian::little, "the law's messages are little-endian");

constexpr int kChildFd = 3;                      // the socket, in the law's process
constexpr int kAnswer = 4;                       // sigma and the output
constexpr std::uint32_t kMaxMessage = 1U << 24;  // a traceback's bytes at the most
using Clock = std::chrono::steady_clock;

[[noreturn]] void Fail(const std::string& why) { throw ControlLawError(why); }

// "ValueError: ... (law.py:12 in update)": the traceback's last line and the last frame of the
// law's own files it came through (none when the host refused what the law returned: the
// host's frames are "<string>")
std::string TracebackReason(std::string_view traceback) {
  std::string text(traceback);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  const std::size_t nl = text.rfind('\n');
  std::string last = nl == std::string::npos ? text : text.substr(nl + 1);
  static const std::regex frame(R"re(File "([^"]*)", line (\d+), in (\S+))re");
  std::smatch where;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), frame);
       it != std::sregex_iterator(); ++it) {
    if ((*it)[1].str() != "<string>") where = *it;
  }
  if (!where.empty()) {
    std::string file = where[1].str();
    if (const std::size_t slash = file.rfind('/'); slash != std::string::npos) {
      file = file.substr(slash + 1);
    }
    last += fmt::format(" ({}:{} in {})", file, where[2].str(), where[3].str());
  }
  return last;
}

// how a process ended, from waitpid's status
std::string Ended(int status) {
  if (WIFEXITED(status)) return fmt::format("exited with status {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    return fmt::format("was killed by signal {} ({})", WTERMSIG(status),
                       strsignal(WTERMSIG(status)));
  }
  return "ended";
}

// waits for `pid` to end, at most `grace` (then kills it): its waitpid status
int Reap(pid_t pid, std::chrono::milliseconds grace) {
  int status = 0;
  const auto deadline = Clock::now() + grace;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) return status;
    if (done < 0 && errno != EINTR) return 0;  // not ours to wait for (cannot happen)
    if (Clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  kill(pid, SIGKILL);
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

// The interpreter running law_host.py, and the socket to it.
class HostProcess {
 public:
  explicit HostProcess(const PythonLawSpec& spec)
      : timeout_s_(spec.timeout_s), interpreter_(spec.interpreter) {
    std::array<int, 2> pair{};
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, pair.data()) != 0) {
      Fail(fmt::format("controller.python: cannot make a socket: {}", std::strerror(errno)));
    }
    fd_ = pair[0];
    // away from the low numbers, so that the dup2 onto kChildFd is never onto itself (which
    // would leave it close-on-exec)
    const int child = fcntl(pair[1], F_DUPFD_CLOEXEC, 10);
    const int dup_errno = errno;
    close(pair[1]);
    if (child < 0) {
      CloseSocket();
      Fail(fmt::format("controller.python: cannot make a socket: {}", std::strerror(dup_errno)));
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, 2, 1);  // the law's printing: to stderr
    posix_spawn_file_actions_adddup2(&actions, child, kChildFd);
    // nothing else of ours: files and sockets other threads hold open stay theirs
    posix_spawn_file_actions_addclosefrom_np(&actions, kChildFd + 1);
    // a process group of its own: a terminal's Ctrl-C is twistbench's to handle (a study
    // finishes the runs in progress and keeps them), not a KeyboardInterrupt in the law
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attributes, 0);
    std::string script(kLawHostScript);
    std::string fd = std::to_string(kChildFd);
    std::string dash_b = "-B", dash_c = "-c";
    std::vector<char*> argv = {interpreter_.data(), dash_b.data(), dash_c.data(),
                               script.data(),       fd.data(),     nullptr};
    const int spawned =
        posix_spawnp(&pid_, interpreter_.c_str(), &actions, &attributes, argv.data(), environ);
    posix_spawnattr_destroy(&attributes);
    posix_spawn_file_actions_destroy(&actions);
    close(child);
    if (spawned != 0) {
      pid_ = -1;
      CloseSocket();
      Fail(fmt::format("controller.python.interpreter: cannot run {}: {}", interpreter_,
                       std::strerror(spawned)));
    }
  }
  HostProcess(const HostProcess&) = delete;
  HostProcess& operator=(const HostProcess&) = delete;

  // closing the socket ends the host; a host that does not end within a second is killed
  ~HostProcess() {
    CloseSocket();
    if (pid_ > 0) Reap(pid_, std::chrono::seconds(1));
  }

  void Send(std::string_view payload) {
    const auto size = static_cast<std::uint32_t>(payload.size());
    std::string frame(sizeof size, '\0');
    std::memcpy(frame.data(), &size, sizeof size);
    frame.append(payload);
    std::size_t sent = 0;
    while (sent < frame.size()) {
      const ssize_t n = send(fd_, frame.data() + sent, frame.size() - sent, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) Died();
      sent += static_cast<std::size_t>(n);
    }
  }

  // the next message, within the timeout
  std::string Receive(std::string_view waiting_for) {
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(timeout_s_));
    std::array<char, 4> head{};
    ReadExactly(head.data(), head.size(), deadline, waiting_for);
    std::uint32_t size = 0;
    std::memcpy(&size, head.data(), sizeof size);
    if (size > kMaxMessage) {
      Fail(
          fmt::format("controller.python: the Python process sent a message of {} bytes, more "
                      "than the {} a law's answer or traceback may take",
                      size, kMaxMessage));
    }
    std::string payload(size, '\0');
    ReadExactly(payload.data(), payload.size(), deadline, waiting_for);
    return payload;
  }

 private:
  void ReadExactly(char* out, std::size_t size, Clock::time_point deadline,
                   std::string_view waiting_for) {
    std::size_t got = 0;
    while (got < size) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left <= 0) TimedOut(waiting_for);
      pollfd p{fd_, POLLIN, 0};
      const int ready = poll(&p, 1, static_cast<int>(std::min<long long>(left, 1 << 30)));
      if (ready < 0 && errno == EINTR) continue;
      if (ready == 0) TimedOut(waiting_for);
      const ssize_t n = recv(fd_, out + got, size - got, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) Died();
      got += static_cast<std::size_t>(n);
    }
  }

  void CloseSocket() {
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
  }

  [[noreturn]] void TimedOut(std::string_view waiting_for) {
    Reap(pid_, std::chrono::milliseconds(0));
    pid_ = -1;
    Fail(fmt::format("controller.python: no answer to {} within timeout_s = {} s (killed)",
                     waiting_for, timeout_s_));
  }

  // the socket closed: the process ends (or, holding on, is killed after a second)
  [[noreturn]] void Died() {
    CloseSocket();
    const int status = Reap(pid_, std::chrono::seconds(1));
    pid_ = -1;
    Fail(fmt::format("controller.python: the Python process ({}) {}", interpreter_, Ended(status)));
  }

  int fd_ = -1;
  pid_t pid_ = -1;
  double timeout_s_;
  std::string interpreter_;
};

class PythonLaw final : public ControlLaw {
 public:
  explicit PythonLaw(const PythonLawSpec& spec) : host_(spec), name_(spec.class_name) {
    const nlohmann::json init = {{"module", spec.module.string()},
                                 {"class", spec.class_name},
                                 {"params", nlohmann::json::parse(spec.params_json)}};
    std::string message(1, 'I');
    message.append(init.dump());
    host_.Send(message);
    const std::string answer = Answer(host_.Receive("making " + name_), 'K', 1);
    kind_ = answer[1] == 1 ? LawOutputKind::kCommand : LawOutputKind::kU1;
  }

  LawOutputKind output_kind() const override { return kind_; }

  LawOutput Evaluate(const LawInput& in) override {
    const twistbench_law_input x = FlatLawInput(in);  // law_host.py's 27 doubles
    std::string message(2 + sizeof x, '\0');
    message[0] = 'U';
    message[1] = advance_ ? '\1' : '\0';
    std::memcpy(message.data() + 2, &x, sizeof x);
    advance_ = false;
    host_.Send(message);
    const std::string answer = Answer(host_.Receive(fmt::format("update at t = {} s", in.t_s)), 'R',
                                      kAnswer * sizeof(double));
    std::array<double, kAnswer> values{};
    std::memcpy(values.data(), answer.data() + 1, sizeof values);
    return LawOutput{.value = {values[2], values[3]}, .sigma = {values[0], values[1]}};
  }

  // the advance goes with the next period's message (one exchange a period)
  void Commit(const LawInput& /*in*/) override { advance_ = true; }

  // the law lives in its process, made new for each run: nothing here could forget its state
  void Reset() override {
    Fail("controller.python: a Python law is made new for each run and cannot be reset");
  }

 private:
  // the answer of kind `want` with `size` bytes after its kind, or the law's error
  std::string Answer(std::string answer, char want, std::size_t size) const {
    if (!answer.empty() && answer[0] == 'E') {
      Fail(fmt::format("controller.python: {}",
                       TracebackReason(std::string_view(answer).substr(1))));
    }
    if (answer.size() != 1 + size || answer[0] != want) {
      Fail(fmt::format("controller.python: {}'s process broke the protocol ({} bytes of kind {:?})",
                       name_, answer.size(), answer.empty() ? ' ' : answer[0]));
    }
    return answer;
  }

  HostProcess host_;
  std::string name_;
  LawOutputKind kind_ = LawOutputKind::kU1;
  bool advance_ = false;  // the last period's command was not limited: advance before the next
};

}  // namespace

std::unique_ptr<ControlLaw> MakePythonLaw(const PythonLawSpec& spec) {
  return std::make_unique<PythonLaw>(spec);
}

}  // namespace twistbench
