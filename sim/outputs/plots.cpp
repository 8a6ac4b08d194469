#include "sim/outputs/plots.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <system_error>
#include <vector>

#include <fmt/format.h>

extern char** environ;

namespace twistbench::plots {

namespace fs = std::filesystem;

namespace {

// the last non-empty line of `text`, without its end
std::string LastLine(const std::string& text) {
  std::size_t end = text.find_last_not_of("\r\n");
  if (end == std::string::npos) return "";
  const std::size_t begin = text.rfind('\n', end);
  return text.substr(begin == std::string::npos ? 0 : begin + 1,
                     end - (begin == std::string::npos ? 0 : begin + 1) + 1);
}

}  // namespace

std::filesystem::path PlotScript(const std::string& name, std::string& why) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) {
    why = "cannot find the running binary (/proc/self/exe: " + ec.message() + ")";
    return {};
  }
  const std::filesystem::path script =
      self.parent_path().parent_path() / "share" / "twistbench" / "tools" / name;
  if (!std::filesystem::is_regular_file(script, ec)) {
    why = "no " + script.string();
    return {};
  }
  why.clear();
  return script;
}

std::string PlotPython() {
  const char* python = std::getenv("TWISTBENCH_PLOT_PYTHON");
  return python != nullptr && *python != '\0' ? python : "/usr/bin/python3";
}

PlotResult PlotRun(const fs::path& script, const fs::path& run_dir) {
  PlotResult result;
  result.dir = run_dir / "plots";
  const std::string python = PlotPython();

  // the child's stdout and stderr go into one pipe
  int pipe_fds[2];
  if (pipe2(pipe_fds, O_CLOEXEC) != 0) {
    result.why = fmt::format("cannot make a pipe: {}", std::strerror(errno));
    return result;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::string arg0 = python, arg1 = script.string(), arg2 = run_dir.string();
  std::vector<char*> argv = {arg0.data(), arg1.data(), arg2.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fds[1]);
  if (spawned != 0) {
    close(pipe_fds[0]);
    result.why = fmt::format("cannot run {}: {}", python, std::strerror(spawned));
    result.unavailable = true;
    return result;
  }

  // read everything it says, then its exit status
  std::string output;
  char buffer[4096];
  while (true) {
    const ssize_t n = read(pipe_fds[0], buffer, sizeof buffer);
    if (n > 0) {
      output.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  close(pipe_fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const std::string message = LastLine(output);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    result.ok = true;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(result.dir, ec)) {
      if (entry.path().extension() == ".png") ++result.files;
    }
    return result;
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 3) {
    constexpr std::string_view kPrefix = "no plots: ";
    const std::size_t at = message.find(kPrefix);
    result.why = at == std::string::npos ? message : message.substr(at + kPrefix.size());
    result.unavailable = true;
    return result;
  }
  result.why = WIFEXITED(status) ? fmt::format("{} exited with {}: {}", script.filename().string(),
                                               WEXITSTATUS(status), message)
                                 : fmt::format("{} was killed by signal {}",
                                               script.filename().string(), WTERMSIG(status));
  return result;
}

}  // namespace twistbench::plots
