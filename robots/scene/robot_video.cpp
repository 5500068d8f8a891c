#include "robot_video.hpp"

#include <filesystem>

namespace gf::robots {

bool RobotVideo::open(const std::string& path, int fps, cv::Size size) {
  std::error_code ec;
  const auto dir = std::filesystem::path(path).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir, ec);
  fps_ = fps;
  next_ = 0;
  writer_ = media::open_video_writer(path, media::fourcc('M', 'J', 'P', 'G'), fps, size);
  return writer_ != nullptr;
}

void RobotVideo::write(const cv::Mat& img) {
  if (writer_) writer_->write(img);
  next_ += 1.0 / fps_;
}

}  // namespace gf::robots
