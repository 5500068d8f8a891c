#pragma once
// Shared by the pipeline benchmarks: the timed run of a graph that reads the replay source (replay_source.hpp).
#include <chrono>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "gf/graph.hpp"
#include "gf/node.hpp"
#include "replay_source.hpp"

namespace gf::bench {

/// Builds and runs the graph `yaml` (its BenchReplaySource `src` set to `count` frames) once per benchmark
/// iteration, timing run(); the mean ms per frame, or -1 after state.SkipWithError. With `node_ms`, each node's
/// median process() time (ms) of the last iteration is added to it under the node's id.
inline double replay_graph_ms(benchmark::State& state, const std::string& yaml, const std::string& name, int count,
                              std::map<std::string, std::vector<double>>* node_ms = nullptr) {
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
    if (node_ms)
      for (const gf::NodeStats& n : g->stats().nodes)
        if (n.id != "src") (*node_ms)[n.id].push_back(n.latency.median_us / 1000);
  }
  return 1000 * secs / (static_cast<double>(state.iterations()) * count);
}

}  // namespace gf::bench
