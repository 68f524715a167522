#include "png_decoder.h"

#include <libdeflate.h>

#include <cstring>
#include <memory>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <opencv2/imgproc.hpp>

namespace trailscope::builtin {

namespace {

uint32_t be32(const uint8_t* p) {
  return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | uint32_t(p[3]);
}

// The Paeth predictor (PNG specification, 9.4): of a (left), b (above), c (above left), the one
// nearest to a + b - c; ties go to a, then b.
inline uint8_t paeth(int a, int b, int c) {
  const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
  if (pa <= pb && pa <= pc) return static_cast<uint8_t>(a);
  return static_cast<uint8_t>(pb <= pc ? b : c);
}

// Undoes one row's filter in place; `prev` is the previous unfiltered row (null for the first,
// which the specification treats as zeros). bpp: bytes per pixel.
template <int kBpp>
bool unfilter_row(int type, uint8_t* row, const uint8_t* prev, size_t n) {
  switch (type) {
    case 0:
      return true;
    case 1:
      for (size_t i = kBpp; i < n; ++i) row[i] = static_cast<uint8_t>(row[i] + row[i - kBpp]);
      return true;
    case 2:
      if (prev)
        for (size_t i = 0; i < n; ++i) row[i] = static_cast<uint8_t>(row[i] + prev[i]);
      return true;
    case 3:
      if (prev) {
        for (size_t i = 0; i < kBpp; ++i) row[i] = static_cast<uint8_t>(row[i] + (prev[i] >> 1));
        for (size_t i = kBpp; i < n; ++i)
          row[i] = static_cast<uint8_t>(row[i] + ((row[i - kBpp] + prev[i]) >> 1));
      } else {
        for (size_t i = kBpp; i < n; ++i)
          row[i] = static_cast<uint8_t>(row[i] + (row[i - kBpp] >> 1));
      }
      return true;
    case 4:
      if (prev) {
        for (size_t i = 0; i < kBpp; ++i) row[i] = static_cast<uint8_t>(row[i] + prev[i]);
        for (size_t i = kBpp; i < n; ++i)
          row[i] = static_cast<uint8_t>(row[i] + paeth(row[i - kBpp], prev[i], prev[i - kBpp]));
      } else {  // b = c = 0: Paeth picks a, as Sub
        for (size_t i = kBpp; i < n; ++i) row[i] = static_cast<uint8_t>(row[i] + row[i - kBpp]);
      }
      return true;
  }
  return false;
}

#if defined(__SSE2__)
// Paeth rows of 3- or 4-byte pixels, a pixel at a time with its channels side by side in 16-bit
// lanes (the same predictor as paeth() above, without its branches). Each step loads and stores 4
// bytes: for 3-byte pixels the 4th is the next pixel's first, still filtered, and goes back
// unchanged (its predictor lane is masked to 0); the buffer has slack after the last row.
template <int kBpp>
void unpaeth_sse2(uint8_t* row, const uint8_t* prev, size_t n) {
  static_assert(kBpp == 3 || kBpp == 4);
  const __m128i zero = _mm_setzero_si128();
  auto load = [&](const uint8_t* p) {
    int32_t v;
    std::memcpy(&v, p, 4);
    return _mm_unpacklo_epi8(_mm_cvtsi32_si128(v), zero);
  };
  auto abs16 = [&](__m128i v) { return _mm_max_epi16(v, _mm_sub_epi16(zero, v)); };
  auto select = [](__m128i mask, __m128i if_set, __m128i if_clear) {
    return _mm_or_si128(_mm_and_si128(mask, if_set), _mm_andnot_si128(mask, if_clear));
  };
  const __m128i lanes = kBpp == 4 ? _mm_set_epi16(0, 0, 0, 0, -1, -1, -1, -1)
                                  : _mm_set_epi16(0, 0, 0, 0, 0, -1, -1, -1);
  __m128i a = zero, c = zero;
  for (size_t i = 0; i < n; i += kBpp) {
    const __m128i b = load(prev + i);
    const __m128i pa = abs16(_mm_sub_epi16(b, c)), pb = abs16(_mm_sub_epi16(a, c));
    const __m128i pc = abs16(_mm_sub_epi16(_mm_add_epi16(a, b), _mm_add_epi16(c, c)));
    // b unless c is strictly nearer; a unless one of them is strictly nearer.
    const __m128i nearer_bc = select(_mm_cmpgt_epi16(pb, pc), c, b);
    const __m128i pred =
        _mm_and_si128(select(_mm_cmpgt_epi16(pa, _mm_min_epi16(pb, pc)), nearer_bc, a), lanes);
    const __m128i x = load(row + i);
    const __m128i sum = _mm_add_epi8(_mm_packus_epi16(x, zero), _mm_packus_epi16(pred, zero));
    const int32_t out = _mm_cvtsi128_si32(sum);
    std::memcpy(row + i, &out, 4);
    a = _mm_unpacklo_epi8(sum, zero);
    c = b;
  }
}

// Two Paeth rows at once, the lower one a pixel behind: its pixel k-1 needs the upper row's pixels
// k-1 (above) and k-2 (above left), which the previous step made. The upper row's pixel in the low
// four 16-bit lanes, the lower row's in the high four; one dependency chain does both rows, so a
// pair costs about what one row costs in unpaeth_sse2 (the chain through `a` is what limits that
// loop, not the work in it). Same predictor, same 4-byte loads and stores and slack as there.
template <int kBpp>
void unpaeth_pair_sse2(uint8_t* up, uint8_t* lo, const uint8_t* prev, size_t n) {
  static_assert(kBpp == 3 || kBpp == 4);
  const __m128i zero = _mm_setzero_si128();
  auto load = [&](const uint8_t* p) {
    int32_t v;
    std::memcpy(&v, p, 4);
    return _mm_unpacklo_epi8(_mm_cvtsi32_si128(v), zero);
  };
  auto abs16 = [&](__m128i v) { return _mm_max_epi16(v, _mm_sub_epi16(zero, v)); };
  auto select = [](__m128i mask, __m128i if_set, __m128i if_clear) {
    return _mm_or_si128(_mm_and_si128(mask, if_set), _mm_andnot_si128(mask, if_clear));
  };
  const __m128i lanes =
      kBpp == 4 ? _mm_set1_epi16(-1) : _mm_set_epi16(0, -1, -1, -1, 0, -1, -1, -1);
  const __m128i low_half = _mm_set_epi16(0, 0, 0, 0, -1, -1, -1, -1);
  const size_t w = n / kBpp;
  // a: (upper k-1, lower k-2); b: (prev k, upper k-1); c: (prev k-1, upper k-2). Left of and above
  // the left edge are 0, so the lower row starts with a = c = 0.
  __m128i a = zero, c = zero, b = load(prev);
  for (size_t k = 0; k <= w; ++k) {
    const __m128i pa = abs16(_mm_sub_epi16(b, c)), pb = abs16(_mm_sub_epi16(a, c));
    const __m128i pc = abs16(_mm_sub_epi16(_mm_add_epi16(a, b), _mm_add_epi16(c, c)));
    const __m128i nearer_bc = select(_mm_cmpgt_epi16(pb, pc), c, b);
    const __m128i pred =
        _mm_and_si128(select(_mm_cmpgt_epi16(pa, _mm_min_epi16(pb, pc)), nearer_bc, a), lanes);
    // Past the right edge the upper lanes compute garbage that is not stored; before the left
    // edge the lower lanes likewise (k = 0).
    const __m128i x = _mm_unpacklo_epi64(load(up + k * kBpp), load(lo + (k ? k - 1 : 0) * kBpp));
    const __m128i sum = _mm_add_epi8(_mm_packus_epi16(x, zero), _mm_packus_epi16(pred, zero));
    if (k < w) {
      const int32_t out = _mm_cvtsi128_si32(sum);
      std::memcpy(up + k * kBpp, &out, 4);
    }
    if (k > 0) {
      const int32_t out = _mm_cvtsi128_si32(_mm_srli_si128(sum, 4));
      std::memcpy(lo + (k - 1) * kBpp, &out, 4);
    }
    const __m128i sum16 = _mm_unpacklo_epi8(sum, zero);
    c = k == 0 ? _mm_and_si128(b, low_half) : b;
    a = k == 0 ? _mm_and_si128(sum16, low_half) : sum16;
    b = _mm_unpacklo_epi64(k + 1 < w ? load(prev + (k + 1) * kBpp) : zero, sum16);
  }
}
#endif

template <int kBpp>
bool unfilter(uint8_t* data, int width, int height) {
  const size_t n = static_cast<size_t>(width) * kBpp, stride = n + 1;
  for (int y = 0; y < height; ++y) {
    uint8_t* row = data + y * stride;
#if defined(__SSE2__)
    if constexpr (kBpp >= 3) {
      if (row[0] == 4 && y > 0) {
        if (y + 1 < height && row[stride] == 4) {
          unpaeth_pair_sse2<kBpp>(row + 1, row + stride + 1, row + 1 - stride, n);
          ++y;
        } else {
          unpaeth_sse2<kBpp>(row + 1, row + 1 - stride, n);
        }
        continue;
      }
    }
#endif
    if (!unfilter_row<kBpp>(row[0], row + 1, y > 0 ? row + 1 - stride : nullptr, n)) return false;
  }
  return true;
}

struct Decompressor {
  libdeflate_decompressor* d = libdeflate_alloc_decompressor();
  ~Decompressor() { libdeflate_free_decompressor(d); }
};

}  // namespace

PngDecode DecodePng(const std::vector<uint8_t>& file, cv::Mat* image,
                    std::vector<uint8_t>* scratch) {
  static const uint8_t kSignature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  if (file.size() < 8 || std::memcmp(file.data(), kSignature, 8) != 0) return PngDecode::kNotPng;
  int width = 0, height = 0, channels = 0;
  bool have_header = false, have_end = false;
  std::vector<uint8_t> zdata;  // the IDAT chunks' bytes, concatenated
  size_t p = 8;
  while (p + 12 <= file.size() && !have_end) {
    const uint32_t len = be32(&file[p]);
    if (len > file.size() - p - 12) return PngDecode::kCorrupt;
    const uint8_t* type = &file[p + 4];
    const uint8_t* body = &file[p + 8];
    if (libdeflate_crc32(0, type, len + 4) != be32(body + len)) return PngDecode::kCorrupt;
    if (std::memcmp(type, "IHDR", 4) == 0) {
      if (len != 13) return PngDecode::kCorrupt;
      width = static_cast<int>(be32(body)), height = static_cast<int>(be32(body + 4));
      const int depth = body[8], color = body[9], interlace = body[12];
      if (width <= 0 || height <= 0 || width > (1 << 15) || height > (1 << 15))
        return PngDecode::kUnsupported;
      if (depth != 8 || interlace != 0 || body[10] != 0 || body[11] != 0)
        return PngDecode::kUnsupported;
      channels = color == 0 ? 1 : color == 2 ? 3 : color == 6 ? 4 : 0;
      if (channels == 0) return PngDecode::kUnsupported;  // palette, grey + alpha
      have_header = true;
    } else if (std::memcmp(type, "IDAT", 4) == 0) {
      zdata.insert(zdata.end(), body, body + len);
    } else if (std::memcmp(type, "IEND", 4) == 0) {
      have_end = true;
    } else if (!(std::memcmp(type, "tEXt", 4) == 0 || std::memcmp(type, "zTXt", 4) == 0 ||
                 std::memcmp(type, "iTXt", 4) == 0 || std::memcmp(type, "pHYs", 4) == 0 ||
                 std::memcmp(type, "tIME", 4) == 0)) {
      // Transparency, gamma, colour profiles and the rest could change what OpenCV gives: its
      // decoder reads those.
      return PngDecode::kUnsupported;
    }
    p += 12 + len;
  }
  if (!have_header || !have_end || zdata.empty()) return PngDecode::kCorrupt;

  const size_t stride = static_cast<size_t>(width) * channels + 1;
  const size_t total = stride * height;
  scratch->resize(total + 4);  // slack for the 4-byte loads and stores of unpaeth_sse2
  thread_local Decompressor decompressor;
  size_t got = 0;
  if (libdeflate_zlib_decompress(decompressor.d, zdata.data(), zdata.size(), scratch->data(), total,
                                 &got) != LIBDEFLATE_SUCCESS ||
      got != total)
    return PngDecode::kCorrupt;
  uint8_t* data = scratch->data();
  const bool ok = channels == 1   ? unfilter<1>(data, width, height)
                  : channels == 3 ? unfilter<3>(data, width, height)
                                  : unfilter<4>(data, width, height);
  if (!ok) return PngDecode::kCorrupt;
  // The rows without their filter bytes, in PNG's channel order; OpenCV's is BGR(A).
  const cv::Mat rows(height, width, CV_8UC(channels), data + 1, stride);
  if (channels == 1)
    rows.copyTo(*image);
  else
    cv::cvtColor(rows, *image, channels == 3 ? cv::COLOR_RGB2BGR : cv::COLOR_RGBA2BGRA);
  return PngDecode::kDecoded;
}

}  // namespace trailscope::builtin
