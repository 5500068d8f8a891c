#pragma once
// The tables the media modules (gf_media_image.so, gf_media_video.so, gf_media_window.so) hand the core: plain
// function pointers over OpenCV's types, looked up by one extern "C" entry point each (gf/media.hpp loads them).
// A module and the core are built together, so the layout is checked by the version number only.
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "gf/media.hpp"

namespace gf::media::detail {

inline constexpr int kApiVersion = 1;

struct ImageApi {
  int version;
  cv::Mat (*decode)(const std::vector<unsigned char>& bytes, int flags);
  bool (*encode)(const std::string& ext, const cv::Mat& img, std::vector<unsigned char>& out,
                 const std::vector<int>& params);
  bool (*write)(const std::string& path, const cv::Mat& img, const std::vector<int>& params);
  cv::Mat (*read)(const std::string& path, int flags);
};

struct VideoApi {
  int version;
  std::unique_ptr<VideoWriter> (*open_writer)(const std::string& path, int fourcc, double fps, cv::Size size);
  long long (*frame_count)(const std::string& path);
};

struct WindowApi {
  int version;
  int (*show)(const std::string& title, const cv::Mat& img, int wait_ms);
};

}  // namespace gf::media::detail

#define GF_MEDIA_ENTRY extern "C" __attribute__((visibility("default")))
