// Synthetic scene throughput: 640x480 scenes rendered on one core, per difficulty (target >= 200 frames/s).
// For scale, the same run times one plain OpenCV pass over a 640x480 frame (a 5x5 Gaussian blur) as a reference.
//
//   synth_bench            7 repetitions x 300 scenes
//   synth_bench --quick    what CI runs (a smoke run; figures are printed, not asserted)
#include <benchmark/benchmark.h>

#include "bench_util.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <map>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "hand_renderer.hpp"

namespace {
int g_scenes = 300;
std::map<std::string, std::vector<double>> g_fps;

void BM_Render(benchmark::State& state) {
  const auto d = static_cast<gf::synth::Difficulty>(state.range(0));
  gf::synth::Options o;
  o.difficulty = d;
  gf::synth::Renderer r(1);
  std::vector<gf::synth::Person> persons;
  for (int i = 0; i < 8; ++i) persons.push_back(r.sample_person(o));
  double secs = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < g_scenes; ++i) {
      auto img = r.render(r.sample_scene(persons[static_cast<std::size_t>(i) % persons.size()], i % 6, o));
      benchmark::DoNotOptimize(img.bgr.data);
    }
    secs += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  g_fps[gf::synth::difficulty_name(d)].push_back(static_cast<double>(g_scenes) * state.iterations() / secs);
}

void BM_Reference(benchmark::State& state) {
  cv::Mat a(480, 640, CV_8UC3, cv::Scalar(90, 120, 200)), b;
  double secs = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < g_scenes; ++i) {
      cv::GaussianBlur(a, b, cv::Size(5, 5), 0);
      benchmark::DoNotOptimize(b.data);
    }
    secs += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  g_fps["reference"].push_back(static_cast<double>(g_scenes) * state.iterations() / secs);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  const bool quick = gf::bench::take_quick(argc, argv, args);
  cv::setNumThreads(1);  // one core
  g_scenes = quick ? 60 : 300;
  const int reps = quick ? 2 : 7;
  for (int r = 0; r < reps; ++r) {
    benchmark::RegisterBenchmark(("reference/rep" + std::to_string(r)).c_str(), BM_Reference)->Iterations(1);
    for (int d = 0; d < 3; ++d)
      benchmark::RegisterBenchmark(("render/rep" + std::to_string(r)).c_str(), BM_Render)->Arg(d)->Iterations(1);
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const double ref = gf::bench::median(g_fps["reference"]);
  std::printf("\nsynthetic 640x480 scenes on one core, %d scenes x %d repetitions (medians)\n", g_scenes, reps);
  std::printf("  reference (5x5 Gaussian blur of a frame): %8.0f frames/s\n", ref);
  for (const char* d : {"easy", "medium", "hard"}) {
    const double f = gf::bench::median(g_fps[d]);
    std::printf("  render %-6s %8.0f frames/s  (%.1f reference passes per scene)  target >= 200: %s\n", d, f,
                f > 0 ? ref / f : 0.0, f >= 200 ? "met" : "MISSED");
  }
  return 0;
}
