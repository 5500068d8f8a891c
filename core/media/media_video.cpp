// gf_media_video.so: the video-file half of gf/media.hpp (OpenCV's videoio, which brings FFmpeg and GStreamer).
#include <opencv2/videoio.hpp>

#include "media_api.hpp"

namespace {
using gf::media::detail::VideoApi;

class Writer final : public gf::media::VideoWriter {
 public:
  bool open(const std::string& path, int fourcc, double fps, cv::Size size) {
    return w_.open(path, fourcc, fps, size);
  }
  void write(const cv::Mat& frame) override { w_.write(frame); }
  void release() override { w_.release(); }

 private:
  cv::VideoWriter w_;
};

const VideoApi kApi{
    gf::media::detail::kApiVersion,
    [](const std::string& path, int fourcc, double fps, cv::Size size) -> std::unique_ptr<gf::media::VideoWriter> {
      auto w = std::make_unique<Writer>();
      if (!w->open(path, fourcc, fps, size)) return nullptr;
      return w;
    },
    [](const std::string& path) -> long long {
      cv::VideoCapture cap(path);
      return cap.isOpened() ? static_cast<long long>(cap.get(cv::CAP_PROP_FRAME_COUNT)) : 0;
    },
};
static_assert(gf::media::fourcc('M', 'J', 'P', 'G') == 0x47504A4D);
}  // namespace

// Returns a `const VideoApi*`; declared `const void*` so the loader calls it through the type it looks it up as.
GF_MEDIA_ENTRY const void* gf_media_video_api() { return &kApi; }
