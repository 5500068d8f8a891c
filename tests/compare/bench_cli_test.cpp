// gestureflow bench: a small run writes every figure it prints, for each size, pipeline and variant; bad
// arguments give a clear error and exit 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "gf/image_pool.hpp"
#include "io_env.hpp"
#include "test_env.hpp"

using nlohmann::json;
using namespace gf::test;

namespace {
std::string q(const std::string& s) { return "'" + s + "'"; }
std::string bench_cmd(const std::string& args) {
  return std::string(GF_CLI) + " bench --dir " + q(std::string(GF_SOURCE_DIR) + "/pipelines") + " " + args + " 2>&1";
}
}  // namespace

TEST(BenchCli, ASmallRunReportsEveryVariantAgainstTheReference) {
  TempDir dir("gf_bench");
  std::string out;
  ASSERT_EQ(shell(bench_cmd("--sizes 320x240,160x120 --threads 0,2 --frames 24 --reps 2 --scenes 6 --pipelines "
                            "p1,p2,side_by_side --json " +
                            q(dir.str("bench.json")) + " --plots " + q(dir.str("plots"))),
                  out),
            0)
      << out;
  EXPECT_NE(out.find("side_by_side at 160x120"), std::string::npos) << out;
  const json j = json::parse(read_file(dir.str("bench.json")));
  ASSERT_EQ(j["runs"].size(), 6u);  // 2 sizes x 3 pipelines
  for (const json& run : j["runs"]) {
    SCOPED_TRACE(run["pipeline"].get<std::string>() + " " + std::to_string(run["width"].get<int>()));
    ASSERT_EQ(run["variants"].size(), 3u);  // reference, threads 0, threads 2
    EXPECT_EQ(run["variants"][0]["variant"], "reference");
    // The counting allocator sees images: the reference allocates its masks every frame.
    const double ref_images = run["variants"][0]["image_allocations_per_frame"].get<double>();
    EXPECT_GT(ref_images, 0.5);
    for (const json& v : run["variants"]) {
      EXPECT_GT(v["ms_per_frame"]["median"].get<double>(), 0);
      EXPECT_LE(v["ms_per_frame"]["min"].get<double>(), v["ms_per_frame"]["max"].get<double>());
      EXPECT_GT(v["frames_per_s"]["median"].get<double>(), 0);
      EXPECT_GT(v["peak_rss_mb"].get<double>(), 1);
      EXPECT_GE(v["minor_faults_per_frame"]["median"].get<double>(), 0);
      EXPECT_FALSE(v["stages"].empty());
      if (v["variant"] == "reference") continue;
      EXPECT_GT(v["ratio_to_reference"]["median"].get<double>(), 0);
      // A frame's compute through the graph is timed per frame (its path's process() times), as the reference's.
      EXPECT_GT(v["frame_median_ms"].get<double>(), 0);
      EXPECT_LE(v["frame_median_ms"].get<double>(), v["frame_p99_ms"].get<double>());
      // The graph and the reference do the same job: they mostly agree on the count (not exactly: the references'
      // steps are the papers' plainly written, not the nodes').
      EXPECT_GE(v["agreement_with_reference"].get<double>(), 0.4);
      // Each stage of the graph is one of the pipeline's nodes, with its median and p99.
      for (const auto& [name, s] : v["stages"].items()) EXPECT_LE(s["median_ms"].get<double>(), s["p99_ms"].get<double>() + 1e-9) << name;
      // The nodes reuse their images (pools, kept scratch): fewer than the reference even in these short runs,
      // where filling the pools is a good part of the count (SteadyState.* checks 0 once warm). One thread only:
      // with more, how many frames are in flight at once (so how many buffers a pool needs) is the scheduler's.
      // (Not in a ThreadSanitizer build, where the pools allocate every buffer: gf::ImagePool::reuses().)
      if (v["threads"] == 0 && gf::ImagePool::reuses()) {
        EXPECT_LT(v["image_allocations_per_frame"].get<double>(), ref_images);
      }
    }
  }
  // --plots: a panel per pipeline in each picture; a line per variant against the frame size, a line per size
  // against the thread count; the histogram at the size nearest 640x480 holds every frame of both repetitions of
  // every variant (each graph frame's compute is read from its path).
  const std::string by_size = read_file(dir.str("plots/bench_latency_vs_size.svg"));
  const std::string by_threads = read_file(dir.str("plots/bench_throughput_vs_threads.svg"));
  const std::string hist = read_file(dir.str("plots/bench_compute_histogram.svg"));
  auto count = [](const std::string& s, const std::string& what) {
    int n = 0;
    for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
    return n;
  };
  for (const std::string* svg : {&by_size, &by_threads, &hist}) {
    EXPECT_EQ(svg->rfind("<svg xmlns=", 0), 0u);
    EXPECT_EQ(svg->substr(svg->size() - 7), "</svg>\n");
    EXPECT_EQ(svg->find("nan"), std::string::npos);
    for (const char* p : {">p1", ">p2", ">side_by_side"}) EXPECT_NE(svg->find(p), std::string::npos) << p;
  }
  EXPECT_EQ(count(by_size, "<polyline"), 9);     // 3 pipelines x (reference, threads 0, threads 2)
  EXPECT_EQ(count(by_threads, "<polyline"), 6);  // 3 pipelines x 2 sizes
  EXPECT_NE(by_threads.find(">160x120 ("), std::string::npos);
  EXPECT_EQ(count(hist, ">side_by_side at 320x240</text>"), 1);
  EXPECT_EQ(count(hist, " (48 frames)</text>"), 9) << hist;
  EXPECT_NE(out.find("bench: wrote " + dir.str("plots/bench_compute_histogram.svg")), std::string::npos) << out;
}

// The robust pipeline (a suite of its own: the ThreadSanitizer run's BenchCli.* filter does not reach the robust
// plugin, which that build leaves out): its graph ends in an SVM the bench trains on the frames first, its reference
// is the module (OpenCV's face cascade and HOG, libsvm) and times its five steps; both answer on the frames they were
// trained on, so they mostly agree. Not all of its nodes pool their images yet: the allocations are reported, not
// held to the paper nodes' bound (docs/benchmarks.md).
TEST(BenchRobust, ItsGraphAgainstItsReferenceModule) {
  TempDir dir("gf_bench_robust");
  std::string out;
  const std::string tmp = dir.str("tmp");
  std::filesystem::create_directories(tmp);
  ASSERT_EQ(shell("TMPDIR=" + q(tmp) + " " +
                      bench_cmd("--sizes 320x240 --threads 0,2 --frames 24 --reps 2 --scenes 12 --pipelines robust --json " +
                                q(dir.str("bench.json"))),
                  out),
            0)
      << out;
  EXPECT_NE(out.find("robust at 320x240"), std::string::npos) << out;
  const json j = json::parse(read_file(dir.str("bench.json")));
  ASSERT_EQ(j["runs"].size(), 1u);
  const json& run = j["runs"][0];
  EXPECT_EQ(run["pipeline"], "robust");
  ASSERT_EQ(run["variants"].size(), 3u);
  const json& ref = run["variants"][0];
  EXPECT_EQ(ref["variant"], "reference");
  for (const char* st : {"rb.faces", "rb.skin", "rb.hand", "rb.features", "rb.svm"}) {
    ASSERT_TRUE(ref["stages"].contains(st)) << st;
    EXPECT_GT(ref["stages"][st]["median_ms"].get<double>(), 0) << st;
  }
  for (std::size_t v = 1; v < 3; ++v) {
    const json& g = run["variants"][v];
    SCOPED_TRACE(g["variant"].get<std::string>());
    for (const char* st : {"rb_faces", "rb_skin", "rb_hand", "rb_shape", "rb_svm"}) EXPECT_TRUE(g["stages"].contains(st)) << st;
    EXPECT_GT(g["ratio_to_reference"]["median"].get<double>(), 0);
    EXPECT_GE(g["agreement_with_reference"].get<double>(), 0.4);
    EXPECT_LE(g["frame_median_ms"].get<double>(), g["frame_p99_ms"].get<double>());
  }
  // The temporary model (in TMPDIR) is gone with the command.
  EXPECT_TRUE(std::filesystem::is_empty(tmp));
}

TEST(BenchCli, LiveRunsLoseNoComputedResultAndBoundTheLatency) {
  // A camera at 120 and at 1000 frames/s into P1 and into both pipelines side by side, 2 threads, 640x480: at 1000
  // the graph is slower than the camera, so the `latest` stream drops frames; every gesture computed must still
  // reach the sink beside its frame (where a results writer sits).
  TempDir dir("gf_bench_live");
  std::string out;
  ASSERT_EQ(shell(bench_cmd("--live 120,1000 --quick --threads 2 --pipelines p1,side_by_side --scenes 6 --json " +
                            q(dir.str("live.json")) + " --plots " + q(dir.str("plots"))),
                  out),
            0)
      << out;
  EXPECT_NE(out.find("side_by_side at 640x480, live"), std::string::npos) << out;
  EXPECT_NE(out.find("lost results: 0"), std::string::npos) << out;
  const json j = json::parse(read_file(dir.str("live.json")));
  ASSERT_EQ(j["runs"].size(), 2u);
  for (const json& run : j["runs"]) {
    SCOPED_TRACE(run["pipeline"].get<std::string>());
    ASSERT_EQ(run["live"].size(), 2u);
    for (const json& r : run["live"]) {
      const double fps = r["fps"].get<double>();
      SCOPED_TRACE(fps);
      EXPECT_EQ(r["captured"].get<int>(), static_cast<int>(1.5 * fps));
      EXPECT_GT(r["computed"].get<int>(), 10);
      EXPECT_EQ(r["lost"].get<int>(), 0);
      EXPECT_EQ(r["joined"].get<int>(), r["computed"].get<int>());
      EXPECT_LE(r["frames_max_depth"].get<int>(), 2);
      EXPECT_GT(r["latency_ms"]["median"].get<double>(), 0);
      EXPECT_LE(r["latency_ms"]["median"].get<double>(), r["latency_ms"]["p99"].get<double>());
      EXPECT_GT(r["compute_ms"].get<double>(), 0);
      if (fps == 1000) {
        EXPECT_GT(r["dropped"].get<int>(), 0) << "the camera outran the graph";
      }
    }
  }
  // The latency histogram: a panel per pipeline (and thread count), an outline per rate holding every joined
  // gesture.
  const std::string hist = read_file(dir.str("plots/bench_live_latency_histogram.svg"));
  EXPECT_NE(hist.find(">p1 at 640x480, threads 2</text>"), std::string::npos);
  EXPECT_NE(hist.find(">side_by_side at 640x480, threads 2</text>"), std::string::npos);
  EXPECT_NE(hist.find(">1000 fps: median "), std::string::npos);
  const json& p1_120 = j["runs"][0]["live"][0];
  EXPECT_NE(hist.find(">120 fps: median " + [&] {
              char b[32];
              std::snprintf(b, sizeof b, "%.2f", p1_120["latency_ms"]["median"].get<double>());
              return std::string(b);
            }() + ", "),
            std::string::npos)
      << hist;
  EXPECT_NE(hist.find(" (" + std::to_string(p1_120["joined"].get<int>()) + " frames)</text>"), std::string::npos);
  EXPECT_EQ(hist.find("nan"), std::string::npos);
}

TEST(BenchCli, BadArgumentsAreNamed) {
  std::string out;
  EXPECT_EQ(shell(bench_cmd("--sizes 640x"), out), 2) << out;
  EXPECT_NE(out.find("error: --sizes: '640x' is not WIDTHxHEIGHT (64x48 to 7680x4320), e.g. 640x480"), std::string::npos) << out;
  EXPECT_EQ(shell(bench_cmd("--threads 0,many"), out), 2) << out;
  EXPECT_NE(out.find("error: --threads: 'many' is not a thread count (0 = the calling thread) or 'all'"), std::string::npos) << out;
  EXPECT_EQ(shell(bench_cmd("--pipelines p3"), out), 2) << out;
  EXPECT_NE(out.find("error: --pipelines: 'p3' is not one of p1, p2, robust, side_by_side"), std::string::npos) << out;
  EXPECT_EQ(shell(bench_cmd("--live 30,fast"), out), 2) << out;
  EXPECT_NE(out.find("error: --live: 'fast' is not a frame rate (1 to 1000 frames/s), e.g. --live 30,60,120"), std::string::npos) << out;
  TempDir dir("gf_bench_bad");
  std::ofstream(dir.str("taken")) << "a file";
  EXPECT_EQ(shell(bench_cmd("--plots " + q(dir.str("taken"))), out), 2) << out;
  EXPECT_NE(out.find("error: --plots: " + dir.str("taken") + ": not a folder"), std::string::npos) << out;
  EXPECT_EQ(read_file(dir.str("taken")), "a file");
  EXPECT_EQ(shell(std::string(GF_CLI) + " bench --dir /nonexistent 2>&1", out), 2) << out;
  EXPECT_NE(out.find("error: /nonexistent/include/p1_tips_core.yaml: not found"), std::string::npos) << out;
}
