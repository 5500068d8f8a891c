#pragma once
// What every simulated robot backend shares for being seen: the robot-video params (declared once here, so
// NaoBullet and TurtlebotBullet spell and document them alike) and the video itself, an MJPG AVI with a frame
// every 1/fps of simulated time, written through gf/media.hpp (OpenCV's videoio is loaded when a robot video is
// first opened, not when a robot plugin is).
#include <memory>
#include <string>
#include <type_traits>

#include <opencv2/core.hpp>

#include "gf/media.hpp"

namespace gf::robots {

/// Base of a backend's params struct: robot_video, video_fps, video_width, video_height, view.
struct RobotVideoParams {
  std::string robot_video;
  int video_fps = 25, video_width = 480, video_height = 360;
  bool view = false;
  cv::Size video_size() const { return {video_width, video_height}; }
};

/// Declares the RobotVideoParams fields in a backend's ParamSchema builder (`d`), for its params struct P.
template <class P, class D>
void declare_robot_video_params(D& d) {
  static_assert(std::is_base_of_v<RobotVideoParams, P>);
  d.field(static_cast<std::string P::*>(&P::robot_video), "robot_video",
          "video of the simulated robot (.avi, MJPG; empty = none); `run --robot-video` sets it").output();
  d.field(static_cast<int P::*>(&P::video_fps), "video_fps", "robot video frames per simulated second").range(1, 120);
  d.field(static_cast<int P::*>(&P::video_width), "video_width", "robot video width (px)").range(64, 3840);
  d.field(static_cast<int P::*>(&P::video_height), "video_height", "robot video height (px)").range(48, 2160);
  d.field(static_cast<bool P::*>(&P::view), "view",
          "render the robot on VIEW at every frame (for OverlayWriter's SIDE input; video_width x video_height)");
}

/// A video on the simulation's clock: frame k is due at k / fps simulated seconds.
class RobotVideo {
 public:
  /// Opens `path` (creating its folder); false when it cannot be written. Throws media::MediaUnavailable when
  /// the video module cannot be loaded.
  bool open(const std::string& path, int fps, cv::Size size);
  bool is_open() const { return writer_ != nullptr; }
  /// Simulated time of the next frame due.
  double next() const { return next_; }
  /// Writes the frame due at next() and moves next() on by 1/fps.
  void write(const cv::Mat& img);
  void close() {
    if (writer_) writer_->release();
    writer_.reset();
  }

 private:
  std::unique_ptr<media::VideoWriter> writer_;
  double fps_ = 25, next_ = 0;
};

}  // namespace gf::robots
