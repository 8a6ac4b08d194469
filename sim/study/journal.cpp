#include "sim/study/journal.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include <fmt/format.h>

#include "sim/io/atomic_file.hpp"
#include "sim/io/csv.hpp"

namespace twistbench {

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

bool FolderLock::MakeAndTake(const std::filesystem::path& dir, std::string_view kind,
                             const std::vector<std::string>& writes, std::string& why) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    why = fmt::format("cannot create {}: {}", dir.string(), ec.message());
    return false;
  }
  // the kind is read under the lock: two commands never both take an unmarked folder
  if (!Take(dir, why)) return false;
  why = CheckFolderKind(dir, kind, writes);
  if (!why.empty()) return false;
  // what a writer killed in this folder left half-written
  RemoveStaleTemporaries(dir);
  if (FolderKindOf(dir) != kind) {
    why = WriteFileAtomically(dir / kFolderKindFile, std::string(kind) + "\n");
    if (!why.empty()) return false;
  }
  return true;
}

bool FolderLock::Take(const std::filesystem::path& dir, std::string& why) {
  const std::filesystem::path file = dir / ".lock";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    why = fmt::format("cannot open {}: {}", file.string(), std::strerror(errno));
    return false;
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char holder[32] = {};
    const ssize_t n = ::pread(fd_, holder, sizeof(holder) - 1, 0);
    std::string pid = n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : "?";
    pid.erase(std::remove(pid.begin(), pid.end(), '\n'), pid.end());
    why = fmt::format(
        "{} is in use by another batch or tune (pid {}): wait for it, or choose "
        "another --out",
        dir.string(), pid);
    return false;
  }
  const std::string me = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) < 0) {
    why = fmt::format("cannot write {}: {}", file.string(), std::strerror(errno));
    return false;
  }
  return true;
}

bool Journal::Open(const std::filesystem::path& path, const std::string& header, bool resume,
                   std::map<int, std::string>& done, std::string& why) {
  path_ = path;
  if (std::filesystem::exists(path)) {
    if (!resume) {
      why = path.string() + " exists: add --resume to continue it, or choose another --out";
      return false;
    }
    // keep every whole line; a line cut by a kill has no newline and is dropped
    std::ifstream in(path, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t keep = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
    if (!check_(std::string_view(text).substr(0, keep), done, why)) {
      why = path.string() + ": " + why;
      return false;
    }
    if (std::filesystem::file_size(path) != keep) std::filesystem::resize_file(path, keep);
  }
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    why = "cannot open " + path.string();
    return false;
  }
  if (std::filesystem::file_size(path) == 0) return Append(header);
  return true;
}

bool Journal::Append(const std::string& line) {
  const std::string text = line + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  if (::write(fd_, text.data(), text.size()) != static_cast<ssize_t>(text.size())) return false;
  return ::fdatasync(fd_) == 0;
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

std::string FingerprintDiffers(const std::filesystem::path& file, const std::string& fingerprint) {
  std::ifstream in(file, std::ios::binary);
  const std::string old((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (old == fingerprint) return "";
  if (old.empty()) return "it is missing";
  std::vector<std::string> a, b;
  csv::ForEachLine(old, [&](int, std::string_view l) {
    a.emplace_back(l);
    return true;
  });
  csv::ForEachLine(fingerprint, [&](int, std::string_view l) {
    b.emplace_back(l);
    return true;
  });
  std::size_t k = 0;
  while (k < a.size() && k < b.size() && a[k] == b[k]) ++k;
  return fmt::format("it has \"{}\", this one \"{}\"", k < a.size() ? a[k] : "",
                     k < b.size() ? b[k] : "");
}

KeptFingerprint KeepFingerprint(const std::filesystem::path& journal_file,
                                const std::filesystem::path& fingerprint_file,
                                const std::string& fingerprint, bool resume) {
  KeptFingerprint kept;
  if (std::filesystem::exists(journal_file)) {
    if (resume) kept.text = FingerprintDiffers(fingerprint_file, fingerprint);
    if (!kept.text.empty()) kept.status = KeptFingerprint::Status::kDiffers;
    return kept;  // without --resume, the journal refuses to be opened
  }
  kept.text = WriteFileAtomically(fingerprint_file, fingerprint);
  if (!kept.text.empty()) kept.status = KeptFingerprint::Status::kWriteError;
  return kept;
}

}  // namespace twistbench
