// gestureflow bench: a small run writes every figure it prints, for each size, pipeline and variant; bad
// arguments give a clear error and exit 2.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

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
  ASSERT_EQ(shell(bench_cmd("--sizes 320x240,160x120 --threads 0,2 --frames 24 --reps 2 --scenes 6 --json " +
                            q(dir.str("bench.json"))),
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
    for (const json& v : run["variants"]) {
      EXPECT_GT(v["ms_per_frame"]["median"].get<double>(), 0);
      EXPECT_LE(v["ms_per_frame"]["min"].get<double>(), v["ms_per_frame"]["max"].get<double>());
      EXPECT_GT(v["frames_per_s"]["median"].get<double>(), 0);
      EXPECT_GT(v["peak_rss_mb"].get<double>(), 1);
      EXPECT_GE(v["minor_faults_per_frame"]["median"].get<double>(), 0);
      EXPECT_FALSE(v["stages"].empty());
      if (v["variant"] == "reference") continue;
      EXPECT_GT(v["ratio_to_reference"]["median"].get<double>(), 0);
      // The graph and the reference do the same job: they mostly agree on the count (not exactly: the references'
      // steps are the papers' plainly written, not the nodes').
      EXPECT_GE(v["agreement_with_reference"].get<double>(), 0.4);
      // Each stage of the graph is one of the pipeline's nodes, with its median and p99.
      for (const auto& [name, s] : v["stages"].items()) EXPECT_LE(s["median_ms"].get<double>(), s["p99_ms"].get<double>() + 1e-9) << name;
      // Every frame allocates (the frame's masks): the counting allocator sees the nodes' images.
      EXPECT_GT(v["image_allocations_per_frame"].get<double>(), 0.5);
    }
  }
}

TEST(BenchCli, BadArgumentsAreNamed) {
  std::string out;
  EXPECT_EQ(shell(bench_cmd("--sizes 640x"), out), 2) << out;
  EXPECT_NE(out.find("error: --sizes: '640x' is not WIDTHxHEIGHT (64x48 to 7680x4320), e.g. 640x480"), std::string::npos) << out;
  EXPECT_EQ(shell(bench_cmd("--threads 0,many"), out), 2) << out;
  EXPECT_NE(out.find("error: --threads: 'many' is not a thread count (0 = the calling thread) or 'all'"), std::string::npos) << out;
  EXPECT_EQ(shell(bench_cmd("--pipelines p3"), out), 2) << out;
  EXPECT_NE(out.find("error: --pipelines: 'p3' is not one of p1, p2, side_by_side"), std::string::npos) << out;
  EXPECT_EQ(shell(std::string(GF_CLI) + " bench --dir /nonexistent 2>&1", out), 2) << out;
  EXPECT_NE(out.find("error: /nonexistent/include/p1_tips_core.yaml: not found"), std::string::npos) << out;
}
