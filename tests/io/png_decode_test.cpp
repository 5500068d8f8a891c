// The PNG fast path (gf/png_decode.hpp) against cv::imdecode: the same pixels for every file it takes, and every
// file it does not take left to OpenCV untouched. decode_image and decode_mask (gf/image_decode.hpp) use it.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gf/image_decode.hpp"
#include "gf/png_decode.hpp"
#include "png_writer.hpp"

namespace png = gf::testing_png;

namespace {
cv::Mat noise(int w, int h, int type, int seed) {
  cv::Mat img(h, w, type);
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  if (w > 8 && h > 8) cv::circle(img, {w / 2, h / 2}, std::min(w, h) / 3, cv::Scalar(30, 140, 220, 90), -1);
  return img;
}
bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && (a.empty() || cv::norm(a, b, cv::NORM_INF) == 0);
}
png::Bytes pixels_of(std::uint32_t w, std::uint32_t h, int channels, int seed) {
  png::Bytes p(std::size_t{w} * h * static_cast<std::size_t>(channels));
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = static_cast<unsigned char>(i % 7 == 0 ? 200 : rng.uniform(0, 256));
  return p;
}
// The fast path's answer must be OpenCV's, for the colour and the grey read.
void expect_like_opencv(const png::Bytes& file, bool taken_colour, bool taken_grey, const std::string& what) {
  for (const bool grey : {false, true}) {
    cv::Mat fast;
    const bool taken = gf::decode_png_fast(file.data(), file.size(), grey, fast);
    EXPECT_EQ(taken, grey ? taken_grey : taken_colour) << what << (grey ? " (grey)" : " (colour)");
    const cv::Mat cv_img = cv::imdecode(file, grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    if (taken) {
      EXPECT_TRUE(same(fast, cv_img)) << what << (grey ? " (grey)" : " (colour)");
    } else {
      EXPECT_TRUE(fast.empty()) << what << ": out is left untouched";
    }
  }
}
}  // namespace

TEST(PngDecode, OpenCvsOwnPngsDecodeToOpenCvsPixelsAtEveryLevelAndStrategy) {
  int checked = 0;
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {7, 5}, {33, 17}, {640, 480}}) {
    for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4}) {
      const cv::Mat img = noise(w, h, type, w * 31 + type);
      for (const int level : {0, 1, 6, 9}) {
        for (const int strategy : {cv::IMWRITE_PNG_STRATEGY_DEFAULT, cv::IMWRITE_PNG_STRATEGY_FILTERED,
                                   cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY, cv::IMWRITE_PNG_STRATEGY_RLE,
                                   cv::IMWRITE_PNG_STRATEGY_FIXED}) {
          if (w == 640 && level != 1 && level != 9) continue;  // the large ones: two levels are enough
          std::vector<uchar> file;
          ASSERT_TRUE(cv::imencode(".png", img, file, {cv::IMWRITE_PNG_COMPRESSION, level, cv::IMWRITE_PNG_STRATEGY, strategy}));
          const std::string what = std::to_string(w) + "x" + std::to_string(h) + " type " + std::to_string(type) +
                                   " level " + std::to_string(level) + " strategy " + std::to_string(strategy);
          // A colour file read as grey is OpenCV's (libpng's weighting).
          expect_like_opencv(file, true, type == CV_8UC1, what);
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 210);
}

TEST(PngDecode, EveryRowFilterAndColourTypeDecodesAsOpenCvDoes) {
  for (const int ct : {0, 2, 4, 6}) {
    for (const std::vector<int>& filters : std::vector<std::vector<int>>{{0}, {1}, {2}, {3}, {4}, {4, 3, 2, 1, 0, 2}}) {
      for (const auto& [w, h] : std::vector<std::pair<std::uint32_t, std::uint32_t>>{{1, 1}, {1, 9}, {13, 7}, {300, 40}}) {
        png::Spec s;
        s.w = w;
        s.h = h;
        s.color_type = ct;
        s.filters = filters;
        s.idat_split = w == 300 ? 1000 : 0;
        const png::Bytes file = png::make_png(s, pixels_of(w, h, png::channels_of(ct), ct * 100 + static_cast<int>(w)));
        expect_like_opencv(file, true, ct == 0 || ct == 4,
                           "colour type " + std::to_string(ct) + " filter " + std::to_string(filters[0]) + " " +
                               std::to_string(w) + "x" + std::to_string(h));
      }
    }
  }
}

TEST(PngDecode, ChunksOpenCvIgnoresAreReadPastAndStoredZlibBlocksWork) {
  png::Spec s;
  s.w = 40;
  s.h = 30;
  s.level = 0;  // stored blocks
  s.idat_split = 7;
  s.before = {{"gAMA", {0, 0, 0xb1, 0x8f}}, {"pHYs", {0, 0, 0x0b, 0x13, 0, 0, 0x0b, 0x13, 1}}, {"tEXt", {'a', 0, 'b'}}};
  s.after = {{"tIME", {0x07, 0xea, 12, 24, 10, 0, 0}}, {"tEXt", {'k', 0, 'v'}}};
  expect_like_opencv(png::make_png(s, pixels_of(40, 30, 3, 5)), true, false, "ancillary chunks, stored");
}

TEST(PngDecode, FilesItDoesNotTakeAreLeftToOpenCv) {
  const png::Bytes px = pixels_of(16, 12, 3, 9);
  auto check = [&](const png::Bytes& file, const std::string& what) {
    expect_like_opencv(file, false, false, what);
    // decode_image falls back to OpenCV: its answer is cv::imdecode's, whatever that is.
    const gf::DecodedImage d = gf::decode_image(file, 1e8);
    EXPECT_TRUE(same(d.bgr, cv::imdecode(file, cv::IMREAD_COLOR))) << what;
  };
  png::Spec s;
  s.w = 16;
  s.h = 12;
  {
    cv::Mat deep;
    noise(16, 12, CV_8UC3, 1).convertTo(deep, CV_16UC3, 257);
    std::vector<uchar> file;
    ASSERT_TRUE(cv::imencode(".png", deep, file));
    check(file, "16-bit");
  }
  {
    png::Spec p = s;
    p.color_type = 3;
    p.before = {{"PLTE", png::Bytes(3 * 256, 77)}};
    check(png::make_png(p, pixels_of(16, 12, 1, 2)), "palette");
  }
  {
    png::Spec t = s;
    t.before = {{"tRNS", {0, 1, 0, 2, 0, 3}}};
    check(png::make_png(t, px), "tRNS");
  }
  {
    png::Spec i = s;
    i.interlace = 1;
    check(png::make_png(i, px), "interlaced");
  }
  {
    png::Spec g = s;
    g.after = {{"gAMA", {0, 0, 0xb1, 0x8f}}};
    check(png::make_png(g, px), "gAMA after the image data");
  }
  {
    png::Spec e = s;
    e.before = {{"eXIf", {'M', 'M', 0, 42, 0, 0, 0, 8, 0, 0}}};
    check(png::make_png(e, px), "eXIf (orientation)");
  }
  png::Bytes good = png::make_png(s, px);
  {
    png::Bytes bad = good;
    bad[33 + 8] ^= 1;  // the first IDAT's first byte, CRC left as it was
    check(bad, "a bad CRC");
  }
  {
    png::Bytes cut(good.begin(), good.end() - 12);  // no IEND
    check(cut, "no IEND");
    cut.resize(good.size() / 2);
    check(cut, "truncated");
  }
  {
    png::Spec f = s;
    png::Bytes file = png::make_png(f, px);
    // Filter byte 5 in row 0, made by hand: decompress, change, recompress.
    png::Bytes raw;
    for (std::uint32_t y = 0; y < 12; ++y) {
      const png::Bytes r = png::filter_row(px.data() + y * 48, px.data(), 48, 3, 0);
      raw.insert(raw.end(), r.begin(), r.end());
    }
    raw[0] = 5;
    png::Bytes bad = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    bad.insert(bad.end(), file.begin() + 8, file.begin() + 33);  // IHDR
    png::chunk(bad, "IDAT", png::zlib(raw, 6));
    png::chunk(bad, "IEND", {});
    check(bad, "filter byte 5");
    // Bytes after the zlib stream inside the image data.
    raw[0] = 0;
    png::Bytes z = png::zlib(raw, 6);
    z.push_back(0);
    png::Bytes extra(bad.begin(), bad.begin() + 33);
    png::chunk(extra, "IDAT", z);
    png::chunk(extra, "IEND", {});
    check(extra, "bytes after the zlib stream");
    // Too little image data.
    raw.resize(raw.size() - 49);
    png::Bytes shortf(bad.begin(), bad.begin() + 33);
    png::chunk(shortf, "IDAT", png::zlib(raw, 6));
    png::chunk(shortf, "IEND", {});
    check(shortf, "a row short");
  }
  {
    png::Bytes tiny = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    check(tiny, "a signature alone");
  }
}

TEST(PngDecode, DecodeImageGivesOpenCvsPixelsForPngAndJpeg) {
  const cv::Mat img = noise(64, 48, CV_8UC3, 4);
  for (const char* ext : {".png", ".jpg"}) {
    std::vector<uchar> file;
    ASSERT_TRUE(cv::imencode(ext, img, file));
    const gf::DecodedImage d = gf::decode_image(file, 1e8);
    EXPECT_TRUE(d.error.empty()) << ext;
    EXPECT_TRUE(same(d.bgr, cv::imdecode(file, cv::IMREAD_COLOR))) << ext;
  }
}

TEST(PngDecode, AMaskIsOpenCvsGreyReadOfAFileOfItsImagesSize) {
  const cv::Mat grey = noise(40, 30, CV_8UC1, 6), colour = noise(40, 30, CV_8UC3, 7);
  for (const cv::Mat& m : {grey, colour}) {
    for (const char* ext : {".png", ".bmp"}) {
      std::vector<uchar> file;
      ASSERT_TRUE(cv::imencode(ext, m, file));
      EXPECT_TRUE(same(gf::decode_mask(file, {40, 30}), cv::imdecode(file, cv::IMREAD_GRAYSCALE))) << ext;
      // Another size, declared in the header: refused before decoding.
      EXPECT_TRUE(gf::decode_mask(file, {41, 30}).empty()) << ext;
      EXPECT_TRUE(gf::decode_mask(file, {40, 29}).empty()) << ext;
    }
  }
  EXPECT_TRUE(gf::decode_mask({}, {40, 30}).empty());
  const std::vector<uchar> not_an_image = {'h', 'e', 'l', 'l', 'o'};
  EXPECT_TRUE(gf::decode_mask(not_an_image, {40, 30}).empty());
}
