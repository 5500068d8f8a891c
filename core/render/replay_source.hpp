#pragma once
// A source node replaying frames rendered once before a run (`gestureflow bench` and the benchmark suites), so
// neither rendering nor decoding is timed. Header-only; a program that uses it links gestureflow_core and
// registers it itself (its type, BenchReplaySource, is no shipped plugin's).
#include <vector>

#include <opencv2/core.hpp>

#include "gf/node.hpp"

namespace gf::bench {

/// The frames ReplaySource cycles through.
inline std::vector<cv::Mat>& replay_frames() {
  static std::vector<cv::Mat> frames;
  return frames;
}

/// Emits `count` frames from replay_frames(), cycling.
class ReplaySource : public gf::Node {
 public:
  static gf::NodeSpec spec() {
    gf::NodeSpec s;
    s.type = "BenchReplaySource";
    s.summary = "replays pre-rendered frames";
    s.output("FRAME", gf::PortType::Frame);
    s.param(gf::param_int("count", 600).range(0, 1e9));
    return s;
  }
  gf::Status open(const gf::Params& p) override {
    count_ = p.get<long long>("count");
    return gf::Status::ok();
  }
  gf::Status process(gf::ProcessContext& ctx) override {
    if (n_ >= count_) return gf::Status::end_of_stream();
    gf::Frame f;
    f.bgr = replay_frames()[static_cast<std::size_t>(n_) % replay_frames().size()];
    ctx.set_clock(static_cast<std::uint64_t>(n_), static_cast<double>(n_) / 30);
    ctx.emit("FRAME", std::move(f));
    ++n_;
    return gf::Status::ok();
  }

 private:
  long long count_ = 0, n_ = 0;
};

}  // namespace gf::bench
