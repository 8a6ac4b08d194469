#include "sim/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>  // kill
#include <stdio.h>   // renameat2, RENAME_EXCHANGE
#include <stdlib.h>  // mkdtemp
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include <fmt/format.h>

namespace twistbench {

namespace {

std::string Why(const std::string& what, const std::filesystem::path& p) {
  return what + " " + p.string() + ": " + std::strerror(errno);
}

void SyncFolder(const std::filesystem::path& dir) {
  const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

// the folder as an absolute path without a trailing separator ("runs/a/" -> "/cwd/runs/a")
std::filesystem::path FolderPath(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::absolute(dir, ec).lexically_normal();
  if (!p.has_filename() && p.has_parent_path() && p != p.root_path()) p = p.parent_path();
  return p;
}

// "" when a file can be made in `folder`, else why not (as root, access() says yes to a
// read-only place, so a file is made there and removed)
std::string CannotWriteIn(const std::filesystem::path& folder) {
  std::string probe = (folder / ".twistbench_probe_XXXXXX").string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) {
    return fmt::format("cannot make a file in {}: {}", folder.string(), std::strerror(errno));
  }
  ::close(fd);
  ::unlink(probe.c_str());
  return {};
}

// whether process `pid` may still run (kill says it does, or that it may not be signalled)
bool MayRun(long pid) {
  return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH);
}

// the pid in a temporary's name, .NAME.PID.N.tmp; 0 when `name` is not one
long TemporaryPid(const std::string& name) {
  constexpr std::string_view kTmp = ".tmp";
  if (name.size() < 2 + kTmp.size() || name.front() != '.' ||
      name.compare(name.size() - kTmp.size(), kTmp.size(), kTmp) != 0) {
    return 0;
  }
  const std::string stem = name.substr(0, name.size() - kTmp.size());
  const std::size_t counter_dot = stem.rfind('.');
  if (counter_dot == std::string::npos || counter_dot == 0) return 0;
  const std::size_t pid_dot = stem.rfind('.', counter_dot - 1);
  if (pid_dot == std::string::npos || pid_dot == 0) return 0;
  const std::string pid = stem.substr(pid_dot + 1, counter_dot - pid_dot - 1);
  const std::string counter = stem.substr(counter_dot + 1);
  const auto digits = [](const std::string& t) {
    return !t.empty() && t.size() < 19 &&
           std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (!digits(pid) || !digits(counter)) return 0;
  return std::strtol(pid.c_str(), nullptr, 10);
}

}  // namespace

int RemoveStaleTemporaries(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  int removed = 0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    const long pid = TemporaryPid(it->path().filename().string());
    if (pid == 0 || MayRun(pid)) continue;
    std::error_code ignored;
    if (fs::remove(it->path(), ignored)) ++removed;
  }
  return removed;
}

std::string CheckReplaceableFolder(const std::filesystem::path& dir,
                                   const std::vector<std::string>& replaceable) {
  namespace fs = std::filesystem;
  const fs::path path = FolderPath(dir);
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (ec || !fs::exists(st)) return {};
  if (!fs::is_directory(st)) {
    return fmt::format("{} exists and is not a folder: refusing to replace it", dir.string());
  }
  if (path == path.root_path()) return fmt::format("{} is the root folder", dir.string());
  const fs::path here = FolderPath(fs::current_path(ec));
  const auto [a, b] = std::mismatch(path.begin(), path.end(), here.begin(), here.end());
  if (a == path.end()) {
    return fmt::format("{} is the current folder or holds it: choose another", dir.string());
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(path, ec)) {
    const std::string name = entry.path().filename().string();
    if (std::find(replaceable.begin(), replaceable.end(), name) == replaceable.end()) {
      return fmt::format(
          "{} holds {}, which no earlier output there would: refusing to replace "
          "the folder; choose another",
          dir.string(), (entry.path().filename()).string());
    }
  }
  if (ec) return fmt::format("cannot read {}: {}", dir.string(), ec.message());
  return {};
}

std::string FolderKindOf(const std::filesystem::path& dir) {
  std::ifstream in(dir / kFolderKindFile);
  std::string word;
  if (!(in >> word)) return {};
  return word;
}

std::string CheckFolderKind(const std::filesystem::path& dir, std::string_view kind,
                            const std::vector<std::string>& writes) {
  namespace fs = std::filesystem;
  const std::string said = FolderKindOf(dir);
  if (said == kind) return {};
  if (!said.empty()) {
    return fmt::format("{} holds a {}'s outputs ({} says so), not a {}'s: choose another --out",
                       dir.string(), said, (dir / kFolderKindFile).string(), kind);
  }
  // unmarked: empty, or what an earlier version's folder of this kind held (a temporary of a
  // killed writer, .NAME.PID.N.tmp, among it)
  std::error_code ec;
  std::vector<std::string> foreign;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const bool temporary = name.front() == '.' && entry.path().extension() == ".tmp";
    if (!temporary && name != ".lock" &&
        std::find(writes.begin(), writes.end(), name) == writes.end()) {
      foreign.push_back(name);
    }
  }
  if (ec) return fmt::format("cannot read {}: {}", dir.string(), ec.message());
  if (foreign.empty()) return {};
  std::sort(foreign.begin(), foreign.end());
  return fmt::format(
      "{} holds {}, which no {} writes: refusing to take the folder; choose another --out",
      dir.string(), foreign.front(), kind);
}

StagedFolder::~StagedFolder() {
  if (!fresh_.empty() && !committed_) {
    std::error_code ec;
    std::filesystem::remove_all(fresh_, ec);
  }
}

std::string StagedFolder::Open(const std::filesystem::path& dir,
                               const std::vector<std::string>& replaceable) {
  namespace fs = std::filesystem;
  if (std::string why = CheckReplaceableFolder(dir, replaceable); !why.empty()) return why;
  target_ = FolderPath(dir);
  const fs::path parent = target_.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) return fmt::format("cannot create {}: {}", parent.string(), ec.message());
  // what a process killed while staging this folder left beside it (.NAME.new-PID-XXXXXX, or
  // .NAME.new-XXXXXX from before the pid was in the name) goes, unless that process lives
  const std::string prefix = fmt::format(".{}.new-", target_.filename().string());
  for (const fs::directory_entry& entry : fs::directory_iterator(parent, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const std::size_t dash = rest.find('-');
    if (dash != std::string::npos) {
      if (MayRun(std::strtol(rest.substr(0, dash).c_str(), nullptr, 10))) continue;
    }
    std::error_code ignored;
    fs::remove_all(entry.path(), ignored);
  }
  std::string pattern = (parent / fmt::format("{}{}-XXXXXX", prefix, ::getpid())).string();
  if (::mkdtemp(pattern.data()) == nullptr) return Why("cannot create a folder beside", target_);
  fresh_ = pattern;
  if (::chmod(fresh_.c_str(), 0755) != 0) return Why("cannot set the mode of", fresh_);
  return {};
}

std::string StagedFolder::Commit() {
  namespace fs = std::filesystem;
  std::error_code ec;
  // in the folder's place in one step: a rename onto nothing, else an exchange with the old one
  if (::rename(fresh_.c_str(), target_.c_str()) != 0) {
    if (errno != EEXIST && errno != ENOTEMPTY) return Why("cannot rename to", target_);
    if (::renameat2(AT_FDCWD, fresh_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0) {
      return Why("cannot replace", target_);
    }
    fs::remove_all(fresh_, ec);  // now the old set
  }
  committed_ = true;
  SyncFolder(target_.parent_path());
  return {};
}

std::string WriteFolderAtomically(const std::filesystem::path& dir,
                                  const std::vector<NamedContent>& files,
                                  const std::vector<std::string>& replaceable) {
  StagedFolder staged;
  if (std::string why = staged.Open(dir, replaceable); !why.empty()) return why;
  for (const auto& [name, content] : files) {
    if (std::string err = WriteFileAtomically(staged.path() / name, content); !err.empty()) {
      return err;
    }
  }
  return staged.Commit();
}

std::string CheckWritableFile(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  if (path.empty()) return "the file name is empty";
  const std::string name = path.filename().string();
  if (name.empty() || name == "." || name == "..") {
    return fmt::format("{} names a folder, not a file", path.string());
  }
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    return fmt::format("{} exists and is not a regular file: refusing to replace it",
                       path.string());
  }
  // the nearest existing path above it: a folder (those between are made) that takes a file
  fs::path folder = path.parent_path();
  fs::file_status fst = fs::status(folder.empty() ? fs::path(".") : folder, ec);
  while (!folder.empty() && fst.type() == fs::file_type::not_found) {
    const fs::path up = folder.parent_path();
    folder = up == folder ? fs::path() : up;
    fst = fs::status(folder.empty() ? fs::path(".") : folder, ec);
  }
  const fs::path shown = folder.empty() ? fs::path(".") : folder;
  if (fst.type() == fs::file_type::none || fst.type() == fs::file_type::not_found) {
    return fmt::format("cannot write {}: cannot reach {}: {}", path.string(), shown.string(),
                       ec.message());
  }
  if (!fs::is_directory(fst)) {
    return fmt::format("cannot write {}: {} is not a folder", path.string(), shown.string());
  }
  if (std::string why = CannotWriteIn(shown); !why.empty()) {
    return fmt::format("cannot write {}: {}", path.string(), why);
  }
  return {};
}

std::string CheckWritableFolder(const std::filesystem::path& dir,
                                const std::vector<std::string>& replaceable) {
  namespace fs = std::filesystem;
  if (dir.empty()) return "the folder name is empty";
  std::error_code ec;
  // the folder itself, or the nearest folder above it that exists (the ones between are made)
  fs::path existing = dir;
  fs::file_status st = fs::status(existing, ec);
  while (st.type() == fs::file_type::not_found && existing != ".") {
    const fs::path parent = existing.parent_path();
    existing = parent.empty() || parent == existing ? fs::path(".") : parent;
    st = fs::status(existing, ec);
  }
  if (st.type() == fs::file_type::none || st.type() == fs::file_type::not_found) {
    return fmt::format("cannot reach {}: {}", existing.string(), ec.message());
  }
  if (existing != dir) {
    if (!fs::is_directory(st)) {
      return fmt::format("cannot create {}: {} is not a folder", dir.string(), existing.string());
    }
    if (std::string why = CannotWriteIn(existing); !why.empty()) {
      return fmt::format("cannot create {}: {}", dir.string(), why);
    }
    return {};
  }
  // an existing path: a folder of the same kind (or an empty one), in a folder that takes a
  // new one beside it
  if (std::string why = CheckReplaceableFolder(dir, replaceable); !why.empty()) return why;
  fs::path path = fs::absolute(dir, ec).lexically_normal();
  if (!path.has_filename() && path.has_parent_path()) path = path.parent_path();
  for (const fs::path& folder : {path, path.parent_path()}) {
    if (std::string why = CannotWriteIn(folder); !why.empty()) return why;
  }
  return {};
}

std::string CreateFolderAbove(const std::filesystem::path& path) {
  const std::filesystem::path folder = path.parent_path();
  if (folder.empty()) return {};
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return fmt::format("cannot create {}: {}", folder.string(), ec.message());
  return {};
}

std::string WriteFileAtomically(const std::filesystem::path& path, std::string_view content) {
  // a rename replaces whatever has the name: never a device, a FIFO, a socket or a folder
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::symlink_status(path, ec);
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) {
    return fmt::format("{} exists and is not a regular file: refusing to replace it",
                       path.string());
  }
  // unique per process and per call, so two writers of one path never share a temporary
  static std::atomic<unsigned long> counter{0};
  const std::filesystem::path tmp =
      path.parent_path() /
      fmt::format(".{}.{}.{}.tmp", path.filename().string(), getpid(), counter++);
  // write the whole content to the temporary file and flush it to disk
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Why("cannot create", tmp);
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      std::string err = Why("cannot write", tmp);
      ::close(fd);
      ::unlink(tmp.c_str());
      return err;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  const std::string sync_error = synced ? std::string() : Why("cannot flush", tmp);
  if (::close(fd) != 0 || !synced) {
    std::string err = synced ? Why("cannot close", tmp) : sync_error;
    ::unlink(tmp.c_str());
    return err;
  }
  // publish it under its name, then make the rename itself durable
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    std::string err = Why("cannot rename to", path);
    ::unlink(tmp.c_str());
    return err;
  }
  SyncFolder(path.parent_path());
  return {};
}

}  // namespace twistbench
