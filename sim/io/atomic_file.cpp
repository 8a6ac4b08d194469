#include "sim/io/atomic_file.hpp"

#include <fcntl.h>
#include <stdio.h>   // renameat2, RENAME_EXCHANGE
#include <stdlib.h>  // mkdtemp
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>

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

}  // namespace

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

std::string WriteFolderAtomically(const std::filesystem::path& dir,
                                  const std::vector<NamedContent>& files,
                                  const std::vector<std::string>& replaceable) {
  namespace fs = std::filesystem;
  if (std::string why = CheckReplaceableFolder(dir, replaceable); !why.empty()) return why;
  const fs::path path = FolderPath(dir);
  const fs::path parent = path.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) return fmt::format("cannot create {}: {}", parent.string(), ec.message());
  // the new set, whole and on disk, in a folder of its own beside dir
  std::string hidden = ".";
  hidden += path.filename().string();
  hidden += ".new-XXXXXX";
  std::string pattern = (parent / hidden).string();
  if (::mkdtemp(pattern.data()) == nullptr) return Why("cannot create a folder beside", path);
  const fs::path fresh = pattern;
  const auto give_up = [&](std::string why) {
    fs::remove_all(fresh, ec);
    return why;
  };
  if (::chmod(fresh.c_str(), 0755) != 0) return give_up(Why("cannot set the mode of", fresh));
  for (const auto& [name, content] : files) {
    if (std::string err = WriteFileAtomically(fresh / name, content); !err.empty()) {
      return give_up(err);
    }
  }
  // in dir's place in one step: a rename onto nothing, else an exchange with the old folder
  if (::rename(fresh.c_str(), path.c_str()) != 0) {
    if (errno != EEXIST && errno != ENOTEMPTY) return give_up(Why("cannot rename to", path));
    if (::renameat2(AT_FDCWD, fresh.c_str(), AT_FDCWD, path.c_str(), RENAME_EXCHANGE) != 0) {
      return give_up(Why("cannot replace", path));
    }
    fs::remove_all(fresh, ec);  // now the old set
  }
  SyncFolder(parent);
  return {};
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
  // as root, access() says yes to a read-only place, so a file is made there and removed
  std::string probe = (shown / ".twistbench_probe_XXXXXX").string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) {
    return fmt::format("cannot write {}: cannot make a file in {}: {}", path.string(),
                       shown.string(), std::strerror(errno));
  }
  ::close(fd);
  ::unlink(probe.c_str());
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
