#include "synthetic_source_node.hpp"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace gf {

const ParamSchema<SyntheticSourceParams>& SyntheticSourceParams::schema() {
  static const auto s = ParamSchema<SyntheticSourceParams>::build([](auto& d) {
    using P = SyntheticSourceParams;
    d.field(&P::count, "count", "frames to emit; 0 = endless").range(0, 1e9);
    d.field(&P::width, "width", "frame width in pixels").range(16, 8192);
    d.field(&P::height, "height", "frame height in pixels").range(16, 8192);
    d.field(&P::fps, "fps", "frame rate for timestamps (and pacing when live)").above(0).at_most(1000);
    d.choice(&P::pattern, "pattern", {"moving_disc", "noise", "blank"}, "what to draw");
    d.field(&P::seed, "seed", "random seed for the noise pattern").range(0, 2147483647);
    d.field(&P::live, "live", "pace frames to the wall clock at fps");
    d.field(&P::share, "share", "emit the same pixels every frame (no drawing cost; benchmarks)");
  });
  return s;
}

NodeSpec SyntheticSourceNode::spec() {
  NodeSpec s;
  s.type = "SyntheticSource";
  s.summary = "Generated frames (moving disc, noise or blank) for demos, tests and benchmarks";
  s.doc = "Frame n has sequence number n and timestamp n/fps. With live: true the source is paced to the wall "
          "clock, like a camera; pair it with a `latest` stream.";
  s.output(kFrame).params_from(SyntheticSourceParams::schema());
  s.example = "- id: src\n  type: SyntheticSource\n  params: {count: 300, width: 640, height: 480}\n  outputs: {FRAME: frames}";
  return s;
}

Status SyntheticSourceNode::open(const Params& p) {
  const SyntheticSourceParams cfg = SyntheticSourceParams::schema().read(p);
  count_ = cfg.count;
  w_ = cfg.width;
  h_ = cfg.height;
  fps_ = cfg.fps;
  pattern_ = cfg.pattern;
  live_ = cfg.live;
  share_ = cfg.share;
  rng_ = cv::RNG(static_cast<std::uint64_t>(cfg.seed));
  background_.create(h_, w_, CV_8UC3);
  for (int y = 0; y < h_; ++y) {
    auto* row = background_.ptr<cv::Vec3b>(y);
    for (int x = 0; x < w_; ++x)
      row[x] = cv::Vec3b(static_cast<uchar>(60 + 120 * x / w_), static_cast<uchar>(80 + 100 * y / h_), 90);
  }
  if (pattern_ == "blank") background_.setTo(cv::Scalar(128, 128, 128));
  shared_ = background_.clone();
  t0_ = steady_seconds();
  return Status::ok();
}

Status SyntheticSourceNode::process(ProcessContext& ctx) {
  if (count_ > 0 && n_ >= count_) return Status::end_of_stream();
  const double ts = static_cast<double>(n_) / fps_;
  if (live_) sleep_until_steady(t0_ + ts);
  Frame f;
  f.source = "synthetic";
  if (share_) {
    f.bgr = shared_;
  } else if (pattern_ == "noise") {
    f.bgr.create(h_, w_, CV_8UC3);
    rng_.fill(f.bgr, cv::RNG::UNIFORM, 0, 256);
  } else {
    f.bgr = background_.clone();
    if (pattern_ == "moving_disc") {
      double a = 2 * M_PI * static_cast<double>(n_) / 120.0;
      cv::Point c(static_cast<int>(w_ / 2 + w_ / 3 * std::cos(a)), static_cast<int>(h_ / 2 + h_ / 4 * std::sin(a)));
      cv::circle(f.bgr, c, std::max(4, std::min(w_, h_) / 8), cv::Scalar(40, 90, 220), cv::FILLED, cv::LINE_AA);
    }
  }
  ctx.set_clock(static_cast<std::uint64_t>(n_), ts);
  ctx.emit(kFrame, std::move(f));
  ++n_;
  return Status::ok();
}

}  // namespace gf
