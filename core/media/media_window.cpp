// gf_media_window.so: the window half of gf/media.hpp (OpenCV's highgui and the GUI toolkit under it).
#include <opencv2/highgui.hpp>

#include "media_api.hpp"

namespace {
using gf::media::detail::WindowApi;

const WindowApi kApi{
    gf::media::detail::kApiVersion,
    [](const std::string& title, const cv::Mat& img, int wait_ms) {
      cv::imshow(title, img);
      return cv::waitKey(wait_ms);
    },
};
}  // namespace

// Returns a `const WindowApi*`; declared `const void*` so the loader calls it through the type it looks it up as.
GF_MEDIA_ENTRY const void* gf_media_window_api() { return &kApi; }
