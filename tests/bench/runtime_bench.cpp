// The runtime's own cost: a 640x480 frame through a chain of 8 pass-through (Identity) nodes, as a graph
// (threads: 0, and threads: 2 with queues between worker threads), against a straight-line loop that calls the
// same node functions directly, in the same run. Prints the overhead per hop (graph - reference) / 8.
//
//   runtime_bench            full run (5 repetitions x 3000 frames)
//   runtime_bench --quick    short run for CI
//   runtime_bench --check    exit 1 when a target is missed (<= 5 us/hop with threads 0, <= 20 us with threads 2)
#include <benchmark/benchmark.h>

#include "bench_util.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <iostream>
#include <map>

#include "gf/graph.hpp"
#include "gf/log.hpp"
#include "gf/plugin.hpp"

namespace {

constexpr int kHops = 8;
int g_frames = 3000;
std::map<std::string, std::vector<double>> g_per_frame_us;  // per repetition

std::string chain_yaml(int threads, int frames) {
  std::string y = "threads: " + std::to_string(threads) +
                  "\nnodes:\n  - {id: src, type: SyntheticSource, params: {count: " + std::to_string(frames) +
                  ", width: 640, height: 480, share: true}, outputs: {FRAME: s0}}\n";
  for (int i = 1; i <= kHops; ++i)
    y += "  - {id: p" + std::to_string(i) + ", type: Identity, inputs: {IN: s" + std::to_string(i - 1) +
         "}, outputs: {OUT: s" + std::to_string(i) + "}}\n";
  return y;
}

void BM_StraightLine(benchmark::State& state) {
  const gf::Registry& reg = gf::Registry::global();
  const auto* src_info = reg.find("SyntheticSource");
  const auto* id_info = reg.find("Identity");
  gf::Diagnostics d;
  gf::GraphConfig cfg = gf::parse_graph_string(chain_yaml(0, g_frames), "bench", d);
  auto src = src_info->factory();
  src->open(gf::resolve_params(cfg.nodes[0], src_info->spec));
  std::vector<std::unique_ptr<gf::Node>> nodes;
  std::vector<std::unique_ptr<gf::ProcessContext>> ctxs;
  for (int i = 0; i < kHops; ++i) {
    nodes.push_back(id_info->factory());
    nodes.back()->open(gf::resolve_params(cfg.nodes[i + 1], id_info->spec));
    ctxs.push_back(std::make_unique<gf::ProcessContext>(id_info->spec, "p"));
  }
  gf::ProcessContext sctx(src_info->spec, "src");
  double total_s = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    for (int f = 0; f < g_frames; ++f) {
      sctx.reset(sctx.seq(), sctx.timestamp());
      src->process(sctx);
      gf::Packet p = sctx.outputs()[0];
      for (int i = 0; i < kHops; ++i) {
        auto& c = *ctxs[i];
        c.inputs()[0] = p;
        c.reset(p.seq(), p.timestamp());
        nodes[i]->process(c);
        p = c.outputs()[0];
        c.inputs()[0] = gf::Packet();
      }
      benchmark::DoNotOptimize(p);
    }
    total_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  g_per_frame_us["reference"].push_back(1e6 * total_s / (static_cast<double>(state.iterations()) * g_frames));
  state.SetItemsProcessed(state.iterations() * g_frames);
}

void BM_Graph(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  gf::Diagnostics d;
  gf::GraphConfig cfg = gf::parse_graph_string(chain_yaml(threads, g_frames), "bench", d);
  gf::validate_graph(cfg, gf::Registry::global(), d);
  if (!d.empty()) {
    state.SkipWithError(d.str().c_str());
    return;
  }
  double total_s = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto g = gf::Graph::create(cfg, gf::Registry::global(), d);
    state.ResumeTiming();
    auto t0 = std::chrono::steady_clock::now();
    gf::RunResult r = g->run();
    total_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!r.ok) state.SkipWithError(r.stop_reason.c_str());
  }
  g_per_frame_us["threads:" + std::to_string(threads)].push_back(
      1e6 * total_s / (static_cast<double>(state.iterations()) * g_frames));
  state.SetItemsProcessed(state.iterations() * g_frames);
}


}  // namespace

int main(int argc, char** argv) {
  bool quick = false, check = false;
  std::vector<char*> args{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick"))
      quick = true;
    else if (!std::strcmp(argv[i], "--check"))
      check = true;
    else
      args.push_back(argv[i]);
  }
  auto report = gf::load_plugins(gf::Registry::global(), {GF_PLUGIN_DIR});
  for (auto& e : report.errors) std::cerr << e << "\n";
  if (!gf::Registry::global().find("Identity")) {
    std::cerr << "runtime_bench: the basic plugin was not found in " << GF_PLUGIN_DIR << "\n";
    return 1;
  }
  gf::set_log_level("warn");
  g_frames = quick ? 500 : 3000;
  const int reps = quick ? 3 : 7;
  // Interleave the variants so that machine noise hits them alike.
  for (int r = 0; r < reps; ++r) {
    benchmark::RegisterBenchmark(("straight_line/rep" + std::to_string(r)).c_str(), BM_StraightLine)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
    for (int t : {0, 2})
      benchmark::RegisterBenchmark(("graph/rep" + std::to_string(r)).c_str(), BM_Graph)
          ->Arg(t)
          ->Iterations(1)
          ->Unit(benchmark::kMillisecond);
  }
  int bargc = static_cast<int>(args.size());
  benchmark::Initialize(&bargc, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();

  const double ref = gf::bench::median(g_per_frame_us["reference"]);
  auto spread = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? std::string("-") : std::to_string(v.front()).substr(0, 6) + ".." + std::to_string(v.back()).substr(0, 6);
  };
  std::printf("\n640x480 frame, chain of %d Identity nodes, %d frames x %d repetitions (medians)\n", kHops, g_frames,
              reps);
  std::printf("  straight-line reference: %8.2f us/frame  (spread %s)\n", ref, spread(g_per_frame_us["reference"]).c_str());
  bool ok = true;
  for (auto [name, target] : {std::pair<std::string, double>{"threads:0", 5.0}, {"threads:2", 20.0}}) {
    const double g = gf::bench::median(g_per_frame_us[name]);
    const double hop = (g - ref) / kHops;
    std::printf("  graph %-9s          %8.2f us/frame  (spread %s), ratio %.1fx\n", name.c_str(), g,
                spread(g_per_frame_us[name]).c_str(), ref > 0 ? g / ref : 0.0);
    std::printf("  per-hop overhead %-9s %7.2f us   target <= %.0f us: %s\n", name.c_str(), hop, target,
                hop <= target ? "met" : "MISSED");
    ok = ok && hop <= target;
  }
  return (check && !ok) ? 1 : 0;
}
