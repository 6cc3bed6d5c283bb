// The PNG encoder: signature, header and the zlib stream decode back to the pixels.
#include <gtest/gtest.h>
#include <zlib.h>

#include "reconplan/benchmark/png_writer.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) | (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}

TEST(PngWriter, EncodesARgbImageThatDecodesBack) {
  Image8 image{3, 2, 3, {}};
  for (int i = 0; i < 18; ++i) image.pixels.push_back(static_cast<std::uint8_t>(i * 13));
  const std::string png = encode_png(image);
  ASSERT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(be32(png, 8), 13u);
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(png, 16), 3u);
  EXPECT_EQ(be32(png, 20), 2u);
  EXPECT_EQ(png[24], 8);  // bit depth
  EXPECT_EQ(png[25], 2);  // RGB
  // IHDR CRC covers type + data.
  EXPECT_EQ(be32(png, 29), static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(png.data() + 12), 17)));
  const std::size_t idat = 33;
  ASSERT_EQ(png.substr(idat + 4, 4), "IDAT");
  const std::uint32_t length = be32(png, idat);
  std::string raw(2 * (1 + 9), '\0');
  uLongf raw_size = raw.size();
  ASSERT_EQ(uncompress(reinterpret_cast<Bytef*>(raw.data()), &raw_size,
                       reinterpret_cast<const Bytef*>(png.data() + idat + 8), length), Z_OK);
  ASSERT_EQ(raw_size, 20u);
  EXPECT_EQ(raw[0], 0);   // filter byte of row 0
  EXPECT_EQ(raw[10], 0);  // filter byte of row 1
  for (int i = 0; i < 9; ++i) EXPECT_EQ(std::uint8_t(raw[1 + i]), image.pixels[i]);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(std::uint8_t(raw[11 + i]), image.pixels[9 + i]);
  EXPECT_EQ(png.substr(png.size() - 8, 4), "IEND");
}

TEST(PngWriter, RejectsInconsistentImages) {
  EXPECT_THROW(encode_png(Image8{2, 2, 1, {1, 2, 3}}), Error);
  EXPECT_THROW(encode_png(Image8{2, 2, 4, std::vector<std::uint8_t>(16)}), Error);
  EXPECT_THROW(write_png("/nonexistent-dir/x.png", Image8{1, 1, 1, {0}}), InputError);
}

}  // namespace
}  // namespace reconplan
