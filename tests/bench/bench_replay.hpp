#pragma once
// Shared by the pipeline benchmarks: a source node replaying frames rendered once before the run, and the timed
// run of a graph that reads it.
#include <chrono>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "gf/graph.hpp"
#include "gf/node.hpp"

namespace gf::bench {

/// Frames rendered once before a run; ReplaySource cycles through them.
inline std::vector<cv::Mat>& replay_frames() {
  static std::vector<cv::Mat> frames;
  return frames;
}

/// A source that replays replay_frames() (`count` frames), so decoding and rendering are not measured.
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

/// Builds and runs the graph `yaml` (its BenchReplaySource `src` set to `count` frames) once per benchmark
/// iteration, timing run(); the mean ms per frame, or -1 after state.SkipWithError.
inline double replay_graph_ms(benchmark::State& state, const std::string& yaml, const std::string& name, int count) {
  gf::Diagnostics d;
  gf::GraphConfig cfg = gf::parse_graph_string(yaml, name, d);
  gf::apply_overrides(cfg, {"src.count=" + std::to_string(count)}, d);
  gf::validate_graph(cfg, gf::Registry::global(), d);
  if (!d.empty()) {
    state.SkipWithError(d.str().c_str());
    return -1;
  }
  double secs = 0;
  for (auto _ : state) {
    auto g = gf::Graph::create(cfg, gf::Registry::global(), d);
    if (!g) {
      state.SkipWithError(d.str().c_str());
      return -1;
    }
    auto t0 = std::chrono::steady_clock::now();
    g->run();
    secs += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return 1000 * secs / (static_cast<double>(state.iterations()) * count);
}

}  // namespace gf::bench
