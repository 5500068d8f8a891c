// pipelines/side_by_side.yaml, the README's main job, end to end: both robots execute the commands its script
// says, one video shows both overlays and both robots, and the run ends by listing its files, accuracies and summary.
// Also pipelines/p2_turtlebot.yaml: the TurtleBot executes exactly the script of its synthetic person.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include <opencv2/videoio.hpp>

#include "io_env.hpp"

namespace {

const std::string kSrc = GF_SOURCE_DIR;
const std::string kCli = GF_CLI;

std::vector<std::string> matches(const std::string& text, const std::string& pattern) {
  std::vector<std::string> out;
  const std::regex re(pattern);
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

}  // namespace

TEST(SideBySide, BothRobotsDoWhatTheScriptedGesturesSay) {
  gf::test::TempDir dir("side_by_side");
  const std::string sets = " --set nao.footprints=" + dir.str("nao_footprints.png") +
                           " --set turtlebot.trajectory=" + dir.str("turtlebot_trajectory.png") +
                           " --set video.path=" + dir.str("video.mp4") + " --set p1_results.path=" +
                           dir.str("p1_results.jsonl") + " --set p2_results.path=" + dir.str("p2_results.jsonl");
  std::string out;
  const int rc = gf::test::shell("cd " + kSrc + " && " + kCli + " run pipelines/side_by_side.yaml" + sets + " 2>&1", out);
  ASSERT_EQ(rc, 0) << out;
  // P1 -> NAO: every P1 gesture once, each motion completed (none cut short), and no fall.
  EXPECT_EQ(matches(out, R"(nao: (\w+) at [0-9.]+ s -> [0-9.]+ s:)"),
            (std::vector<std::string>{"walk_forward", "turn_right", "turn_left", "turn_back", "sit_down", "stand_up"}))
      << out;
  EXPECT_NE(out.find("16 steps of 16 planned"), std::string::npos) << out;
  EXPECT_EQ(out.find("cut short"), std::string::npos) << out;
  EXPECT_EQ(out.find("FELL"), std::string::npos) << out;
  EXPECT_NE(out.find(", standing\n"), std::string::npos) << out;
  // P2 -> TurtleBot: forward, turn left, backward, turn right, and the open hand stops it at the end. The fist (P1's
  // sit, not a P2 gesture) is read by P2 as published from its knuckles as 2 or 3 (backward / turn left): a documented
  // limit, so between turn_right and the final stop only those two may appear.
  const auto tb = matches(out, R"(turtlebot: t [0-9.]+ s: (\w+) \()");
  ASSERT_GE(tb.size(), 5u) << out;
  EXPECT_EQ(std::vector<std::string>(tb.begin(), tb.begin() + 4),
            (std::vector<std::string>{"forward", "turn_left", "backward", "turn_right"}))
      << out;
  EXPECT_EQ(tb.back(), "stop") << out;
  for (std::size_t i = 4; i + 1 < tb.size(); ++i) EXPECT_TRUE(tb[i] == "turn_left" || tb[i] == "backward") << tb[i];
  // One video with both overlays and both robots: 2 rows of (640 + 640) scaled to 960 wide, one frame per input frame.
  cv::VideoCapture cap(dir.str("video.mp4"));
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_WIDTH), 960);
  EXPECT_GT(cap.get(cv::CAP_PROP_FRAME_HEIGHT), 720);
  int frames = 0;
  cv::Mat f;
  while (cap.read(f)) ++frames;
  EXPECT_EQ(frames, 43 * 30);
  // The end of the run: every file with its size, both accuracies, the summary beside them.
  for (const char* name : {"video.mp4", "nao_footprints.png", "turtlebot_trajectory.png", "p1_results.jsonl", "p2_results.jsonl"}) {
    EXPECT_NE(out.find(dir.str(name)), std::string::npos) << name << "\n" << out;
    EXPECT_TRUE(std::filesystem::exists(dir.str(name))) << name;
  }
  EXPECT_NE(out.find("accuracy on labeled frames"), std::string::npos) << out;
  EXPECT_EQ(matches(out, R"(\n  (p[12]): [0-9.]+% \()"), (std::vector<std::string>{"p1", "p2"})) << out;
  EXPECT_NE(out.find("summary: " + dir.str("summary.md")), std::string::npos) << out;
  std::ifstream md(dir.str("summary.md"));
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("| p1 | "), std::string::npos) << text;
  EXPECT_NE(text.find("video.mp4"), std::string::npos) << text;
}

// pipelines/p2_turtlebot.yaml as written: its synthetic person's script (1 forward, 3 turn left, 1 forward, 4 turn
// right, 2 backward, 5 stop) is what the TurtleBot executes, in that order and nothing else.
TEST(P2Turtlebot, TheRobotDrivesItsScript) {
  gf::test::TempDir dir("p2_turtlebot");
  std::string out;
  const int rc = gf::test::shell("cd " + kSrc + " && " + kCli + " run pipelines/p2_turtlebot.yaml --set robot.trajectory=" +
                                     dir.str("t.png") + " --set overlay.path=" + dir.str("o.avi") + " --set results.path=" +
                                     dir.str("r.jsonl") + " 2>&1",
                                 out);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_EQ(matches(out, R"(turtlebot: t [0-9.]+ s: (\w+) \()"),
            (std::vector<std::string>{"forward", "turn_left", "forward", "turn_right", "backward", "stop"}))
      << out;
  EXPECT_NE(out.find("p2_turtlebot: 100.0% (450 of 450 labeled frames"), std::string::npos) << out;
}
