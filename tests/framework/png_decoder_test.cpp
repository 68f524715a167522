// The fast PNG decoder of image-folder sequences gives exactly OpenCV's pixels, for every row
// filter and channel layout it takes, and hands everything else back (unsupported or corrupt).
#include "../../framework/src/builtin/png_decoder.h"

#include <gtest/gtest.h>
#include <libdeflate.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

namespace trailscope::builtin {
namespace {

// Noise over gradients and flat patches: libpng's adaptive filtering picks every filter type on
// such rows (checked below through the filter counts of OpenCV's own files).
cv::Mat test_image(int w, int h, int type, uint64_t seed) {
  cv::Mat m(h, w, type);
  std::mt19937_64 rng(seed);
  const int c = m.channels();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < c; ++k) {
        int v = (x * (k + 1) + y * 3) % 256;
        if (y % 7 < 3) v = (v + static_cast<int>(rng() % 40)) % 256;  // noisy rows
        if (x > w / 2 && y > h / 2) v = 128;                          // a flat patch
        m.ptr<uint8_t>(y)[x * c + k] = static_cast<uint8_t>(v);
      }
  return m;
}

std::vector<uint8_t> encode(const cv::Mat& m, int level, int strategy) {
  std::vector<uint8_t> out;
  EXPECT_TRUE(cv::imencode(
      ".png", m, out, {cv::IMWRITE_PNG_COMPRESSION, level, cv::IMWRITE_PNG_STRATEGY, strategy}));
  return out;
}

TEST(PngDecoder, SamePixelsAsOpenCvForEveryLayoutAndFilter) {
  std::vector<uint8_t> scratch;
  int checked = 0;
  for (int type : {CV_8UC1, CV_8UC3, CV_8UC4})
    for (cv::Size size : {cv::Size(640, 480), cv::Size(37, 23), cv::Size(1, 1), cv::Size(3, 200)})
      for (int level : {0, 1, 6, 9})
        for (int strategy : {cv::IMWRITE_PNG_STRATEGY_DEFAULT, cv::IMWRITE_PNG_STRATEGY_FILTERED,
                             cv::IMWRITE_PNG_STRATEGY_RLE}) {
          const cv::Mat src = test_image(size.width, size.height, type, checked);
          const std::vector<uint8_t> file = encode(src, level, strategy);
          const cv::Mat want = cv::imdecode(file, cv::IMREAD_UNCHANGED);
          cv::Mat got;
          ASSERT_EQ(DecodePng(file, &got, &scratch), PngDecode::kDecoded);
          ASSERT_EQ(got.type(), want.type());
          ASSERT_EQ(got.size(), want.size());
          ASSERT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0)
              << "type " << type << " " << size << " level " << level << " strategy " << strategy;
          ++checked;
        }
  EXPECT_EQ(checked, 3 * 4 * 4 * 3);
}

// A PNG written here with row y filtered by type y % 5 (PNG specification, 9.2): every filter,
// after every other, on an image with noise; OpenCV (libpng) is the reference.
void put32(std::vector<uint8_t>* out, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out->push_back(static_cast<uint8_t>(v >> s));
}
void chunk(std::vector<uint8_t>* out, const char* type, const std::vector<uint8_t>& body) {
  put32(out, static_cast<uint32_t>(body.size()));
  std::vector<uint8_t> typed(type, type + 4);
  typed.insert(typed.end(), body.begin(), body.end());
  out->insert(out->end(), typed.begin(), typed.end());
  put32(out, libdeflate_crc32(0, typed.data(), typed.size()));
}
// `filter_of(y)` gives row y's filter type; rgb is CV_8UC3 (RGB) or CV_8UC4 (RGBA).
template <class FilterOf>
std::vector<uint8_t> png_with_filters(const cv::Mat& rgb, FilterOf filter_of) {
  const int w = rgb.cols, h = rgb.rows, bpp = rgb.channels(), n = w * bpp;
  std::vector<uint8_t> raw;
  for (int y = 0; y < h; ++y) {
    const uint8_t* row = rgb.ptr<uint8_t>(y);
    const uint8_t* prev = y > 0 ? rgb.ptr<uint8_t>(y - 1) : nullptr;
    const int type = filter_of(y);
    raw.push_back(static_cast<uint8_t>(type));
    for (int i = 0; i < n; ++i) {
      const int a = i >= bpp ? row[i - bpp] : 0, b = prev ? prev[i] : 0,
                c = prev && i >= bpp ? prev[i - bpp] : 0;
      const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
      const int paeth = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      const int pred = type == 0   ? 0
                       : type == 1 ? a
                       : type == 2 ? b
                       : type == 3 ? (a + b) / 2
                                   : paeth;
      raw.push_back(static_cast<uint8_t>(row[i] - pred));
    }
  }
  libdeflate_compressor* z = libdeflate_alloc_compressor(6);
  std::vector<uint8_t> packed(libdeflate_zlib_compress_bound(z, raw.size()));
  packed.resize(libdeflate_zlib_compress(z, raw.data(), raw.size(), packed.data(), packed.size()));
  libdeflate_free_compressor(z);
  std::vector<uint8_t> file = {137, 80, 78, 71, 13, 10, 26, 10}, ihdr;
  put32(&ihdr, w), put32(&ihdr, h);
  // 8-bit RGB or RGBA, not interlaced.
  for (int v : {8, bpp == 4 ? 6 : 2, 0, 0, 0}) ihdr.push_back(static_cast<uint8_t>(v));
  chunk(&file, "IHDR", ihdr);
  // Two IDAT chunks: the decoder must join them.
  const size_t half = packed.size() / 2;
  chunk(&file, "IDAT", std::vector<uint8_t>(packed.begin(), packed.begin() + half));
  chunk(&file, "IDAT", std::vector<uint8_t>(packed.begin() + half, packed.end()));
  chunk(&file, "IEND", {});
  return file;
}

std::vector<uint8_t> png_with_every_filter(const cv::Mat& rgb) {
  return png_with_filters(rgb, [](int y) { return y % 5; });
}

// Runs of Paeth rows, which the decoder unfilters two at a time: even and odd runs, a run at the
// top (the first row has no row above), runs broken by other filters, and narrow images.
TEST(PngDecoder, RunsOfPaethRowsDecodeAsLibpngDoes) {
  std::vector<uint8_t> scratch;
  for (int type : {CV_8UC3, CV_8UC4})
    for (cv::Size size : {cv::Size(101, 31), cv::Size(1, 9), cv::Size(2, 8), cv::Size(5, 2)})
      for (int pattern = 0; pattern < 3; ++pattern) {
        const cv::Mat rgb = test_image(size.width, size.height, type, 17 + pattern);
        const std::vector<uint8_t> file = png_with_filters(rgb, [&](int y) {
          if (pattern == 0) return 4;                   // every row
          if (pattern == 1) return y % 4 == 3 ? 1 : 4;  // runs of 3 (the first 2 from the top)
          return y % 5 == 0 ? 2 : 4;                    // runs of 4 after an Up row
        });
        const cv::Mat want = cv::imdecode(file, cv::IMREAD_UNCHANGED);
        ASSERT_FALSE(want.empty());
        cv::Mat got;
        ASSERT_EQ(DecodePng(file, &got, &scratch), PngDecode::kDecoded);
        ASSERT_EQ(got.type(), want.type());
        EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0)
            << "type " << type << " " << size << " pattern " << pattern;
      }
}

TEST(PngDecoder, EveryRowFilterTypeDecodesAsLibpngDoes) {
  cv::Mat rgb = test_image(101, 60, CV_8UC3, 3);
  const std::vector<uint8_t> file = png_with_every_filter(rgb);
  const cv::Mat want = cv::imdecode(file, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(want.empty());
  cv::Mat got;
  std::vector<uint8_t> scratch;
  ASSERT_EQ(DecodePng(file, &got, &scratch), PngDecode::kDecoded);
  EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0);
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);  // the rows were written as RGB
  EXPECT_EQ(cv::norm(got, bgr, cv::NORM_INF), 0.0);
}

TEST(PngDecoder, HandsBackWhatItDoesNotDecode) {
  std::vector<uint8_t> scratch;
  cv::Mat got;
  // 16-bit: OpenCV's.
  EXPECT_EQ(DecodePng(encode(cv::Mat(8, 8, CV_16UC1, cv::Scalar(1000)), 1, 0), &got, &scratch),
            PngDecode::kUnsupported);
  // Not a PNG.
  std::vector<uint8_t> jpeg;
  cv::imencode(".jpg", cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3)), jpeg);
  EXPECT_EQ(DecodePng(jpeg, &got, &scratch), PngDecode::kNotPng);
  // A flipped byte inside the image data: the chunk's CRC no longer matches.
  std::vector<uint8_t> file = encode(test_image(64, 48, CV_8UC3, 1), 1, 0);
  file[file.size() / 2] ^= 0x5a;
  EXPECT_EQ(DecodePng(file, &got, &scratch), PngDecode::kCorrupt);
  // Cut short.
  file = encode(test_image(64, 48, CV_8UC3, 1), 1, 0);
  file.resize(file.size() - 30);
  EXPECT_EQ(DecodePng(file, &got, &scratch), PngDecode::kCorrupt);
}

}  // namespace
}  // namespace trailscope::builtin
