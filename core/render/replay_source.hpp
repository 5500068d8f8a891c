#pragma once
// A source node replaying frames rendered once before a run (`gestureflow bench` and the benchmark suites), so
// neither rendering nor decoding is timed, optionally paced like a camera; and the sink of bench's live runs. Header-only; a program that uses it links gestureflow_core and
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
    s.param(gf::param_double("fps", 0).range(0, 10000).describe("0: as fast as the graph takes them; above 0 paced to the wall clock, like a camera"));
    return s;
  }
  /// The same source as a camera: on the graph's I/O thread (like CameraSource), so its waits hold no worker.
  static gf::NodeSpec camera_spec() {
    gf::NodeSpec s = spec();
    s.type = "BenchCameraSource";
    s.summary = "replays pre-rendered frames paced like a camera";
    s.blocking_io = true;
    return s;
  }
  gf::Status open(const gf::Params& p) override {
    count_ = p.get<long long>("count");
    fps_ = p.get<double>("fps");
    return gf::Status::ok();
  }
  gf::Status process(gf::ProcessContext& ctx) override {
    if (n_ >= count_) return gf::Status::end_of_stream();
    if (fps_ > 0) {
      if (n_ == 0) start_ = gf::steady_seconds();
      gf::sleep_until_steady(start_ + static_cast<double>(n_) / fps_);
    }
    gf::Frame f;
    f.bgr = replay_frames()[static_cast<std::size_t>(n_) % replay_frames().size()];
    ctx.set_clock(static_cast<std::uint64_t>(n_), static_cast<double>(n_) / (fps_ > 0 ? fps_ : 30));
    ctx.emit("FRAME", std::move(f));
    ++n_;
    return gf::Status::ok();
  }

 private:
  long long count_ = 0, n_ = 0;
  double fps_ = 0, start_ = 0;
};

/// Where a live run's results arrive: a frame beside a gesture computed from it, as a results writer gets them
/// (its FRAME input shares the camera's `latest` stream). Records, per frame that arrives, the time from the frame's
/// capture (Packet::origin) to here.
class ResultSink : public gf::Node {
 public:
  struct Arrival {
    std::uint64_t seq;
    double latency_s;
  };
  static gf::NodeSpec spec() {
    gf::NodeSpec s;
    s.type = "BenchResultSink";
    s.summary = "counts the frames that reach it with their gesture, and their capture-to-here time";
    s.input("FRAME", gf::PortType::Frame);
    s.input("GESTURE", gf::PortType::Gesture);
    s.param(gf::param_int("slot", 0).range(0, 63).describe("which of arrivals() this sink fills"));
    return s;
  }
  /// Filled by the sinks of a run, by their `slot`; the caller clears it before the run.
  static std::vector<std::vector<Arrival>>& arrivals() {
    static std::vector<std::vector<Arrival>> a(64);
    return a;
  }
  gf::Status open(const gf::Params& p) override {
    slot_ = static_cast<std::size_t>(p.get<long long>("slot"));
    return gf::Status::ok();
  }
  gf::Status process(gf::ProcessContext& ctx) override {
    const gf::Packet& g = ctx.input("GESTURE");
    if (g.origin() > 0) arrivals()[slot_].push_back({ctx.seq(), gf::steady_seconds() - g.origin()});
    return gf::Status::ok();
  }

 private:
  std::size_t slot_ = 0;
};

}  // namespace gf::bench
