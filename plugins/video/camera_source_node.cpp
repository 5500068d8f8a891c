#include "camera_source_node.hpp"

#include <algorithm>
#include <filesystem>
#include <thread>
#include <vector>

#include "gf/log.hpp"

namespace gf {

using Clock = std::chrono::steady_clock;

const ParamSchema<CameraSourceParams>& CameraSourceParams::schema() {
  static const auto s = ParamSchema<CameraSourceParams>::build([](auto& d) {
    using P = CameraSourceParams;
    d.field(&P::device, "device", "V4L2 index, device path or URL");
    d.field(&P::width, "width", "requested width (0 = device default)").range(0, 16384);
    d.field(&P::height, "height", "requested height (0 = device default)").range(0, 16384);
    d.field(&P::fps, "fps", "requested frame rate (0 = device default)").range(0, 1000);
    d.field(&P::reconnect_timeout, "reconnect_timeout", "seconds without a frame before the node fails").above(0).at_most(3600);
    d.field(&P::open_timeout, "open_timeout", "seconds a URL or file may take to open (FFmpeg)").above(0).at_most(60);
    d.field(&P::read_timeout, "read_timeout", "seconds a URL or file may take to give the next frame (FFmpeg); then it is reconnected").above(0).at_most(60);
  });
  return s;
}

NodeSpec CameraSourceNode::spec() {
  NodeSpec s;
  s.type = "CameraSource";
  s.summary = "Live camera (OpenCV VideoCapture), reconnects with back-off";
  s.doc = "device: a V4L2 index (\"0\"), a device path, or anything VideoCapture opens (a URL such as "
          "http://HOST/video.mjpg or rtsp://..., through FFmpeg). Frames are timestamped with the time since open. "
          "A URL that gives no stream within open_timeout fails open(); one that goes silent for read_timeout is "
          "treated as lost. A camera that stops delivering is reopened with back-off; after reconnect_timeout "
          "seconds without a frame the node fails.";
  s.blocking_io = true;
  SourceUriSpec uri;
  uri.schemes = {"camera"};
  uri.arg_param = "device";
  s.opens(uri);
  s.output(kFrame, QueuePolicy::Latest).params_from(CameraSourceParams::schema());
  s.example = "- id: camera\n  type: CameraSource\n  params: {device: \"0\", width: 640, height: 480}\n  outputs: {FRAME: frames}";
  return s;
}

bool CameraSourceNode::connect() {
  cap_.release();
  bool ok = false;
  // FFmpeg gives up on an open or a read that takes longer than these (a server that accepts and never answers).
  const std::vector<int> timeouts{cv::CAP_PROP_OPEN_TIMEOUT_MSEC, static_cast<int>(open_timeout_ * 1000),
                                  cv::CAP_PROP_READ_TIMEOUT_MSEC, static_cast<int>(read_timeout_ * 1000)};
  try {
    // A path: FFmpeg first (CAP_ANY would also try the image-sequence reader, which complains on stderr). A URL:
    // FFmpeg only (the other backends have no timeouts).
    if (is_index_)
      ok = cap_.open(std::stoi(device_), cv::CAP_ANY);
    else
      ok = cap_.open(device_, cv::CAP_FFMPEG, timeouts) || (!is_url_ && cap_.open(device_, cv::CAP_ANY));
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) return false;
  if (width_ > 0) cap_.set(cv::CAP_PROP_FRAME_WIDTH, width_);
  if (height_ > 0) cap_.set(cv::CAP_PROP_FRAME_HEIGHT, height_);
  if (fps_ > 0) cap_.set(cv::CAP_PROP_FPS, fps_);
  return true;
}

// The V4L2 devices present (/dev/video*), for the error when a camera does not open.
static std::string video_devices() {
  std::vector<std::string> found;
  std::error_code ec;
  for (auto it = std::filesystem::directory_iterator("/dev", ec); !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.rfind("video", 0) == 0 && n.size() > 5 && n.find_first_not_of("0123456789", 5) == std::string::npos)
      found.push_back(it->path().string());
  }
  std::sort(found.begin(), found.end());
  if (found.empty()) return "no camera devices present (/dev/video* is empty)";
  std::string list = "devices present:";
  for (auto& f : found) list += " " + f;
  return list;
}

Status CameraSourceNode::open(const Params& p) {
  const CameraSourceParams cfg = CameraSourceParams::schema().read(p);
  device_ = cfg.device;
  width_ = cfg.width;
  height_ = cfg.height;
  fps_ = cfg.fps;
  reconnect_timeout_ = cfg.reconnect_timeout;
  open_timeout_ = cfg.open_timeout;
  read_timeout_ = cfg.read_timeout;
  // An index or /dev path that names no device fails at once (OpenCV would try every backend for seconds).
  is_index_ = !device_.empty() && device_.find_first_not_of("0123456789") == std::string::npos;
  const std::string dev_path = is_index_ ? "/dev/video" + device_ : device_;
  std::error_code ec;
  if ((is_index_ || device_.rfind("/dev/", 0) == 0) && !std::filesystem::exists(dev_path, ec))
    return Status::error("cannot open camera '" + device_ + "': " + dev_path + " does not exist; " + video_devices());
  is_url_ = device_.find("://") != std::string::npos;
  const auto t_open = Clock::now();
  if (!connect()) {
    if (!is_url_)
      return Status::error("cannot open camera '" + device_ + "' (no such device, busy, or no permission); " + video_devices());
    const double took = std::chrono::duration<double>(Clock::now() - t_open).count();
    if (took >= 0.9 * open_timeout_)
      return Status::error(fmt::format("cannot open camera '{}': no stream within {:.1f} s (open_timeout)", device_, open_timeout_));
    return Status::error("cannot open camera '" + device_ + "': refused, not found, or not a video stream");
  }
  t0_ = Clock::now();
  return Status::ok();
}

Status CameraSourceNode::process(ProcessContext& ctx) {
  id_ = ctx.node_id();
  const auto now = Clock::now();
  if (lost_) {
    const double gone = std::chrono::duration<double>(now - lost_since_).count();
    if (gone > reconnect_timeout_)
      return Status::error(fmt::format("camera '{}' lost: no frame for {:.1f} s after {} reconnect attempts", device_,
                                       gone, attempts_));
    if (now < next_try_) {
      // Wait a little and yield: the runtime keeps the rest of the graph going meanwhile.
      std::this_thread::sleep_for(std::min(std::chrono::duration<double>(next_try_ - now), std::chrono::duration<double>(0.05)));
      return Status::ok();
    }
    ++attempts_;
    if (!connect()) {
      log().warn("{}: camera '{}' reconnect attempt {} failed; next in {:.1f} s", id_, device_, attempts_, backoff_);
      next_try_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(backoff_));
      backoff_ = std::min(2.0, backoff_ * 2);
      return Status::ok();
    }
    log().info("{}: camera '{}' reconnected after {} attempt(s)", id_, device_, attempts_);
    lost_ = false;
  }
  cv::Mat img;
  if (!cap_.read(img) || img.empty()) {
    lost_ = true;
    lost_since_ = Clock::now();
    next_try_ = lost_since_;
    backoff_ = 0.1;
    attempts_ = 0;
    log().warn("{}: camera '{}' delivered no frame (disconnected?); reconnecting", id_, device_);
    return Status::ok();
  }
  Frame f;
  f.bgr = std::move(img);
  f.source = device_;
  ctx.set_clock(n_++, std::chrono::duration<double>(Clock::now() - t0_).count());
  ctx.emit(kFrame, std::move(f));
  return Status::ok();
}

Status CameraSourceNode::close() {
  cap_.release();
  return Status::ok();
}

}  // namespace gf
