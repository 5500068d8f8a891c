#pragma once
// CameraSource — a live camera through OpenCV VideoCapture (a V4L2 device index such as "0", a device path such as
// /dev/video2, or any URL/file VideoCapture opens). Its output defaults to the `latest` policy: the newest frame
// wins and at most one frame is in flight downstream. A camera that stops delivering frames is released and
// reopened with back-off (0.1 s doubling to 2 s), each attempt reported, without blocking the rest of the graph;
// after `reconnect_timeout` seconds without a frame the node fails with that reason. A URL (http://, rtsp://, ...)
// opens through FFmpeg with `open_timeout` and `read_timeout`: a server that accepts and never answers fails open()
// after open_timeout, a stream that goes silent is lost after read_timeout (then reconnected as above).
//
// Outputs: FRAME (Frame, default policy latest)
// Params:  device string = "0", width int = 0, height int = 0, fps double = 0 (0 = the device's default),
//          reconnect_timeout double (0, 3600] = 10, open_timeout double (0, 60] = 5, read_timeout double (0, 60] = 5
//
//   - id: camera
//     type: CameraSource
//     params: {device: "0", width: 640, height: 480}
//     outputs: {FRAME: frames}
#include <chrono>

#include <opencv2/videoio.hpp>

#include "gf/param_schema.hpp"

namespace gf {

struct CameraSourceParams {
  std::string device = "0";
  int width = 0, height = 0;
  double fps = 0, reconnect_timeout = 10;
  double open_timeout = 5, read_timeout = 5;  // URLs and files (FFmpeg); below the graph's stall_timeout
  static const ParamSchema<CameraSourceParams>& schema();
};

class CameraSourceNode : public Node {
 public:
  static constexpr Out<Frame> kFrame{"FRAME", "camera frame"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;
  Status close() override;

 private:
  bool connect();
  cv::VideoCapture cap_;
  std::string device_;
  bool is_index_ = false;  // device is a V4L2 index ("0"), not a path or URL
  bool is_url_ = false;    // device is a URL (scheme://...)
  int width_ = 0, height_ = 0;
  double fps_ = 0, reconnect_timeout_ = 10, backoff_ = 0.1, open_timeout_ = 5, read_timeout_ = 5;
  std::uint64_t n_ = 0;
  bool lost_ = false;
  std::chrono::steady_clock::time_point t0_, lost_since_, next_try_;
  int attempts_ = 0;
  std::string id_;
};

}  // namespace gf
