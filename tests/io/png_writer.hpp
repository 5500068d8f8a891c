#pragma once
// Writes PNG files byte by byte for the PNG fast path's tests and fuzz target: any colour type, bit depth 8, the row
// filter chosen per row, extra chunks placed before or after the image data, CRCs fixed or not. cv::imencode writes
// only what libpng's writer chooses (no grey + alpha, one filter), so the decoder's other paths need this.
#include <libdeflate.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace gf::testing_png {

using Bytes = std::vector<unsigned char>;

inline void put32(Bytes& b, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<unsigned char>(v >> s));
}

inline void chunk(Bytes& png, const char* type, const Bytes& data) {
  put32(png, static_cast<std::uint32_t>(data.size()));
  const std::size_t at = png.size();
  png.insert(png.end(), type, type + 4);
  png.insert(png.end(), data.begin(), data.end());
  put32(png, static_cast<std::uint32_t>(libdeflate_crc32(0, png.data() + at, data.size() + 4)));
}

// The bytes of one row after PNG filter `f` (0-4), from the unfiltered row and the one above (zeros for the first).
inline Bytes filter_row(const unsigned char* row, const unsigned char* prev, std::size_t len, std::size_t bpp, int f) {
  Bytes out(len + 1);
  out[0] = static_cast<unsigned char>(f);
  for (std::size_t x = 0; x < len; ++x) {
    const int a = x >= bpp ? row[x - bpp] : 0, b = prev[x], c = x >= bpp ? prev[x - bpp] : 0;
    int pred = 0;
    switch (f) {
      case 1: pred = a; break;
      case 2: pred = b; break;
      case 3: pred = (a + b) / 2; break;
      case 4: {
        const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
        pred = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
        break;
      }
      default: break;
    }
    out[x + 1] = static_cast<unsigned char>(row[x] - pred);
  }
  return out;
}

inline int channels_of(int color_type) {
  switch (color_type) {
    case 0: return 1;
    case 4: return 2;
    case 2: return 3;
    case 6: return 4;
    default: return 1;  // 3 (palette): one index a pixel
  }
}

// The zlib stream of `raw`, compressed at `level` (0 stores).
inline Bytes zlib(const Bytes& raw, int level) {
  libdeflate_compressor* c = libdeflate_alloc_compressor(level);
  Bytes z(libdeflate_zlib_compress_bound(c, raw.size()));
  z.resize(libdeflate_zlib_compress(c, raw.data(), raw.size(), z.data(), z.size()));
  libdeflate_free_compressor(c);
  return z;
}

struct Spec {
  std::uint32_t w = 8, h = 6;
  int color_type = 2;
  int interlace = 0;
  int level = 6;
  std::vector<int> filters = {0, 1, 2, 3, 4};  // row y uses filters[y % size]
  std::size_t idat_split = 0;                  // 0: one IDAT chunk; else at most this many bytes each
  std::vector<std::pair<std::string, Bytes>> before, after;  // chunks before / after the image data
};

inline Bytes png_from_rows(const Spec& s, const Bytes& raw);

// A PNG of `pixels` (w * h * channels bytes, rows top down, R G B A order as PNG stores them).
inline Bytes make_png(const Spec& s, const Bytes& pixels) {
  const std::size_t bpp = static_cast<std::size_t>(channels_of(s.color_type)), len = s.w * bpp;
  Bytes raw;
  const Bytes zero(len, 0);
  for (std::uint32_t y = 0; y < s.h; ++y) {
    const unsigned char* row = pixels.data() + y * len;
    const unsigned char* prev = y == 0 ? zero.data() : pixels.data() + (y - 1) * len;
    const Bytes f = filter_row(row, prev, len, bpp, s.filters[y % s.filters.size()]);
    raw.insert(raw.end(), f.begin(), f.end());
  }
  return png_from_rows(s, raw);
}

// A PNG whose image data is `raw`, the filtered rows (each its filter byte first) as they are, compressed.
inline Bytes png_from_rows(const Spec& s, const Bytes& raw) {
  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Bytes ihdr;
  put32(ihdr, s.w);
  put32(ihdr, s.h);
  ihdr.insert(ihdr.end(), {8, static_cast<unsigned char>(s.color_type), 0, 0, static_cast<unsigned char>(s.interlace)});
  chunk(png, "IHDR", ihdr);
  for (const auto& [t, d] : s.before) chunk(png, t.c_str(), d);
  const Bytes z = zlib(raw, s.level);
  const std::size_t step = s.idat_split == 0 ? z.size() : s.idat_split;
  for (std::size_t at = 0; at < z.size(); at += step)
    chunk(png, "IDAT", Bytes(z.begin() + static_cast<long>(at), z.begin() + static_cast<long>(std::min(z.size(), at + step))));
  for (const auto& [t, d] : s.after) chunk(png, t.c_str(), d);
  chunk(png, "IEND", {});
  return png;
}

// Rewrites every chunk's CRC to match its bytes (the fuzz target, so that mutations reach past the CRC check).
inline void fix_crcs(Bytes& png) {
  if (png.size() < 8) return;
  for (std::size_t pos = 8; png.size() - pos >= 12;) {
    const std::uint32_t len = (std::uint32_t{png[pos]} << 24) | (std::uint32_t{png[pos + 1]} << 16) |
                              (std::uint32_t{png[pos + 2]} << 8) | png[pos + 3];
    if (len > png.size() - pos - 12) return;
    const std::uint32_t crc = static_cast<std::uint32_t>(libdeflate_crc32(0, png.data() + pos + 4, std::size_t{len} + 4));
    for (int i = 0; i < 4; ++i) png[pos + 8 + len + i] = static_cast<unsigned char>(crc >> (24 - 8 * i));
    pos += std::size_t{len} + 12;
  }
}

}  // namespace gf::testing_png
