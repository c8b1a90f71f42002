// The one image I/O unit: PNG encoding round-trips through the decoder that the glTF loader
// uses, headers are read without decoding, and failures say why.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "base/image_io.hpp"

namespace fs = std::filesystem;

namespace skin {
namespace {

std::vector<std::uint8_t> gradient(int width, int height, int channels) {
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * height * channels);
  for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<std::uint8_t>(i * 37);
  return pixels;
}

TEST(ImageIo, PngRoundTripsForEveryChannelCount) {
  for (int channels = 1; channels <= 4; ++channels) {
    SCOPED_TRACE(channels);
    const std::vector<std::uint8_t> pixels = gradient(5, 3, channels);
    const std::vector<std::uint8_t> png = encodePng(5, 3, channels, pixels);
    ASSERT_FALSE(png.empty());
    ImageHeader header;
    std::string why;
    ASSERT_TRUE(readPngOrJpegHeader(png.data(), png.size(), &header, &why)) << why;
    EXPECT_EQ(header.width, 5);
    EXPECT_EQ(header.height, 3);
    EXPECT_EQ(header.channels, channels);
    DecodedImage decoded;
    ASSERT_TRUE(decodePngOrJpeg(png.data(), png.size(), 0, &decoded, &why)) << why;
    EXPECT_EQ(decoded.width, 5);
    EXPECT_EQ(decoded.height, 3);
    EXPECT_EQ(decoded.channels, channels);
    EXPECT_EQ(decoded.pixels, pixels);
  }
}

TEST(ImageIo, DecodeConvertsToTheChannelCountAsked) {
  const std::vector<std::uint8_t> grey = {10, 20, 30, 40};
  const std::vector<std::uint8_t> png = encodePng(2, 2, 1, grey);
  DecodedImage rgba;
  std::string why;
  ASSERT_TRUE(decodePngOrJpeg(png.data(), png.size(), 4, &rgba, &why)) << why;
  EXPECT_EQ(rgba.channels, 4);
  EXPECT_EQ(rgba.pixels, (std::vector<std::uint8_t>{10, 10, 10, 255, 20, 20, 20, 255, 30, 30, 30,
                                                    255, 40, 40, 40, 255}));
}

TEST(ImageIo, EncodeRefusesPixelsThatDoNotMatchTheSize) {
  EXPECT_TRUE(encodePng(4, 4, 3, std::vector<std::uint8_t>(4 * 4 * 3 - 1)).empty());
  EXPECT_TRUE(encodePng(0, 4, 3, {}).empty());
  EXPECT_TRUE(encodePng(1, 1, 5, std::vector<std::uint8_t>(5)).empty());
}

TEST(ImageIo, GarbageAndTruncatedFilesSayWhy) {
  const std::vector<std::uint8_t> garbage = {'n', 'o', 't', ' ', 'a', 'n', ' ', 'i', 'm', 'g'};
  ImageHeader header;
  DecodedImage decoded;
  std::string why;
  EXPECT_FALSE(readPngOrJpegHeader(garbage.data(), garbage.size(), &header, &why));
  EXPECT_FALSE(why.empty());
  why.clear();
  std::vector<std::uint8_t> png = encodePng(8, 8, 3, gradient(8, 8, 3));
  png.resize(png.size() / 2);
  EXPECT_FALSE(decodePngOrJpeg(png.data(), png.size(), 0, &decoded, &why));
  EXPECT_FALSE(why.empty());
}

TEST(ImageIo, WritePngThenReadTheFileBack) {
  const fs::path dir = fs::temp_directory_path() / ("skin-image-io-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "stage.png").string();
  const std::vector<std::uint8_t> pixels = gradient(6, 4, 4);
  writePng(path, 6, 4, 4, pixels);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  DecodedImage decoded;
  std::string why;
  ASSERT_TRUE(readPngOrJpegFile(path, 0, &decoded, &why)) << why;
  EXPECT_EQ(decoded.pixels, pixels);
  fs::remove_all(dir);

  EXPECT_FALSE(readPngOrJpegFile(path, 4, &decoded, &why));
  EXPECT_EQ(why, std::strerror(ENOENT));
  try {
    writePng(path, 6, 4, 4, pixels);
    FAIL() << "wrote into a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot write PNG (" + std::strerror(ENOENT) + ")");
  }
}

TEST(ImageIo, FlipRowsSwapsTopAndBottom) {
  const std::vector<int> rows = {1, 2, 3, 4, 5, 6};  // 2 wide, 3 high, 1 channel
  EXPECT_EQ(flipRows(rows, 2, 3, 1), (std::vector<int>{5, 6, 3, 4, 1, 2}));
}

}  // namespace
}  // namespace skin
