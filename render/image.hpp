#pragma once
/// An RGBA8 image in memory and its PNG file form (libpng), written atomically.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace twistbench::render {

/// 8-bit RGBA pixels, row-major, the top row first.
struct Image {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> rgba;  ///< 4 * width_px * height_px bytes

  /// The pixel in column x (from the left) and row y (from the top); preconditions: inside.
  std::array<std::uint8_t, 4> At(int x, int y) const;
  bool empty() const { return width_px <= 0 || height_px <= 0; }
};

/// Options of WritePng.
struct PngOptions {
  bool alpha = false;         ///< keep the alpha channel (else RGB: smaller, faster)
  int compression_level = 3;  ///< zlib level 0..9: 3 is about as small as 6 at twice the speed
};

/// Writes `image` as a PNG to a temporary file beside `path`, flushes it to disk and renames
/// it over `path`: a reader sees the old file or the whole new one. Returns an empty string on
/// success, else "png FILE: why".
std::string WritePng(const Image& image, const std::filesystem::path& path,
                     const PngOptions& options = {});

/// An image or why there is none.
struct PngReadResult {
  Image image;
  std::string error;  ///< empty on success
  bool ok() const { return error.empty(); }
};

/// Reads any PNG (palette, grey, 16-bit, with or without alpha) into RGBA8.
PngReadResult ReadPng(const std::filesystem::path& path);

}  // namespace twistbench::render
