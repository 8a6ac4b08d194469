#pragma once
/// Reading a whole input file safely: only a regular file, and only up to a size, since a device
/// (/dev/zero) never ends and a FIFO may never answer.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace twistbench {

/// The most bytes a log.csv (or a study's CSV) may have when it is read back: 2 GiB, over three
/// times a run of the 1,000,000 periods a run may keep.
inline constexpr std::uintmax_t kMaxLogFileBytes = std::uintmax_t{2} << 30;

/// Empty when `path` is a regular file of at most `max_bytes`; else why not: "no such file",
/// "is a directory", "is not a regular file", "is N bytes, more than the M `what` may have", or
/// the system's reason (a name too long, a loop of links).
std::string RegularFileProblem(const std::filesystem::path& path, std::uintmax_t max_bytes,
                               std::string_view what);

/// The whole of `path` once RegularFileProblem() finds none; else nullopt with `why`.
std::optional<std::string> ReadRegularFile(const std::filesystem::path& path,
                                           std::uintmax_t max_bytes, std::string_view what,
                                           std::string& why);

}  // namespace twistbench
