#include "video_file_source_node.hpp"

#include <filesystem>

#include "gf/log.hpp"

namespace gf {

const ParamSchema<VideoFileSourceParams>& VideoFileSourceParams::schema() {
  static const auto s = ParamSchema<VideoFileSourceParams>::build([](auto& d) {
    using P = VideoFileSourceParams;
    d.field(&P::path, "path", "video file").require();
    d.field(&P::labels, "labels", "label track CSV; empty = <path>.labels.csv if it exists; 'none' = no labels");
    d.field(&P::limit, "limit", "read at most this many frames (0 = all)").range(0, 1e12);
  });
  return s;
}

NodeSpec VideoFileSourceNode::spec() {
  NodeSpec s;
  s.type = "VideoFileSource";
  s.summary = "Frames of a video file, lossless, with an optional per-frame label track";
  s.doc = "Any file OpenCV/FFmpeg decodes. Timestamps come from the file. Labels from a CSV 'frame,label' track "
          "(default: <video>.labels.csv if present). Undecodable frames are reported and skipped.";
  s.blocking_io = true;
  SourceUriSpec uri;
  uri.schemes = {"video"};
  uri.extensions = {".avi", ".mp4", ".mkv", ".mov", ".mjpg", ".webm"};
  s.opens(uri);
  s.output(kFrame).params_from(VideoFileSourceParams::schema());
  s.example = "- id: video\n  type: VideoFileSource\n  params: {path: recording.avi}\n  outputs: {FRAME: frames}";
  return s;
}

Status VideoFileSourceNode::open(const Params& p) {
  const VideoFileSourceParams cfg = VideoFileSourceParams::schema().read(p);
  path_ = cfg.path;
  limit_ = cfg.limit;
  if (!std::filesystem::exists(path_)) return Status::error(path_ + ": no such video file");
  if (!cap_.open(path_, cv::CAP_FFMPEG) && !cap_.open(path_, cv::CAP_ANY)) return Status::error(path_ + ": cannot open the video (not a video, or no decoder for it)");
  expected_ = static_cast<long long>(cap_.get(cv::CAP_PROP_FRAME_COUNT));
  fps_ = cap_.get(cv::CAP_PROP_FPS);
  if (!(fps_ > 0)) fps_ = 30;
  std::string lp = cfg.labels;
  if (lp.empty() && std::filesystem::exists(path_ + ".labels.csv")) lp = path_ + ".labels.csv";
  if (!lp.empty() && lp != "none") {
    try {
      labels_ = LabelTrack::load(lp);
    } catch (const std::exception& e) {
      return Status::error(e.what());
    }
  }
  log().info("video {}: {} frames at {:.1f} fps{}", path_, expected_, fps_, labels_.empty() ? "" : ", with labels");
  return Status::ok();
}

Status VideoFileSourceNode::process(ProcessContext& ctx) {
  id_ = ctx.node_id();
  if (limit_ > 0 && n_ >= limit_) return Status::end_of_stream();
  cv::Mat img;
  // Skip over frames that do not decode, as long as the file says more should come.
  while (!cap_.read(img) || img.empty()) {
    if (n_ + failures_ >= expected_ || failures_ > 25) {
      if (expected_ > 0 && n_ < expected_)
        log().warn("{}: {} ended after {} of {} frames ({} undecodable)", id_, path_, n_, expected_, failures_);
      return Status::end_of_stream();
    }
    ++failures_;
    log().warn("{}: {}: frame {} could not be decoded; skipped", id_, path_, n_ + failures_ - 1);
  }
  const long long index = n_ + failures_;
  double ts = cap_.get(cv::CAP_PROP_POS_MSEC) / 1000.0;
  if (!(ts >= 0)) ts = static_cast<double>(index) / fps_;
  Frame f;
  f.bgr = std::move(img);
  f.source = path_;
  f.label = labels_.at(index);
  ctx.set_clock(static_cast<std::uint64_t>(index), ts);
  ctx.emit(kFrame, std::move(f));
  ++n_;
  return Status::ok();
}

Status VideoFileSourceNode::close() {
  cap_.release();
  return Status::ok();
}

}  // namespace gf
