#include "render/image.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "tests/render/test_paths.hpp"

namespace twistbench::render {
namespace {

using testing::ScratchDir;

Image Pattern(int w, int h) {
  Image image{w, h, {}};
  image.rgba.resize(4u * static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = 4u * (static_cast<std::size_t>(y) * w + x);
      image.rgba[i] = static_cast<std::uint8_t>(x * 7);
      image.rgba[i + 1] = static_cast<std::uint8_t>(y * 11);
      image.rgba[i + 2] = static_cast<std::uint8_t>((x + y) * 3);
      image.rgba[i + 3] = static_cast<std::uint8_t>(255 - x);
    }
  }
  return image;
}

TEST(ImageTest, PngRoundTripsWithAlpha) {
  const Image image = Pattern(37, 23);
  const auto path = ScratchDir() / "pattern.png";
  ASSERT_EQ(WritePng(image, path, PngOptions{true, 6}), "");
  const PngReadResult back = ReadPng(path);
  ASSERT_TRUE(back.ok()) << back.error;
  EXPECT_EQ(back.image.width_px, 37);
  EXPECT_EQ(back.image.height_px, 23);
  EXPECT_EQ(back.image.rgba, image.rgba);
}

TEST(ImageTest, PngWithoutAlphaReadsBackOpaque) {
  const Image image = Pattern(16, 9);
  const auto path = ScratchDir() / "rgb.png";
  ASSERT_EQ(WritePng(image, path), "");
  const PngReadResult back = ReadPng(path);
  ASSERT_TRUE(back.ok()) << back.error;
  ASSERT_EQ(back.image.rgba.size(), image.rgba.size());
  for (int y = 0; y < 9; ++y) {
    for (int x = 0; x < 16; ++x) {
      const auto a = image.At(x, y), b = back.image.At(x, y);
      EXPECT_EQ(a[0], b[0]);
      EXPECT_EQ(a[1], b[1]);
      EXPECT_EQ(a[2], b[2]);
      EXPECT_EQ(b[3], 255);
    }
  }
}

TEST(ImageTest, WritingLeavesNoTemporaryFileAndReplacesTheOldOne) {
  const auto dir = ScratchDir();
  const auto path = dir / "snap.png";
  std::ofstream(path) << "old";
  ASSERT_EQ(WritePng(Pattern(8, 8), path), "");
  EXPECT_TRUE(ReadPng(path).ok());
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
}

TEST(ImageTest, WriteErrorsNameTheFile) {
  const auto path = ScratchDir() / "missing_dir" / "snap.png";
  const std::string error = WritePng(Pattern(4, 4), path);
  EXPECT_EQ(error.rfind("png " + path.string() + ": cannot create ", 0), 0u) << error;
  EXPECT_NE(error.find("No such file or directory"), std::string::npos) << error;
  EXPECT_EQ(WritePng(Image{}, path),
            "png " + path.string() + ": the image is empty or its buffer has the wrong size");
}

TEST(ImageTest, ReadRejectsWhatIsNotAPng) {
  const auto path = ScratchDir() / "fake.png";
  std::ofstream(path) << "GIF89a and so on";
  EXPECT_EQ(ReadPng(path).error, "png " + path.string() + ": not a PNG file");
  // a PNG cut short
  const auto good = path.parent_path() / "good.png";
  ASSERT_EQ(WritePng(Pattern(64, 64), good), "");
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto cut = path.parent_path() / "cut.png";
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  const PngReadResult r = ReadPng(cut);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error.rfind("png " + cut.string() + ": ", 0), 0u) << r.error;
}

}  // namespace
}  // namespace twistbench::render
