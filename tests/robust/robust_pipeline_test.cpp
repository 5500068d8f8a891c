// The robust pipelines end to end through `gestureflow compare` and `run`: on the sign-language digits (real data,
// person split) against the papers' pipelines, on synthetic scenes with what the papers exclude, and on video with
// the smoother and a robot.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "io_env.hpp"

using nlohmann::json;

namespace {

const std::string kCli = GF_CLI;
const std::string kSrc = GF_SOURCE_DIR;

json read_json(const std::string& path) {
  std::ifstream f(path);
  return json::parse(f);
}

const json& pipeline(const json& report, const std::string& name) {
  for (auto& p : report["pipelines"])
    if (p["name"] == name) return p;
  static const json none;
  ADD_FAILURE() << "no pipeline " << name << " in the report";
  return none;
}

const json& mcnemar(const json& report, const std::string& a, const std::string& b) {
  for (auto& m : report["mcnemar"])
    if (m["a"] == a && m["b"] == b) return m;
  static const json none;
  ADD_FAILURE() << "no McNemar pair " << a << " / " << b;
  return none;
}

}  // namespace

TEST(RobustPipelines, ValidateAndExplainTheirGoldenErrors) {
  std::string out;
  for (auto f : {"robust.yaml", "robust_turtlebot.yaml", "robust_nao.yaml"})
    EXPECT_EQ(gf::test::shell("cd " + kSrc + " && " + kCli + " validate pipelines/" + f + " 2>&1", out), 0) << out;
  // A bad param of a robust node: file, line and field, and exit 2.
  gf::test::TempDir dir("robust_bad");
  gf::test::write_bytes(dir.str("bad.yaml"),
                        "name: bad\nnodes:\n  - id: cam\n    type: SynthSource\n    params: {count: 2}\n    outputs: {FRAME: frames}\n"
                        "  - id: skin\n    type: SkinAdaptive\n    params: {adapt: always}\n    inputs: {FRAME: frames}\n"
                        "    outputs: {MASK: skin}\n");
  EXPECT_EQ(gf::test::shell(kCli + " validate " + dir.str("bad.yaml") + " 2>&1", out), 2) << out;
  EXPECT_NE(out.find("bad.yaml:9:"), std::string::npos) << out;
  EXPECT_NE(out.find("adapt"), std::string::npos) << out;
  EXPECT_NE(out.find("face_or_hand"), std::string::npos) << out;
}

TEST(RobustPipelines, DigitsPersonSplitBeatsP1AndP2) {
  if (gf::test::shared_data().empty()) GTEST_SKIP() << "../shared/data is absent (a user's clone): real-data test skipped";
  gf::test::TempDir dir("robust_digits");
  const std::string data = gf::test::shared_data();
  // With MediaPipe's landmark model fetched (tools/fetch_models.sh), the landmark variant runs beside them.
  const bool landmarks = std::filesystem::exists(kSrc + "/third_party/mediapipe-hands/hand_landmark_lite.tflite");
  if (!landmarks) std::cout << "[ SKIPPED  ] robust_landmarks: third_party/mediapipe-hands is absent (bash tools/fetch_models.sh)\n";
  std::string out;
  const int rc = gf::test::shell(
      "cd " + kSrc + " && " + kCli + " compare --dataset " + data + "/sign-language-digits/Dataset --classes 0,1,2,3,4,5 " +
          "--train-split person --retrain --grid coarse --models " + dir.str("models") + " --set rb_skin.model=" +
          dir.str("skin.model") + " --set rb_skin.fit_from=" + data + "/uci-skin/Skin_NonSkin.txt" +
          " pipelines/robust.yaml pipelines/p1_svm.yaml pipelines/p2_rules_digits.yaml" +
          (landmarks ? " pipelines/robust_landmarks.yaml" : "") + " --json " + dir.str("c.json") + " 2>&1",
      out);
  ASSERT_EQ(rc, 0) << out;
  const json r = read_json(dir.str("c.json"));
  const json& rb = pipeline(r, "robust");
  const json& p1 = pipeline(r, "p1_svm");
  const json& p2 = pipeline(r, "p2_rules_digits");
  std::cout << "digits, person split: robust " << rb["accuracy"] << ", p1_svm " << p1["accuracy"] << ", p2 " << p2["accuracy"]
            << "\n";
  EXPECT_GE(rb["accuracy"].get<double>(), 0.98);
  EXPECT_GT(rb["accuracy"].get<double>(), p1["accuracy"].get<double>());
  const json& m = mcnemar(r, "robust", "p1_svm");
  EXPECT_GT(m["only_a_correct"].get<int>(), m["only_b_correct"].get<int>());
  EXPECT_LT(m["p_value"].get<double>(), 0.01);
  // Above P2 with 95% intervals apart (macro-F1's, the interval the report gives).
  EXPECT_GT(rb["macro_f1_ci95"][0].get<double>(), p2["macro_f1_ci95"][1].get<double>());
  // P2's rule has no "0": the report says so, in the JSON and on stderr.
  const std::string warn = "p2_rules_digits never answered '0' (65 frames are '0'): check that its classifier can give that label";
  bool found = false;
  for (auto& w : r["warnings"]) found = found || w.get<std::string>() == warn;
  EXPECT_TRUE(found) << r["warnings"].dump();
  EXPECT_NE(out.find("warning: " + warn), std::string::npos);
  for (auto& w : r["warnings"]) EXPECT_EQ(w.get<std::string>().find("robust never answered"), std::string::npos) << w;
  if (landmarks) {
    const json& lm = pipeline(r, "robust_landmarks");
    std::cout << "digits, person split: robust_landmarks " << lm["accuracy"] << "\n";
    EXPECT_GE(lm["accuracy"].get<double>(), 0.98);
    const json& ml = mcnemar(r, "p1_svm", "robust_landmarks");  // the report's pairs are in the command's order
    EXPECT_LT(ml["p_value"].get<double>(), 0.01);
    EXPECT_GT(ml["only_b_correct"].get<int>(), ml["only_a_correct"].get<int>());
  }
}

TEST(RobustPipelines, SyntheticScenesWithFaceWarmCastAndSidewaysThumb) {
  // Scenes under what the papers exclude: the person's face beside the hand, a warm cast, a sideways thumb. (With
  // every extra at once the robust pipeline is only a little above P1's tip rule, 46.2 against 41.0% on 78 frames:
  // docs/robust.md.)
  // The robust skin prior is the one the pipeline ships with: learned from ../shared's UCI skin table.
  if (gf::test::shared_data().empty()) GTEST_SKIP() << "../shared/data is absent (a user's clone): the UCI skin table is needed";
  gf::test::TempDir dir("robust_synth");
  std::string out;
  ASSERT_EQ(gf::test::shell(kCli + " synth --out " + dir.str("data") +
                                " --per-class 30 --persons 10 --difficulty medium --extras face,warm,thumb --seed 21 2>&1",
                            out),
            0)
      << out;
  const int rc = gf::test::shell("cd " + kSrc + " && " + kCli + " compare --dataset " + dir.str("data/manifest.csv") +
                                     " --train-split person --retrain --grid coarse --models " + dir.str("models") +
                                     " --set rb_skin.model=" + dir.str("skin.model") + " --set rb_skin.fit_from=" +
                                     gf::test::shared_data() + "/uci-skin/Skin_NonSkin.txt" +
                                     " pipelines/robust.yaml pipelines/p1_svm.yaml pipelines/p1_tips_rule_digits.yaml" +
                                     " pipelines/p2_rules.yaml --json " + dir.str("c.json") + " 2>&1",
                                 out);
  ASSERT_EQ(rc, 0) << out;
  const json r = read_json(dir.str("c.json"));
  const double rb = pipeline(r, "robust")["accuracy"], p1 = pipeline(r, "p1_svm")["accuracy"],
               p1t = pipeline(r, "p1_tips_rule_digits")["accuracy"], p2 = pipeline(r, "p2_rules")["accuracy"];
  const double iou_rb = pipeline(r, "robust")["segmentation"]["iou"], iou_p1 = pipeline(r, "p1_svm")["segmentation"]["iou"];
  std::cout << "synthetic medium + face,warm,thumb: robust " << rb << " (IoU " << iou_rb << "), p1_svm " << p1
            << " (IoU " << iou_p1 << "), p1_tips_rule " << p1t << ", p2_rules " << p2 << "\n";
  EXPECT_GT(rb, p1);
  EXPECT_GT(rb, p1t);
  EXPECT_GT(rb, p2);
  EXPECT_GT(iou_rb, iou_p1);
}

namespace {
// The commands a run's log shows as executed (`turtlebot: t ... s: CMD (...)`) or accepted (`policy: accepted G -> CMD`).
std::vector<std::string> logged(const std::string& log, const std::string& marker, char end) {  // up to `end`
  std::vector<std::string> out;
  for (std::size_t at = log.find(marker); at != std::string::npos; at = log.find(marker, at + 1)) {
    const std::size_t from = at + marker.size();
    out.push_back(log.substr(from, log.find(end, from) - from));
  }
  return out;
}
}  // namespace

TEST(RobustPipelines, SmoothedGesturesDriveTheRobotsThroughTheirScripts) {
  // The SVM trained on rendered scenes as robust_turtlebot.yaml says, then both robot pipelines on their scripted
  // person (a sideways thumb in "1", a cluttered room). The coarse grid (30 points, 57 s here) instead of the full
  // one (110 points, 142 s; both gave the same commands, and 79.7 / 80.7% on the held-out persons): the same
  // trainer, whose full grid p1_classifier_test's SVM tests run.
  if (gf::test::shared_data().empty()) GTEST_SKIP() << "../shared/data is absent (a user's clone): the UCI skin table is needed";
  gf::test::TempDir dir("robust_robots");
  std::string out;
  ASSERT_EQ(gf::test::shell(kCli + " synth --out " + dir.str("data") +
                                " --per-class 150 --persons 24 --difficulty medium --extras face,thumb --seed 1 2>&1",
                            out),
            0)
      << out;
  const std::string sets = " --set rb_skin.model=" + dir.str("skin.model") + " --set rb_skin.fit_from=" +
                           gf::test::shared_data() + "/uci-skin/Skin_NonSkin.txt --set rb_svm.model=" + dir.str("robust.model");
  ASSERT_EQ(gf::test::shell("cd " + kSrc + " && " + kCli + " train pipelines/robust_turtlebot.yaml --source dataset:" +
                                dir.str("data/manifest.csv") + " --split person --grid coarse" + sets + " 2>&1",
                            out),
            0)
      << out;
  ASSERT_EQ(gf::test::shell("cd " + kSrc + " && " + kCli + " run pipelines/robust_turtlebot.yaml" + sets +
                                " --set robot.trajectory=" + dir.str("t.png") + " --set overlay.path=" + dir.str("o.avi") +
                                " --set results.path=" + dir.str("r.jsonl") + " 2>&1",
                            out),
            0)
      << out;
  // The script 1:4,3:2,1:3,4:2,2:2,5:2 is forward, turn left, forward, turn right, backward, stop: those, in order,
  // and nothing else; the policy's watchdog may stop the robot between two of them (no stable gesture for 1.5 s
  // while the hand changes), which is its safety rule, not a recognised command.
  std::vector<std::string> moves;
  int watchdog = 0;
  for (auto& m : logged(out, "turtlebot: t ", ')')) {
    if (m.find("(watchdog") != std::string::npos) {
      ++watchdog;
      continue;
    }
    const std::size_t from = m.find(": ") + 2;
    moves.push_back(m.substr(from, m.find(" (") - from));
  }
  EXPECT_EQ(moves, (std::vector<std::string>{"forward", "turn_left", "forward", "turn_right", "backward", "stop"})) << out;
  EXPECT_LE(watchdog, 2) << out;
  std::cout << "robust_turtlebot: " << moves.size() << " scripted commands, " << watchdog << " watchdog stops\n";

  ASSERT_EQ(gf::test::shell("cd " + kSrc + " && " + kCli + " run pipelines/robust_nao.yaml" + sets + " --set overlay.path=" +
                                dir.str("n.avi") + " --set results.path=" + dir.str("n.jsonl") + " 2>&1",
                            out),
            0)
      << out;
  // 1:4,2:4,3:4,0:4,2:4,5:4 with P1's rules: walk, left, right, sit; the "2" after sitting is blocked; stand. P1's
  // rules act on a single frame (no vote), and the fist of "0" is read as "1" for a moment as it forms: one extra
  // walk before sitting is the known error (docs/robust.md); anything more, or out of order, fails.
  std::vector<std::string> cmds;
  for (auto& c : logged(out, "policy: accepted ", '(')) cmds.push_back(c.substr(c.find("-> ") + 3, c.size() - c.find("-> ") - 4));
  const std::vector<std::string> script{"forward", "turn_left", "turn_right", "sit_down", "stand_up"};
  std::vector<std::string> without_extra = cmds;
  if (cmds.size() == script.size() + 1 && cmds[3] == "forward") without_extra.erase(without_extra.begin() + 3);
  EXPECT_EQ(without_extra, script) << out;
  std::cout << "robust_nao accepted:";
  for (auto& c : cmds) std::cout << " " << c;
  std::cout << "\n";
  EXPECT_NE(out.find("policy: suppressed gesture 2 -> blocked: after sit_down only stand_up"), std::string::npos) << out;
}
