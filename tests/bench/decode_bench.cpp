// PNG decoding on one core: the PNG fast path (gf/png_decode.hpp: libdeflate and the row filters) against
// cv::imdecode (libpng and zlib), the straight-line reference, on the files `gestureflow synth` writes: medium
// synthetic scenes (8-bit RGB) and their masks (8-bit grey), encoded as cv::imwrite does by default. Every decoded
// image is checked against OpenCV's, pixel for pixel, before anything is timed.
//
//   decode_bench           7 repetitions x 40 scenes a size
//   decode_bench --quick   what CI runs (a smoke run; figures are printed, not asserted)
#include <benchmark/benchmark.h>

#include "bench_util.hpp"

#include <chrono>
#include <cstdio>
#include <map>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "gf/png_decode.hpp"
#include "hand_renderer.hpp"

namespace {
struct Files {
  std::vector<std::vector<uchar>> scenes, masks;
};
std::map<std::string, Files> g_files;               // by size
std::map<std::string, std::vector<double>> g_ms;    // "size kind decoder" -> ms a file, per repetition

Files make_files(cv::Size size, int n) {
  gf::synth::Options o;
  o.difficulty = gf::synth::Difficulty::Medium;
  o.width = size.width;
  o.height = size.height;
  gf::synth::Renderer r(7);
  const gf::synth::Person person = r.sample_person(o);
  Files f;
  for (int i = 0; i < n; ++i) {
    const auto img = r.render(r.sample_scene(person, i % 6, o));
    f.scenes.emplace_back();
    f.masks.emplace_back();
    cv::imencode(".png", img.bgr, f.scenes.back());
    cv::imencode(".png", img.mask, f.masks.back());
  }
  return f;
}

// Times one decoder over one kind of file; `fast`: gf::decode_png_fast, else cv::imdecode.
void BM_Decode(benchmark::State& state, std::string size, bool masks, bool fast) {
  const auto& files = masks ? g_files[size].masks : g_files[size].scenes;
  cv::Mat out;
  double secs = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& b : files) {
      if (fast) {
        if (!gf::decode_png_fast(b.data(), b.size(), masks, out)) state.SkipWithError("not taken by the fast path");
      } else {
        out = cv::imdecode(b, masks ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
      }
      benchmark::DoNotOptimize(out.data);
    }
    secs += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  g_ms[size + (masks ? " mask " : " scene ") + (fast ? "fast" : "opencv")].push_back(
      1e3 * secs / static_cast<double>(files.size() * static_cast<std::size_t>(state.iterations())));
}

bool same_as_opencv(const Files& f) {
  for (int k = 0; k < 2; ++k) {
    for (const auto& b : k ? f.masks : f.scenes) {
      cv::Mat fast;
      if (!gf::decode_png_fast(b.data(), b.size(), k == 1, fast)) return false;
      const cv::Mat ref = cv::imdecode(b, k ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
      if (ref.size() != fast.size() || ref.type() != fast.type() || cv::norm(ref, fast, cv::NORM_INF) != 0) return false;
    }
  }
  return true;
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  const bool quick = gf::bench::take_quick(argc, argv, args);
  cv::setNumThreads(1);  // one core
  const int n = quick ? 8 : 40, reps = quick ? 2 : 7;
  const std::vector<std::pair<std::string, cv::Size>> sizes = {{"640x480", {640, 480}}, {"1280x720", {1280, 720}}};
  for (const auto& [name, size] : sizes) {
    g_files[name] = make_files(size, n);
    if (!same_as_opencv(g_files[name])) {
      std::fprintf(stderr, "decode_bench: the fast path's pixels differ from cv::imdecode's at %s\n", name.c_str());
      return 1;
    }
  }
  for (int r = 0; r < reps; ++r)
    for (const auto& [name, size] : sizes)
      for (const bool masks : {false, true})
        for (const bool fast : {false, true})
          benchmark::RegisterBenchmark((name + (masks ? "/mask/" : "/scene/") + (fast ? "fast" : "opencv") + "/rep" +
                                        std::to_string(r)).c_str(),
                                       BM_Decode, name, masks, fast)
              ->Iterations(1);
  int argn = static_cast<int>(args.size());
  benchmark::Initialize(&argn, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf("\nPNG decode on one core, %d synthetic medium scenes and masks a size x %d repetitions, interleaved "
              "(medians; min-max)\n", n, reps);
  std::printf("  %-9s %-6s %22s %22s %8s\n", "size", "file", "cv::imdecode ms", "decode_png_fast ms", "ratio");
  for (const auto& [name, size] : sizes) {
    for (const char* kind : {"scene", "mask"}) {
      const auto& ref = g_ms[name + " " + kind + " opencv"];
      const auto& fast = g_ms[name + " " + kind + " fast"];
      const double r = gf::bench::median(ref), f = gf::bench::median(fast);
      std::printf("  %-9s %-6s %7.2f (%5.2f-%5.2f) %10.2f (%5.2f-%5.2f) %7.2fx\n", name.c_str(), kind, r,
                  *std::min_element(ref.begin(), ref.end()), *std::max_element(ref.begin(), ref.end()), f,
                  *std::min_element(fast.begin(), fast.end()), *std::max_element(fast.begin(), fast.end()),
                  f > 0 ? r / f : 0.0);
    }
  }
  std::printf("  (ratio: cv::imdecode's time over the fast path's; the same pixels, checked)\n");
  return 0;
}
