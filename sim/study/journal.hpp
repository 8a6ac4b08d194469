#pragma once
/// What a long computation writes as it goes, so that `kill -9` loses at most the line being
/// written: a journal of whole, synced lines, and an advisory lock on its folder. Shared by
/// `batch` (a line per run) and `tune` (a line per evaluation).

#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <string_view>

namespace twistbench {

/// An advisory lock (flock) on a folder while a command writes it: a second command on the same
/// folder is refused, named by the holder's pid, instead of both writing the journal.
class FolderLock {
 public:
  FolderLock() = default;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();
  /// Takes DIR/.lock; false with `why` when another process holds it or it cannot be made.
  bool Take(const std::filesystem::path& dir, std::string& why);
  /// Makes `dir` (and its parents) if it is missing, takes its lock, and marks it as a folder
  /// of `kind` ("batch", "tune"): what a batch and a tune do before writing anything there. A
  /// folder of another kind, or one holding what such a command never `writes`, is refused
  /// (CheckFolderKind). Temporaries a killed writer left there are removed
  /// (RemoveStaleTemporaries). False with `why` when any of it fails.
  bool MakeAndTake(const std::filesystem::path& dir, std::string_view kind,
                   const std::vector<std::string>& writes, std::string& why);

 private:
  int fd_ = -1;
};

/// What a resumed folder's fingerprint (fingerprint.txt: what its work depends on, a line each)
/// says against the computation's: "" when `file` holds `fingerprint`; else "it is missing", or
/// the first line that differs, `it has "...", this one "..."`.
std::string FingerprintDiffers(const std::filesystem::path& file, const std::string& fingerprint);

/// What KeepFingerprint found.
struct KeptFingerprint {
  enum class Status { kOk, kDiffers, kWriteError } status = Status::kOk;
  std::string text;  ///< kDiffers: what FingerprintDiffers says; kWriteError: why
};

/// Before the journal `journal_file` is opened: a journal that exists and is resumed must have
/// `fingerprint` in `fingerprint_file`; for a new one it is written there first (atomically),
/// so that no journal is ever without it.
KeptFingerprint KeepFingerprint(const std::filesystem::path& journal_file,
                                const std::filesystem::path& fingerprint_file,
                                const std::string& fingerprint, bool resume);

/// The journal: the header, then one line per finished piece of work, each written whole and
/// synced (fdatasync) before the next.
class Journal {
 public:
  /// Reads the whole lines already there (header included) into `done`, keyed as it chooses;
  /// false with `why` when they are not this computation's.
  using Check = std::function<bool(std::string_view, std::map<int, std::string>&, std::string&)>;
  explicit Journal(Check check) : check_(std::move(check)) {}
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;
  ~Journal();
  /// Opens `path` for appending. An existing journal is refused unless `resume`; then its whole
  /// lines go through the check and a last line cut by a kill (no newline) is dropped. A new or
  /// empty one gets `header`.
  bool Open(const std::filesystem::path& path, const std::string& header, bool resume,
            std::map<int, std::string>& done, std::string& why);
  /// Appends `line` and its newline, synced; thread-safe.
  bool Append(const std::string& line);

 private:
  Check check_;
  std::filesystem::path path_;
  int fd_ = -1;
  std::mutex mutex_;
};

}  // namespace twistbench
