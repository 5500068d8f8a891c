#include "overlay_writer_node.hpp"

#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "gf/log.hpp"

namespace fs = std::filesystem;

namespace gf {

const ParamSchema<OverlayWriterParams>& OverlayWriterParams::schema() {
  static const auto s = ParamSchema<OverlayWriterParams>::build([](auto& d) {
    d.field(&OverlayWriterParams::path, "path", "video file or image folder").require().output();
    d.field(&OverlayWriterParams::fps, "fps", "video frame rate (0 = from the frame timestamps)").range(0, 1000);
    d.field(&OverlayWriterParams::show_truth, "show_truth", "draw the ground-truth mask outline and label");
    d.field(&OverlayWriterParams::annotate, "annotate",
            "draw the overlay (false: write FRAME as it comes, e.g. a Mosaic of OverlayImage outputs)");
    d.field(&OverlayWriterParams::show, "show",
            "also show the frames live in a window (q or Esc stops the run); `gestureflow run --show` sets it");
  });
  return s;
}

NodeSpec OverlayWriterNode::spec() {
  NodeSpec s;
  s.type = "OverlayWriter";
  s.summary = "Annotated video (or PNG sequence): mask, contour, hull, fingertips, box, gesture, command, fps";
  s.doc = "A path ending in .avi (MJPG), .mp4 or .mkv writes a video; any other path is a folder of "
          "frame_<seq>.png. The truth mask (thin magenta) and label are drawn when the frame has them.";
  s.blocking_io = true;  // file and (with show) GUI calls stay on one thread
  add_overlay_ports(s);
  s.params_from(OverlayWriterParams::schema());
  s.example = "- id: overlay\n  type: OverlayWriter\n  params: {path: out/overlay.avi}\n  inputs: {FRAME: frames, MASK: mask, GESTURE: gesture}";
  return s;
}

Status OverlayWriterNode::open(const Params& p) {
  const OverlayWriterParams cfg = OverlayWriterParams::schema().read(p);
  path_ = cfg.path;
  fps_ = cfg.fps;
  show_truth_ = cfg.show_truth;
  annotate_ = cfg.annotate;
  show_ = cfg.show;
  title_ = "gestureflow: " + path_;
  if (show_) {
    if (!display_available()) {
      log().warn("--show: no display (DISPLAY and WAYLAND_DISPLAY are unset), so no window; {} is still written", path_);
      show_ = false;
    }
  }
  const std::string ext = fs::path(path_).extension().string();
  video_ = ext == ".avi" || ext == ".mp4" || ext == ".mkv";
  std::error_code ec;
  const fs::path dir = video_ ? fs::path(path_).parent_path() : fs::path(path_);
  if (!dir.empty()) fs::create_directories(dir, ec);
  if (ec) return Status::error("cannot create " + dir.string() + ": " + ec.message());
  return Status::ok();
}

Status OverlayWriterNode::process(ProcessContext& ctx) {
  OverlayInputs in = overlay_inputs(ctx);
  in.fps = meter_.tick(ctx.timestamp());
  in.show_truth = show_truth_;
  cv::Mat img = annotate_ ? draw_overlay(in) : in.frame->bgr;
  if (show_) {
    try {
      if (show_in_window(title_, img)) ctx.request_stop();
    } catch (const std::exception& e) {  // cv::Exception, or media::MediaUnavailable
      log().warn("--show: cannot open a window ({}); {} is still written", e.what(), path_);
      show_ = false;
    }
  }
  if (!video_) {
    char name[64];
    std::snprintf(name, sizeof name, "frame_%06llu.png", static_cast<unsigned long long>(ctx.seq()));
    const std::string file = (fs::path(path_) / name).string();
    if (!media::write(file, img)) return Status::error("cannot write " + file);
    ++written_;
    return Status::ok();
  }
  if (!writer_) {
    double fps = fps_ > 0 ? fps_ : (in.fps > 0 ? in.fps : 30.0);
    const std::string ext = fs::path(path_).extension().string();
    const int fourcc = ext == ".avi" ? media::fourcc('M', 'J', 'P', 'G')
                       : ext == ".mp4" ? media::fourcc('m', 'p', '4', 'v')
                                       : media::fourcc('X', 'V', 'I', 'D');
    writer_ = media::open_video_writer(path_, fourcc, fps, img.size());
    if (!writer_)
      return Status::error("cannot write video " + path_ + " (no encoder for it? .avi always works)");
    frame_size_ = img.size();
  }
  if (img.size() != frame_size_) {
    cv::Mat scaled;
    cv::resize(img, scaled, frame_size_);
    img = scaled;
  }
  writer_->write(img);
  ++written_;
  return Status::ok();
}

Status OverlayWriterNode::close() {
  if (writer_) writer_->release();
  writer_.reset();
  if (written_) log().info("overlay: {} frames in {}", written_, path_);
  return Status::ok();
}

}  // namespace gf
