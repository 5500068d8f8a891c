// Fuzzes the sources' image-decoding path (gf/image_decode.hpp, what ImageFolderSource runs on every file): the
// header's declared size is read without decoding and checked against the pixel cap, then the PNG fast path or
// OpenCV decodes. Any bytes must give an image or an empty one, never a crash or an allocation past the cap.
// The PNG fast path (gf/png_decode.hpp) is also fuzzed differentially: whatever it takes must decode to
// cv::imdecode's pixels, checked on the input with its chunks' CRCs made right (so that mutations reach past the
// CRC check) and on a PNG built from the input as filtered rows (so that any filter byte and row reaches it).
#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fuzz_util.hpp"
#include "gf/image_decode.hpp"
#include "gf/png_decode.hpp"
#include "../io/png_writer.hpp"

namespace {
void write_seeds(const std::string& dir) {
  cv::Mat img(24, 32, CV_8UC3);
  cv::randu(img, 0, 255);
  cv::circle(img, {16, 12}, 8, cv::Scalar(40, 120, 200), -1);
  for (const char* ext : {".png", ".jpg", ".bmp"}) {
    std::vector<uchar> buf;
    cv::imencode(ext, img, buf);
    gf::fuzz::write_seed(dir, std::string("seed") + ext, std::string(buf.begin(), buf.end()));
  }
  cv::Mat grey, deep;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  img.convertTo(deep, CV_16UC3, 256);
  std::vector<uchar> buf;
  cv::imencode(".png", grey, buf);
  gf::fuzz::write_seed(dir, "grey.png", std::string(buf.begin(), buf.end()));
  cv::imencode(".png", deep, buf);
  gf::fuzz::write_seed(dir, "deep.png", std::string(buf.begin(), buf.end()));
  // Hand-made PNGs the fast path takes: grey + alpha, every row filter, several IDAT chunks, ancillary chunks.
  namespace png = gf::testing_png;
  png::Spec s;
  s.w = 12;
  s.h = 9;
  s.color_type = 4;
  s.idat_split = 40;
  s.before = {{"gAMA", {0, 0, 0xb1, 0x8f}}};
  s.after = {{"tEXt", {'k', 0, 'v'}}};
  png::Bytes px(12 * 9 * 2);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<unsigned char>(i * 37);
  const png::Bytes ga = png::make_png(s, px);
  gf::fuzz::write_seed(dir, "filters_ga.png", std::string(ga.begin(), ga.end()));
  // A tiny GIF header (a 2 x 2 image's logical screen), for the header sniff.
  gf::fuzz::write_seed(dir, "seed.gif", std::string("GIF89a\x02\x00\x02\x00\x80\x00\x00", 13) + std::string(40, '\0'));
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const std::string d = gf::fuzz::seed_dir(); !d.empty()) {
    write_seeds(d);
    std::exit(0);
  }
  cv::setNumThreads(0);
  return 0;
}

namespace {
// The fast path, where it takes the file, gives cv::imdecode's image exactly; where it does not, `out` is untouched.
void check_against_opencv(const std::vector<unsigned char>& file) {
  if (const auto dims = gf::declared_image_size(file.data(), file.size());
      !dims || static_cast<double>(dims->first) * static_cast<double>(dims->second) > 2e6)
    return;
  for (const bool grey : {false, true}) {
    cv::Mat fast;
    if (!gf::decode_png_fast(file.data(), file.size(), grey, fast)) {
      if (!fast.empty()) __builtin_trap();
      continue;
    }
    const cv::Mat ref = cv::imdecode(file, grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    if (ref.size() != fast.size() || ref.type() != fast.type() || cv::norm(ref, fast, cv::NORM_INF) != 0) __builtin_trap();
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<unsigned char> bytes(data, data + size);
  (void)gf::declared_image_size(data, size);
  // A 2-megapixel cap keeps one decode within the fuzzer's memory limit.
  const gf::DecodedImage img = gf::decode_image(bytes, 2e6);
  if (!img.bgr.empty() && (img.bgr.type() != CV_8UC3 || static_cast<double>(img.bgr.total()) > 2e6)) __builtin_trap();
  std::vector<unsigned char> fixed = bytes;
  gf::testing_png::fix_crcs(fixed);
  check_against_opencv(fixed);
  if (size >= 4) {  // the input as a small image's filtered rows: w, h, colour type and level from the first bytes
    namespace png = gf::testing_png;
    png::Spec s;
    s.w = 1 + data[0] % 40u;
    s.h = 1 + data[1] % 40u;
    s.color_type = std::array<int, 4>{0, 2, 4, 6}[data[2] % 4u];
    s.level = data[3] % 10;
    png::Bytes raw(data + 4, data + size);
    const std::size_t row = s.w * static_cast<std::size_t>(png::channels_of(s.color_type)) + 1;
    raw.resize(row * s.h, 0);
    // Filter bytes 0-4 mostly (one over 4 anywhere and the fast path refuses the whole image); 255 stays invalid.
    for (std::size_t y = 0; y < s.h; ++y)
      if (raw[y * row] != 255) raw[y * row] = static_cast<unsigned char>(raw[y * row] % 5);
    check_against_opencv(png::png_from_rows(s, raw));
  }
  return 0;
}
