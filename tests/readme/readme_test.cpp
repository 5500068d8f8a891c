// Every `gestureflow` command of the README, taken from the README itself and run as written, in order, in a fresh
// folder laid out like a clone (pipelines/ beside the work folder's out/ and data/, ../shared beside it): each must
// do what its line says. A few cannot do that on a CI machine, and what they do instead is checked:
//   - a camera source where no camera is present: the clear error naming the missing device, in under 2 s;
//   - lines that read ../shared where it is absent: skipped with a visible message (a user's clone has none);
//   - the NAO sweep of 100 sequences per mode (about 19 min): run with --sequences 2, its short version; likewise
//     bench (--quick), the 30-minute soak (30 s) and the robust pipeline's training (the coarse grid).
// Lines joined where they end in a backslash; the comment after "  #" cut.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "test_env.hpp"

namespace fs = std::filesystem;

namespace {

// The README's command lines that start with `gestureflow ` (in ```sh blocks, the quick start's scripts excluded).
std::vector<std::string> readme_commands() {
  std::ifstream in(std::string(GF_SOURCE_DIR) + "/README.md");
  std::vector<std::string> cmds;
  std::string line, cur;
  bool block = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) {
      block = !block;
      continue;
    }
    if (!block) continue;
    if (cur.empty() && line.rfind("gestureflow ", 0) != 0) continue;
    cur += line;
    if (!cur.empty() && cur.back() == '\\') {
      cur.pop_back();
      continue;
    }
    if (auto hash = cur.find("  #"); hash != std::string::npos) cur.resize(hash);
    while (!cur.empty() && cur.back() == ' ') cur.pop_back();
    cmds.push_back(std::regex_replace(cur, std::regex(" {2,}"), " "));
    cur.clear();
  }
  return cmds;
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

bool camera_present() {
  std::error_code ec;
  for (auto& e : fs::directory_iterator("/dev", ec))
    if (e.path().filename().string().rfind("video", 0) == 0) return true;
  return false;
}

// A sanitizer build runs the command several times slower: a time bound below is this many times wider there
// (asan_long_readme_tests; the plain build keeps the bound as written).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr double kSlower = 4;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr double kSlower = 4;
#else
constexpr double kSlower = 1;
#endif
#else
constexpr double kSlower = 1;
#endif

}  // namespace

TEST(Readme, EveryGestureflowCommandRunsAsWritten) {
  const auto cmds = readme_commands();
  ASSERT_GE(cmds.size(), 25u) << "the README's command lines";
  const fs::path root = fs::temp_directory_path() / ("gf_readme_all_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const fs::path work = root / "gestureflow";
  fs::create_directories(work);
  fs::create_directory_symlink(fs::path(GF_SOURCE_DIR) / "pipelines", work / "pipelines");
  std::error_code ec;
  const fs::path shared = fs::weakly_canonical(fs::path(GF_SOURCE_DIR) / ".." / "shared", ec);
  const bool have_shared = fs::is_directory(shared / "data", ec);
  if (have_shared) fs::create_directory_symlink(shared, root / "shared");
  const bool camera = camera_present();
  std::size_t ran = 0, skipped = 0;
  for (const std::string& written : cmds) {
    SCOPED_TRACE(written);
    std::string cmd = written;
    std::string what = "runs";
    if (has(cmd, "../shared") || has(cmd, "_digits.yaml") || has(cmd, "p1_svm.yaml") || has(cmd, "robust.yaml")) {
      // These read the real datasets (the digits pipelines, and P1's SVM and the robust pipeline train on them).
      if (!have_shared) {
        std::printf("[ SKIPPED  ] %s: needs ../shared/data, absent here\n", written.c_str());
        ++skipped;
        continue;
      }
    }
    if (has(cmd, "nao-sweep --sequences 100")) {
      cmd = std::regex_replace(cmd, std::regex("--sequences 100"), "--sequences 2");
      what = "short version";
    }
    if (has(cmd, "train pipelines/robust.yaml") && !has(cmd, "--opt grid=")) {
      // The full grid takes 2.5-8 min here; the coarse one is the same trainer on a quarter of the (C, gamma) points.
      // p1_classifier_test's SVM tests run the full grid.
      cmd += " --opt grid=coarse";
      what = "short version";
    }
    if (cmd == "gestureflow bench" || cmd.rfind("gestureflow bench --live", 0) == 0) {
      cmd += " --quick";  // the full runs take ~8 and ~5 min; --quick is the same code on fewer sizes and threads
      what = "short version";
    }
    // The soak's own ctest (soak_short: 2 minutes, warm-up 40 s) makes its memory and latency checks. Here the line
    // only has to run: in 30 s the heap is still filling to its working set (RSS climbs for the first ~40 s, then
    // stays flat), so neither a growth nor a drift limit means anything.
    if (has(cmd, "soak --minutes 30")) {
      cmd = std::regex_replace(cmd, std::regex("--minutes 30"),
                               "--minutes 0.5 --sample 5 --warmup 10 --max-drift 100 --max-growth 100");
      what = "short version";
    }
    const bool needs_camera = has(cmd, "--source camera") || has(cmd, "p2_ros.yaml") || has(cmd, "p2_ros2.yaml");
    if (needs_camera) {
      if (camera) {
        std::printf("[ SKIPPED  ] %s: a camera is present and the line would run until stopped\n", written.c_str());
        ++skipped;
        continue;
      }
      what = "no camera";
    }
    std::string out;
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = gf::test::shell("cd " + work.string() + " && env -u DISPLAY -u WAYLAND_DISPLAY timeout 900 " + GF_BIN_DIR +
                                       "/" + cmd + " 2>&1",
                                   out);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[ README   ] %-96s %-13s exit %d, %.1f s\n", written.c_str(), what.c_str(), rc, s);
    ++ran;
    if (needs_camera) {
      EXPECT_EQ(rc, 1) << out;
      EXPECT_TRUE(has(out, "cannot open camera") && has(out, "no camera devices present")) << out;
      EXPECT_LT(s, 2.0 * kSlower);
      continue;
    }
    ASSERT_EQ(rc, 0) << out;
    // What the line says it makes.
    if (has(cmd, "run pipelines/side_by_side.yaml")) {
      EXPECT_TRUE(fs::exists(work / "out/side_by_side/video.mp4"));
      EXPECT_TRUE(has(out, "summary: out/side_by_side/summary.md")) << out;
    }
    if (has(cmd, "run pipelines/p2_turtlebot.yaml") && !has(cmd, "--robot-video")) { EXPECT_TRUE(fs::exists(work / "out/p2_turtlebot/trajectory.png")); }
    if (has(cmd, "--robot-video out/tb.avi")) { EXPECT_GT(fs::file_size(work / "out/tb.avi", ec), 10000u); }
    if (has(cmd, "run pipelines/p1_nao.yaml")) { EXPECT_TRUE(fs::exists(work / "out/p1_nao/footprints.png")); }
    if (has(cmd, "--show")) { EXPECT_TRUE(has(out, "no display")) << out; }
    if (has(cmd, "--watch")) { EXPECT_TRUE(has(out, "watching ")) << out; }
    if (has(cmd, "bench --quick")) { EXPECT_TRUE(has(out, "side_by_side at 640x480")) << out; }
    if (has(cmd, "bench --live")) { EXPECT_TRUE(has(out, "side_by_side at 640x480, live") && has(out, "lost results: 0")) << out; }
    if (has(cmd, "--stats")) { EXPECT_TRUE(has(out, "median_us")) << out; }
    if (has(cmd, "synth --out data/synth")) { EXPECT_TRUE(fs::exists(work / "data/synth/manifest.csv")); }
    if (has(cmd, "--html out/compare.html")) { EXPECT_TRUE(fs::exists(work / "out/compare.html")); }
    if (has(cmd, "compare out/compare/synth.jsonl")) { EXPECT_TRUE(fs::exists(work / "out/compare/again.json")); }
    if (has(cmd, "synth --video data/seq.avi")) { EXPECT_TRUE(fs::exists(work / "data/seq.avi.labels.csv")); }
    if (has(cmd, "synth --out data/hard")) { EXPECT_TRUE(fs::exists(work / "data/hard/manifest.csv")); }
    if (has(cmd, "fit-skin-hist")) { EXPECT_TRUE(fs::exists(work / "out/models/skin_hist.model")); }
    if (has(cmd, "new-plugin my_counter")) { EXPECT_TRUE(fs::exists(work / "my_counter/CMakeLists.txt")); }
    if (has(cmd, "validate pipelines/*.yaml")) { EXPECT_TRUE(has(out, ": ok (")) << out; }
  }
  std::printf("README: %zu of %zu command lines run, %zu skipped\n", ran, cmds.size(), skipped);
  if (!::testing::Test::HasFailure()) fs::remove_all(root);
}
