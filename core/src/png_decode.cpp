#include "gf/png_decode.hpp"

#include <libdeflate.h>

#include <cstdint>
#include <cstring>
#include <vector>

namespace gf {
namespace {

using u8 = std::uint8_t;

std::uint32_t be32(const u8* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

bool is(const u8* type, const char* name) { return std::memcmp(type, name, 4) == 0; }

// Chunks cv::imdecode's libpng reads past without changing the pixels it returns (OpenCV sets no gamma, background
// or shift transform). Those that describe colour must come before the image data; text and time may come anywhere.
bool ignored_before_idat(const u8* t) {
  for (const char* n : {"gAMA", "cHRM", "sRGB", "iCCP", "sBIT", "bKGD", "pHYs"})
    if (is(t, n)) return true;
  return false;
}
bool ignored_anywhere(const u8* t) {
  for (const char* n : {"tEXt", "zTXt", "iTXt", "tIME"})
    if (is(t, n)) return true;
  return false;
}

// The largest image whose scratch buffers a thread keeps between calls (bigger ones use buffers of their own).
constexpr std::size_t kKeptScratch = std::size_t{64} << 20;

struct Scratch {
  libdeflate_decompressor* inflater = libdeflate_alloc_decompressor();
  std::vector<u8> idat, raw, zero;
  Scratch() = default;
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  ~Scratch() { libdeflate_free_decompressor(inflater); }
};

// The Sub filter with the pixel to the left carried in registers: each byte waits on an add, not on a store of
// the byte three before it (the common filter: libpng's writer picks it for photos and synthetic scenes alike).
template <std::size_t Bpp>  // 1, 2 or 4 bytes a pixel; 3 is written out below (GCC makes this loop 4x slower for 3)
void unsub(u8* c, std::size_t len) {
  u8 left[Bpp] = {};
  for (std::size_t x = 0; x < len; x += Bpp)
    for (std::size_t k = 0; k < Bpp; ++k) c[x + k] = left[k] = static_cast<u8>(c[x + k] + left[k]);
}

// Undoes one row's PNG filter in place (`prev`: the row above, already unfiltered; zeros for the first row).
void unfilter(u8* c, const u8* prev, std::size_t len, std::size_t bpp, u8 filter) {
  switch (filter) {
    case 0:
      break;
    case 1:
      switch (bpp) {
        case 1: unsub<1>(c, len); break;
        case 2: unsub<2>(c, len); break;
        case 3: {
          u8 r = 0, g = 0, b = 0;
          for (std::size_t x = 0; x < len; x += 3) {
            c[x] = r = static_cast<u8>(c[x] + r);
            c[x + 1] = g = static_cast<u8>(c[x + 1] + g);
            c[x + 2] = b = static_cast<u8>(c[x + 2] + b);
          }
          break;
        }
        default: unsub<4>(c, len); break;
      }
      break;
    case 2:
      for (std::size_t x = 0; x < len; ++x) c[x] = static_cast<u8>(c[x] + prev[x]);
      break;
    case 3:
      for (std::size_t x = 0; x < bpp; ++x) c[x] = static_cast<u8>(c[x] + (prev[x] >> 1));
      for (std::size_t x = bpp; x < len; ++x) c[x] = static_cast<u8>(c[x] + ((c[x - bpp] + prev[x]) >> 1));
      break;
    default:  // 4, Paeth (the filter bytes were checked before)
      for (std::size_t x = 0; x < bpp; ++x) c[x] = static_cast<u8>(c[x] + prev[x]);
      for (std::size_t x = bpp; x < len; ++x) {
        const int a = c[x - bpp], b = prev[x], d = prev[x - bpp];
        const int p = a + b - d;
        const int pa = p > a ? p - a : a - p, pb = p > b ? p - b : b - p, pd = p > d ? p - d : d - p;
        c[x] = static_cast<u8>(c[x] + ((pa <= pb && pa <= pd) ? a : (pb <= pd ? b : d)));
      }
      break;
  }
}

// One unfiltered row of `channels` bytes a pixel to the output row: BGR (alpha dropped, grey copied) or grey.
void convert_row(const u8* in, u8* out, std::size_t w, int channels, bool grey) {
  switch (channels) {
    case 1:
      if (grey) {
        std::memcpy(out, in, w);
      } else {
        for (std::size_t x = 0; x < w; ++x) out[3 * x] = out[3 * x + 1] = out[3 * x + 2] = in[x];
      }
      break;
    case 2:
      if (grey) {
        for (std::size_t x = 0; x < w; ++x) out[x] = in[2 * x];
      } else {
        for (std::size_t x = 0; x < w; ++x) out[3 * x] = out[3 * x + 1] = out[3 * x + 2] = in[2 * x];
      }
      break;
    case 3:
      for (std::size_t x = 0; x < w; ++x) {
        out[3 * x] = in[3 * x + 2];
        out[3 * x + 1] = in[3 * x + 1];
        out[3 * x + 2] = in[3 * x];
      }
      break;
    default:  // 4
      for (std::size_t x = 0; x < w; ++x) {
        out[3 * x] = in[4 * x + 2];
        out[3 * x + 1] = in[4 * x + 1];
        out[3 * x + 2] = in[4 * x];
      }
      break;
  }
}

}  // namespace

bool decode_png_fast(const unsigned char* bytes, std::size_t n, bool grey, cv::Mat& out) {
  static constexpr u8 kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes == nullptr || n < 8 + 25 + 12 || std::memcmp(bytes, kSignature, 8) != 0) return false;

  // The chunks: IHDR first, the IDAT run, IEND; CRCs checked (libpng refuses a bad one in a critical chunk).
  std::uint32_t w = 0, h = 0;
  int channels = 0;
  const u8* first_idat = nullptr;
  std::size_t idat_chunks = 0, idat_bytes = 0;
  enum { kBefore, kIn, kAfter } stage = kBefore;
  bool ended = false;
  std::size_t pos = 8;
  while (!ended) {
    if (n - pos < 12) return false;
    const std::uint32_t len = be32(bytes + pos);
    if (len > 0x7fffffffu || n - pos - 12 < len) return false;
    const u8* type = bytes + pos + 4;
    const u8* data = type + 4;
    if (libdeflate_crc32(0, type, std::size_t{len} + 4) != be32(data + len)) return false;
    if (pos == 8) {
      if (!is(type, "IHDR") || len != 13) return false;
      w = be32(data);
      h = be32(data + 4);
      const u8 depth = data[8], color = data[9], compression = data[10], filter = data[11], interlace = data[12];
      // libpng's own size limit is 1,000,000 a side, OpenCV's 2^30 pixels: leave anything near them to OpenCV.
      if (w == 0 || h == 0 || w > 1000000 || h > 1000000 || std::uint64_t{w} * h > (std::uint64_t{1} << 30)) return false;
      if (depth != 8 || compression != 0 || filter != 0 || interlace != 0) return false;
      switch (color) {
        case 0: channels = 1; break;
        case 4: channels = 2; break;
        case 2: channels = 3; break;
        case 6: channels = 4; break;
        default: return false;  // palette, or invalid
      }
      if (grey && channels > 2) return false;  // libpng's RGB-to-grey weighting: OpenCV's
    } else if (is(type, "IDAT")) {
      if (stage == kAfter) return false;
      if (stage == kBefore) first_idat = data;
      stage = kIn;
      ++idat_chunks;
      idat_bytes += len;
    } else if (is(type, "IEND")) {
      if (stage == kBefore || len != 0) return false;
      ended = true;
    } else if (ignored_anywhere(type) || (stage == kBefore && ignored_before_idat(type))) {
      // read past
    } else {
      return false;  // IHDR again, PLTE, tRNS, eXIf, anything else: OpenCV decides
    }
    if (stage == kIn && !is(type, "IDAT")) stage = kAfter;
    pos += std::size_t{len} + 12;
  }
  if (idat_bytes < 2) return false;

  const std::size_t row_bytes = std::size_t{w} * static_cast<std::size_t>(channels);
  const std::size_t raw_size = (row_bytes + 1) * h;

  thread_local Scratch scratch;
  std::vector<u8> own_idat, own_raw;
  const bool keep = raw_size <= kKeptScratch;
  std::vector<u8>& idat = keep ? scratch.idat : own_idat;
  std::vector<u8>& raw = keep ? scratch.raw : own_raw;

  // The zlib stream: one IDAT as it is, several joined.
  const u8* z = first_idat;
  if (idat_chunks > 1) {
    idat.resize(idat_bytes);
    std::size_t at = 0;
    for (std::size_t p = 8; at < idat_bytes;) {
      const std::uint32_t len = be32(bytes + p);
      if (is(bytes + p + 4, "IDAT")) {
        std::memcpy(idat.data() + at, bytes + p + 8, len);
        at += len;
      }
      p += std::size_t{len} + 12;
    }
    z = idat.data();
  }
  // zlib reads with the window its header declares and refuses a distance beyond it; libdeflate reads the whole
  // buffer. The same answer only when no distance can exceed the window: a 32 KiB window, or an image smaller.
  if ((z[0] & 0x0f) != 8 || (z[0] >> 4) > 7) return false;
  if ((z[0] >> 4) < 7 && raw_size > (std::size_t{1} << ((z[0] >> 4) + 8))) return false;

  if (scratch.inflater == nullptr) return false;
  if (raw.size() < raw_size) raw.resize(raw_size);
  std::size_t used_in = 0, made = 0;
  if (libdeflate_zlib_decompress_ex(scratch.inflater, z, idat_bytes, raw.data(), raw_size, &used_in, &made) !=
          LIBDEFLATE_SUCCESS ||
      used_in != idat_bytes || made != raw_size)
    return false;
  for (std::size_t y = 0; y < h; ++y)
    if (raw[y * (row_bytes + 1)] > 4) return false;  // libpng: "bad adaptive filter value"

  if (scratch.zero.size() < row_bytes) scratch.zero.assign(row_bytes, 0);
  out.create(static_cast<int>(h), static_cast<int>(w), grey ? CV_8UC1 : CV_8UC3);
  const u8* prev = scratch.zero.data();
  for (std::size_t y = 0; y < h; ++y) {
    u8* row = raw.data() + y * (row_bytes + 1);
    u8* cur = row + 1;
    unfilter(cur, prev, row_bytes, static_cast<std::size_t>(channels), row[0]);
    convert_row(cur, out.ptr<u8>(static_cast<int>(y)), w, channels, grey);
    prev = cur;
  }
  return true;
}

}  // namespace gf
