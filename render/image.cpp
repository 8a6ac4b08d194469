#include "render/image.hpp"

#include <fcntl.h>
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "sim/io/atomic_file.hpp"

namespace twistbench::render {

namespace {

// libpng reports errors through longjmp; these handlers keep its message for the caller
struct PngErrorSink {
  std::jmp_buf jump;
  char message[256] = {0};
};

void OnPngError(png_structp png, png_const_charp msg) {
  auto* sink = static_cast<PngErrorSink*>(png_get_error_ptr(png));
  std::snprintf(sink->message, sizeof(sink->message), "%s", msg);
  std::longjmp(sink->jump, 1);
}

void OnPngWarning(png_structp /*png*/, png_const_charp /*msg*/) {}

// appends libpng's output to a std::string
void AppendPng(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))
      ->append(reinterpret_cast<const char*>(data), length);
}
void FlushNothing(png_structp /*png*/) {}

// encodes into `out`; false and `sink->message` on error. Only trivially destructible locals
// live across the setjmp.
bool EncodePng(std::string* out, const Image& image, const PngOptions& options,
               PngErrorSink* sink) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, sink, OnPngError, OnPngWarning);
  if (png == nullptr) {
    std::snprintf(sink->message, sizeof(sink->message), "cannot create the PNG writer");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  // volatile: assigned after the setjmp and read after a longjmp
  std::uint8_t* volatile row = nullptr;
  if (setjmp(sink->jump) != 0) {
    std::free(row);
    png_destroy_write_struct(&png, &info);
    return false;
  }
  if (info == nullptr) png_error(png, "cannot create the PNG info");
  png_set_write_fn(png, out, AppendPng, FlushNothing);
  png_set_compression_level(png, options.compression_level);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB | PNG_FILTER_UP);
  const int channels = options.alpha ? 4 : 3;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width_px),
               static_cast<png_uint_32>(image.height_px), 8,
               options.alpha ? PNG_COLOR_TYPE_RGBA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::size_t w = static_cast<std::size_t>(image.width_px);
  row = static_cast<std::uint8_t*>(std::malloc(w * static_cast<std::size_t>(channels)));
  if (row == nullptr) png_error(png, "out of memory");
  for (int y = 0; y < image.height_px; ++y) {
    const std::uint8_t* src = image.rgba.data() + 4 * w * static_cast<std::size_t>(y);
    if (options.alpha) {
      std::memcpy(row, src, 4 * w);
    } else {
      for (std::size_t x = 0; x < w; ++x) std::memcpy(row + 3 * x, src + 4 * x, 3);
    }
    png_write_row(png, row);
  }
  png_write_end(png, nullptr);
  std::free(row);
  png_destroy_write_struct(&png, &info);
  return true;
}

// decodes an open FILE into RGBA8; false and `sink->message` on error
bool DecodePng(std::FILE* file, Image* out, PngErrorSink* sink) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, sink, OnPngError, OnPngWarning);
  if (png == nullptr) {
    std::snprintf(sink->message, sizeof(sink->message), "cannot create the PNG reader");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  // volatile: assigned after the setjmp and read after a longjmp
  std::uint8_t* volatile pixels = nullptr;
  png_bytep* volatile rows = nullptr;
  if (setjmp(sink->jump) != 0) {
    std::free(pixels);
    std::free(rows);
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  if (info == nullptr) png_error(png, "cannot create the PNG info");
  png_init_io(png, file);
  png_read_info(png, info);
  // whatever the file holds, deliver 8-bit RGBA
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info);
  const png_uint_32 h = png_get_image_height(png, info);
  if (png_get_rowbytes(png, info) != 4u * w) png_error(png, "unexpected row size");
  pixels = static_cast<std::uint8_t*>(std::malloc(4u * static_cast<std::size_t>(w) * h));
  rows = static_cast<png_bytep*>(std::malloc(sizeof(png_bytep) * h));
  if (pixels == nullptr || rows == nullptr) png_error(png, "out of memory");
  for (png_uint_32 y = 0; y < h; ++y) rows[y] = pixels + 4u * static_cast<std::size_t>(w) * y;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  out->width_px = static_cast<int>(w);
  out->height_px = static_cast<int>(h);
  out->rgba.assign(pixels, pixels + 4u * static_cast<std::size_t>(w) * h);
  std::free(pixels);
  std::free(rows);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

std::string Why(const std::filesystem::path& path, const std::string& what) {
  return "png " + path.string() + ": " + what;
}

}  // namespace

std::array<std::uint8_t, 4> Image::At(int x, int y) const {
  // a programmer error: stop here rather than read past the buffer
  if (x < 0 || y < 0 || x >= width_px || y >= height_px) {
    std::fprintf(stderr, "render::Image::At(%d, %d) outside %dx%d\n", x, y, width_px, height_px);
    std::abort();
  }
  const std::size_t i = 4 * (static_cast<std::size_t>(y) * width_px + x);
  return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
}

std::string WritePng(const Image& image, const std::filesystem::path& path,
                     const PngOptions& options) {
  if (image.empty() ||
      image.rgba.size() != 4u * static_cast<std::size_t>(image.width_px) * image.height_px) {
    return Why(path, "the image is empty or its buffer has the wrong size");
  }
  PngErrorSink sink;
  PngOptions o = options;
  o.compression_level = std::clamp(o.compression_level, 0, 9);
  std::string encoded;
  if (!EncodePng(&encoded, image, o, &sink)) {
    return Why(path, std::string("cannot encode: ") + sink.message);
  }
  // all or nothing, as every output of a run
  if (std::string err = WriteFileAtomically(path, encoded); !err.empty()) return Why(path, err);
  return {};
}

PngReadResult ReadPng(const std::filesystem::path& path) {
  PngReadResult r;
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    r.error = Why(path, std::strerror(errno));
    return r;
  }
  std::uint8_t signature[8] = {0};
  if (std::fread(signature, 1, 8, file) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
    std::fclose(file);
    r.error = Why(path, "not a PNG file");
    return r;
  }
  std::rewind(file);
  PngErrorSink sink;
  if (!DecodePng(file, &r.image, &sink)) r.error = Why(path, sink.message);
  std::fclose(file);
  return r;
}

}  // namespace twistbench::render
