// Fuzzes the sources' image-decoding path (gf/image_decode.hpp, what ImageFolderSource runs on every file): the
// header's declared size is read without decoding and checked against the pixel cap, then OpenCV decodes. Any
// bytes must give an image or an empty one, never a crash or an allocation past the cap.
#include <cstdint>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fuzz_util.hpp"
#include "gf/image_decode.hpp"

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

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<unsigned char> bytes(data, data + size);
  (void)gf::declared_image_size(data, size);
  // A 2-megapixel cap keeps one decode within the fuzzer's memory limit.
  const gf::DecodedImage img = gf::decode_image(bytes, 2e6);
  if (!img.bgr.empty() && (img.bgr.type() != CV_8UC3 || static_cast<double>(img.bgr.total()) > 2e6)) __builtin_trap();
  return 0;
}
