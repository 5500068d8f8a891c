// Pipeline P2 per frame (640x480, one thread): the graph (threads: 0) against a straight-line loop of the same
// functions, and a naive version (HSV image + inRange, cv::medianBlur, connectedComponentsWithStats) for scale.
// Frames are synthetic scenes rendered once and replayed, so decoding is not measured.
//   p2_bench            7 repetitions x 600 frames;   p2_bench --quick   what CI runs (a smoke run)
// Targets: graph <= 1.15 x the straight-line reference, and <= 2.5 ms per frame.
#include <benchmark/benchmark.h>

#include "bench_replay.hpp"
#include "bench_util.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <map>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "gf/graph.hpp"
#include "gf/log.hpp"
#include "gf/plugin.hpp"
#include "hand_renderer.hpp"
#include "pixel_transition_count_node.hpp"
#include "region_gate_p2_node.hpp"
#include "skin_rgb_hsv_node.hpp"

namespace {

std::vector<cv::Mat>& g_frames = gf::bench::replay_frames();
int g_count = 600;
std::map<std::string, std::vector<double>> g_ms;  // per-frame ms, per repetition


const char* kGraph = R"(
threads: 0
nodes:
  - {id: src, type: BenchReplaySource, outputs: {FRAME: frames}}
  - {id: skin, type: SkinRgbHsv, inputs: {FRAME: frames}, outputs: {MASK: skin}}
  - {id: gate, type: RegionGateP2, inputs: {MASK: skin}, outputs: {MASK: hand, REGIONS: regions}}
  - {id: count, type: PixelTransitionCount, inputs: {MASK: hand, REGIONS: regions}, outputs: {FEATURES: features}}
  - {id: rule, type: FingerCountRule, inputs: {FEATURES: features}, outputs: {GESTURE: gesture}}
)";

void BM_Graph(benchmark::State& state) {
  const double ms = gf::bench::replay_graph_ms(state, kGraph, "p2_bench.yaml", g_count);
  if (ms >= 0) g_ms["graph"].push_back(ms);
}

// The same steps, called directly.
void BM_StraightLine(benchmark::State& state) {
  gf::GateP2Params gp;
  gf::TransitionParams tp;
  double secs = 0;
  int fives = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < g_count; ++i) {
      const cv::Mat& img = g_frames[static_cast<std::size_t>(i) % g_frames.size()];
      cv::Mat skin, hand;
      gf::HandRegions r;
      gf::skin_rgb_hsv(img, skin, 2, 28, 50, 200);
      gf::region_gate_p2(skin, gp, hand, r);
      gf::Features f = gf::pixel_transition_count(hand, r, tp);
      fives += f.reject_reason.empty() && f.values[0] == 5;  // the rule: a comparison
    }
    secs += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  benchmark::DoNotOptimize(fives);
  g_ms["reference"].push_back(1000 * secs / (static_cast<double>(state.iterations()) * g_count));
}

// The obvious way: an HSV image and three masks, cv::medianBlur, components with stats.
void BM_Naive(benchmark::State& state) {
  double secs = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < g_count; ++i) {
      const cv::Mat& img = g_frames[static_cast<std::size_t>(i) % g_frames.size()];
      cv::Mat hsv, in_range, ch[3], rg, gb, skin, med, labels, stats, cents;
      cv::cvtColor(img, hsv, cv::COLOR_BGR2HSV);
      cv::inRange(hsv, cv::Scalar(2, 51, 0), cv::Scalar(13, 199, 255), in_range);
      cv::split(img, ch);
      cv::compare(ch[2], ch[1], rg, cv::CMP_GT);
      cv::compare(ch[1], ch[0], gb, cv::CMP_GT);
      skin = in_range & rg & gb;
      cv::medianBlur(skin, med, 5);
      const int n = cv::connectedComponentsWithStats(med, labels, stats, cents, 8);
      int best = 0;
      for (int k = 1; k < n; ++k)
        if (stats.at<int>(k, cv::CC_STAT_AREA) > (best ? stats.at<int>(best, cv::CC_STAT_AREA) : 0)) best = k;
      cv::Mat hand = labels == best;
      const cv::Mat kern = cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5});
      cv::dilate(hand, hand, kern);
      cv::erode(hand, hand, kern);
      benchmark::DoNotOptimize(cv::boundingRect(hand));
    }
    secs += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  g_ms["naive"].push_back(1000 * secs / (static_cast<double>(state.iterations()) * g_count));
}


}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  const bool quick = gf::bench::take_quick(argc, argv, args);
  cv::setNumThreads(1);
  gf::set_log_level("warn");
  auto rep = gf::load_plugins(gf::Registry::global(), {GF_PLUGIN_DIR});
  for (auto& e : rep.errors) std::fprintf(stderr, "%s\n", e.c_str());
  gf::Registry::global().add(gf::bench::ReplaySource::spec(), [] { return std::make_unique<gf::bench::ReplaySource>(); }, "<p2_bench>");
  gf::synth::Renderer r(11);
  gf::synth::Options o;
  o.difficulty = gf::synth::Difficulty::Medium;
  std::vector<gf::synth::Person> persons;
  for (int i = 0; i < 6; ++i) persons.push_back(r.sample_person(o));
  for (int i = 0; i < 30; ++i) g_frames.push_back(r.render(r.sample_scene(persons[i % 6], 1 + i % 5, o)).bgr);
  g_count = quick ? 120 : 600;
  const int reps = quick ? 2 : 7;
  for (int k = 0; k < reps; ++k) {
    benchmark::RegisterBenchmark(("p2/reference/rep" + std::to_string(k)).c_str(), BM_StraightLine)->Iterations(1);
    benchmark::RegisterBenchmark(("p2/graph/rep" + std::to_string(k)).c_str(), BM_Graph)->Iterations(1);
    benchmark::RegisterBenchmark(("p2/naive/rep" + std::to_string(k)).c_str(), BM_Naive)->Iterations(1);
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const double ref = gf::bench::median(g_ms["reference"]), graph = gf::bench::median(g_ms["graph"]), naive = gf::bench::median(g_ms["naive"]);
  std::printf("\nP2 per frame, 640x480 synthetic scenes, one thread, %d frames x %d repetitions (medians)\n", g_count, reps);
  std::printf("  straight-line reference: %.3f ms\n", ref);
  std::printf("  graph (threads: 0):      %.3f ms  ratio %.3f  target <= 1.15: %s;  <= 2.5 ms: %s\n", graph,
              ref > 0 ? graph / ref : 0.0, graph <= 1.15 * ref ? "met" : "MISSED", graph <= 2.5 ? "met" : "MISSED");
  std::printf("  naive (HSV + medianBlur + stats): %.3f ms  (%.2fx the reference)\n", naive, ref > 0 ? naive / ref : 0.0);
  return 0;
}
