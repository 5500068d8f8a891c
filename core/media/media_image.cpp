// gf_media_image.so: the image half of gf/media.hpp, the only code that links OpenCV's imgcodecs for the core and
// the command.
#include <opencv2/imgcodecs.hpp>

#include "media_api.hpp"

namespace {
using gf::media::detail::ImageApi;

const ImageApi kApi{
    gf::media::detail::kApiVersion,
    [](const std::vector<unsigned char>& bytes, int flags) { return cv::imdecode(bytes, flags); },
    [](const std::string& ext, const cv::Mat& img, std::vector<unsigned char>& out, const std::vector<int>& params) {
      return cv::imencode(ext, img, out, params);
    },
    [](const std::string& path, const cv::Mat& img, const std::vector<int>& params) {
      return cv::imwrite(path, img, params);
    },
    [](const std::string& path, int flags) { return cv::imread(path, flags); },
};
static_assert(gf::media::kJpegQuality == cv::IMWRITE_JPEG_QUALITY);
static_assert(gf::media::kReadColor == cv::IMREAD_COLOR && gf::media::kReadGrayscale == cv::IMREAD_GRAYSCALE);
}  // namespace

// Returns a `const ImageApi*`; declared `const void*` so the loader calls it through the type it looks it up as.
GF_MEDIA_ENTRY const void* gf_media_image_api() { return &kApi; }
