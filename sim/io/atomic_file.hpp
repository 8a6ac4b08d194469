#pragma once
/// Durable, all-or-nothing file output: a reader sees the old file or the whole new one.

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace twistbench {

/// Writes `content` to a temporary file beside `path`, flushes it to disk, renames it over
/// `path` and syncs the folder. An existing `path` that is not a regular file (a device, a FIFO,
/// a folder, a symbolic link) is refused, never replaced. Returns an empty string on success,
/// else what went wrong.
std::string WriteFileAtomically(const std::filesystem::path& path, std::string_view content);

/// Empty when WriteFileAtomically(path, ...) can be expected to succeed once the missing folders
/// above `path` are made (as CreateFolderAbove() does): `path` is not empty and names a file,
/// not a folder ("a/" or "."); it is not an existing folder, device, FIFO or symbolic link; the
/// nearest existing path above it is a folder in which a file can be made. Else why not,
/// naming the path. Checked before a long computation whose result goes to `path`.
std::string CheckWritableFile(const std::filesystem::path& path);

/// Makes the missing folders above `path`. Returns an empty string on success, else why not.
std::string CreateFolderAbove(const std::filesystem::path& path);

/// A file of a set: its name in the folder and its content.
using NamedContent = std::pair<std::string, std::string>;

/// Empty when `dir` may be replaced by a new set of files: it does not exist, or it is a folder
/// (not the current one, nor one holding it) whose every entry is named in `replaceable` (the
/// files and subfolders an earlier set of the same kind has). Else why not.
std::string CheckReplaceableFolder(const std::filesystem::path& dir,
                                   const std::vector<std::string>& replaceable);

/// Empty when WriteFolderAtomically(dir, ..., replaceable) can be expected to succeed: `dir` is
/// not empty; when it exists, CheckReplaceableFolder() passes and a file can be made in it and
/// in the folder above (where the new set is made); when it does not, the nearest existing path
/// above it is a folder in which a file can be made. Else why not, naming the path. Checked
/// before a run or a served session whose outputs go to `dir`, so a bad folder loses nothing.
std::string CheckWritableFolder(const std::filesystem::path& dir,
                                const std::vector<std::string>& replaceable);

/// The file in an output folder that says which command's outputs it holds: one word, `run`,
/// `batch` or `tune`, written by the command that made the folder.
inline constexpr const char* kFolderKindFile = ".twistbench-kind";

/// The kind `dir`'s kFolderKindFile says ("" when it has none or it cannot be read).
std::string FolderKindOf(const std::filesystem::path& dir);

/// Empty when a command that writes outputs of `kind` may take `dir` (which exists): its
/// kFolderKindFile says `kind`; or it has none and holds nothing but what such a command
/// `writes` (an earlier version's folder of this kind, or an empty one), its `.lock` and
/// temporaries. Else why not, naming the folder's kind or the first entry (by name) that no
/// such folder has.
std::string CheckFolderKind(const std::filesystem::path& dir, std::string_view kind,
                            const std::vector<std::string>& writes);

/// Removes, in `dir` and the folders below it, the temporaries WriteFileAtomically() left when
/// its process was killed (`.NAME.PID.N.tmp` of a pid that no longer runs); a temporary of a
/// live process is kept. Called by a batch, a tune or a comparison once it holds its folder's
/// lock (FolderLock::MakeAndTake). Returns
/// how many it removed.
int RemoveStaleTemporaries(const std::filesystem::path& dir);

/// A new set of files for a folder: written into a fresh folder beside it (path()), flushed,
/// then put in its place in one step by Commit() (a rename, or an atomic exchange with the
/// existing folder, whose old contents are then removed). Until then the folder is as it was;
/// a set never committed is removed with this object.
class StagedFolder {
 public:
  StagedFolder() = default;
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;
  ~StagedFolder();
  /// Refuses as CheckReplaceableFolder(dir, replaceable) does, removes what a killed process
  /// left staged beside `dir`, and makes the fresh folder. Empty on success, else why not.
  std::string Open(const std::filesystem::path& dir, const std::vector<std::string>& replaceable);
  /// Where the new set is written.
  const std::filesystem::path& path() const { return fresh_; }
  /// Puts the set in the folder's place. Empty on success, else why not (the folder as it was).
  std::string Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path fresh_;
  bool committed_ = false;
};

/// Writes `files` into a fresh folder beside `dir`, flushed to disk, then puts that folder in
/// `dir`'s place in one step (a rename, or an atomic exchange with an existing `dir`, whose old
/// contents are then removed), so that a reader finds in `dir` the whole old set or the whole
/// new one, never a mix. Refuses as CheckReplaceableFolder() does. Returns an empty string on
/// success, else what went wrong (and `dir` is as it was).
std::string WriteFolderAtomically(const std::filesystem::path& dir,
                                  const std::vector<NamedContent>& files,
                                  const std::vector<std::string>& replaceable);

}  // namespace twistbench
