#include "gf/image_decode.hpp"

#include <cctype>
#include <cstdlib>
#include <cstring>

#include "gf/media.hpp"
#include "gf/png_decode.hpp"

namespace gf {

// The width and height an image file's header declares (PNG, JPEG, BMP, GIF), from its bytes, without decoding;
// nothing for another format or a header that cannot be read (the decoder then says what is wrong).
std::optional<std::pair<std::uint64_t, std::uint64_t>> declared_image_size(const unsigned char* h, std::size_t n) {
  if (h == nullptr || n < 32) return std::nullopt;
  using uchar = unsigned char;
  auto be32 = [](const uchar* p) { return (std::uint64_t{p[0]} << 24) | (p[1] << 16) | (p[2] << 8) | p[3]; };
  auto le32 = [](const uchar* p) { return std::uint64_t{p[0]} | (p[1] << 8) | (p[2] << 16) | (std::uint64_t{p[3]} << 24); };
  if (h[0] == 0x89 && h[1] == 'P' && h[2] == 'N' && h[3] == 'G' && h[12] == 'I' && h[13] == 'H' && h[14] == 'D' && h[15] == 'R')
    return std::make_pair(be32(h + 16), be32(h + 20));
  if (h[0] == 'B' && h[1] == 'M') {
    const auto w = static_cast<std::int32_t>(le32(h + 18)), ht = static_cast<std::int32_t>(le32(h + 22));
    return std::make_pair(static_cast<std::uint64_t>(std::abs(static_cast<long long>(w))),
                          static_cast<std::uint64_t>(std::abs(static_cast<long long>(ht))));
  }
  if (h[0] == 'G' && h[1] == 'I' && h[2] == 'F')
    return std::make_pair(static_cast<std::uint64_t>(h[6] | (h[7] << 8)), static_cast<std::uint64_t>(h[8] | (h[9] << 8)));
  if (h[0] == 0xFF && h[1] == 0xD8) {  // JPEG: walk the markers to the frame header (SOF0..SOF15 but DHT, JPG, DAC)
    std::size_t i = 2;
    while (i + 4 <= n) {
      if (h[i] != 0xFF) return std::nullopt;
      while (i + 1 < n && h[i + 1] == 0xFF) ++i;  // fill bytes
      if (i + 4 > n) return std::nullopt;
      const uchar m = h[i + 1];
      if (m == 0xD8 || (m >= 0xD0 && m <= 0xD7) || m == 0x01) {  // no length
        i += 2;
        continue;
      }
      const std::size_t len = (std::size_t{h[i + 2]} << 8) | h[i + 3];
      if (len < 2) return std::nullopt;
      if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
        if (i + 9 > n) return std::nullopt;
        return std::make_pair(static_cast<std::uint64_t>((h[i + 7] << 8) | h[i + 8]),
                              static_cast<std::uint64_t>((h[i + 5] << 8) | h[i + 6]));
      }
      i += 2 + len;
    }
  }
  return std::nullopt;
}

const char* image_format(const unsigned char* h, std::size_t n) {
  auto starts = [&](const char* sig, std::size_t len) { return n >= len && std::memcmp(h, sig, len) == 0; };
  if (starts("\x89PNG\r\n\x1a\n", 8)) return "PNG";
  if (starts("\xff\xd8\xff", 3)) return "JPEG";
  if (starts("BM", 2)) return "BMP";
  if (starts("II*\0", 4) || starts("MM\0*", 4)) return "TIFF";
  if (starts("RIFF", 4) && n >= 12 && std::memcmp(h + 8, "WEBP", 4) == 0) return "WebP";
  if (n >= 3 && h[0] == 'P' && h[1] >= '1' && h[1] <= '6' && std::isspace(h[2])) return "PNM";
  return nullptr;
}

namespace {
// The file's pixels into `out` (8-bit BGR, or grey): the PNG fast path, else OpenCV. The decoder's exception text
// when it threw (`out` then empty), "" otherwise.
std::string decode_checked(const std::vector<unsigned char>& bytes, bool grey, cv::Mat& out) {
  try {
    if (decode_png_fast(bytes.data(), bytes.size(), grey, out)) return {};
    out = media::decode(bytes, grey ? media::kReadGrayscale : media::kReadColor);
  } catch (const cv::Exception& e) {
    out.release();
    return e.what();
  } catch (const media::MediaUnavailable& e) {
    out.release();
    return e.what();
  }
  return {};
}
}  // namespace

DecodedImage decode_image(const std::vector<unsigned char>& bytes, double max_pixels) {
  DecodedImage r;
  if (bytes.empty()) return r;
  // Only the common formats reach a decoder: OpenCV picks one by content, and some it links (DICOM through
  // GDCM, JPEG 2000, GDAL's) abort the process on a hostile file (found by tools/fuzz.sh image_decode).
  if (!image_format(bytes.data(), bytes.size())) {
    r.error = "not a PNG, JPEG, BMP, TIFF, WebP or PNM image (other formats are not decoded)";
    return r;
  }
  if (const auto dims = declared_image_size(bytes.data(), bytes.size());
      dims && static_cast<double>(dims->first) * static_cast<double>(dims->second) > max_pixels) {
    r.over_cap = true;
    r.declared_w = dims->first;
    r.declared_h = dims->second;
    return r;
  }
  r.error = decode_checked(bytes, false, r.bgr);
  return r;
}

cv::Mat decode_mask(const std::vector<unsigned char>& bytes, cv::Size expect) {
  cv::Mat m;
  if (bytes.empty() || !image_format(bytes.data(), bytes.size())) return m;
  if (const auto dims = declared_image_size(bytes.data(), bytes.size());
      dims && (dims->first != static_cast<std::uint64_t>(expect.width) ||
               dims->second != static_cast<std::uint64_t>(expect.height)))
    return m;
  decode_checked(bytes, true, m);
  if (!m.empty() && m.size() != expect) m.release();
  return m;
}

}  // namespace gf
