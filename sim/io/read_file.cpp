#include "sim/io/read_file.hpp"

#include <fstream>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

namespace twistbench {

std::string RegularFileProblem(const std::filesystem::path& path, std::uintmax_t max_bytes,
                               std::string_view what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) return ec.message();
  if (!fs::exists(status)) return "no such file";
  if (fs::is_directory(status)) return "is a directory";
  if (!fs::is_regular_file(status)) return "is not a regular file";
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > max_bytes) {
    return fmt::format("is {} bytes, more than the {} {} may have", size, max_bytes, what);
  }
  return {};
}

std::optional<std::string> ReadRegularFile(const std::filesystem::path& path,
                                           std::uintmax_t max_bytes, std::string_view what,
                                           std::string& why) {
  why = RegularFileProblem(path, max_bytes, what);
  if (!why.empty()) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    why = "cannot be opened";
    return std::nullopt;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    why = "cannot be read";
    return std::nullopt;
  }
  return text.str();
}

}  // namespace twistbench
