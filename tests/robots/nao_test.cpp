// The simulated NAO (robots/nao): the model file, the leg IK against forward kinematics, the preview controller
// against its reference, then the robot in physics with the figures the NAO issue asks for (standing drift, a
// 16-step walk, n-step walks counted from foot contacts, turns, sit and stand, preemption, falls, a short
// robustness sweep), the renderer, and pipelines/p1_nao.yaml end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "io_env.hpp"
#include "nao_sweep.hpp"
#include "nao_view.hpp"

using namespace gf::robots;
using namespace gf::robots::nao;

namespace {

constexpr double kDeg = M_PI / 180;
const std::string kSrc = GF_SOURCE_DIR;
const std::string kCli = GF_CLI;

double turned(const MotionRecord& r) { return std::remainder(r.heading1 - r.heading0, 2 * M_PI); }

// Runs one motion from standing and returns its record (after it settled).
MotionRecord run_motion(const std::string& motion, int steps = 0, const SimParams& sp = {}) {
  NaoRobot robot(builtin_model(), sp);
  robot.advance_to(0.5);
  EXPECT_TRUE(robot.request(motion, steps));
  EXPECT_TRUE(robot.settle(40)) << motion << " did not finish";
  robot.advance_to(robot.time() + 0.5);
  EXPECT_FALSE(robot.status().fallen) << motion << ": " << robot.status().fall_reason;
  return robot.records().back();
}

}  // namespace

TEST(NaoModel, BuiltInModelHasTheDocumentedFigures) {
  const Model& m = builtin_model();
  EXPECT_EQ(m.links.size(), 27u);  // the torso and 26 revolute joints
  EXPECT_NEAR(m.total_mass(), 5.3054, 1e-4);
  int colliding = 0;
  for (std::size_t i = 1; i < m.links.size(); ++i) {
    const Link& l = m.links[i];
    EXPECT_GT(l.effort, 0) << l.joint;
    EXPECT_GT(l.inertia[0] * l.inertia[1] * l.inertia[2], 0) << l.name;
    colliding += l.shape.collide ? 1 : 0;
  }
  EXPECT_GE(colliding, 14);
  // HipYawPitch left and right are one motor.
  const int l = m.joint_index("LHipYawPitch"), r = m.joint_index("RHipYawPitch");
  ASSERT_GT(l, 0);
  ASSERT_GT(r, 0);
  EXPECT_EQ(m.links[static_cast<std::size_t>(l)].motor, "HipYawPitch");
  EXPECT_EQ(m.links[static_cast<std::size_t>(r)].motor, "HipYawPitch");
  EXPECT_DOUBLE_EQ(m.links[static_cast<std::size_t>(m.joint_index("LKneePitch"))].hi, 2.1126);
  EXPECT_DOUBLE_EQ(m.links[static_cast<std::size_t>(m.joint_index("LAnklePitch"))].origin[2], -0.1029);
  // The stance: torso origin about 0.31 m above the soles, centre of mass about 0.26 m.
  NaoSim sim(m);
  EXPECT_NEAR(sim.base_pose().p[2], 0.306, 0.01);
  EXPECT_NEAR(sim.centre_of_mass()[2], 0.26, 0.015);
}

TEST(NaoModel, ErrorsNameFileLineAndField) {
  const std::string bad = "name: x\nlinks:\n  - {name: torso, mass: heavy, shape: {sphere: 0.1}}\n";
  try {
    parse_model(bad, "bad.yaml");
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_STREQ(e.what(), "bad.yaml:3:25: links[0].mass: expected a number, got 'heavy'");
  }
  const std::string orphan =
      "links:\n  - {name: torso, mass: 1, shape: {sphere: 0.1}}\n"
      "  - {name: arm, parent: body, mass: 1, shape: {sphere: 0.1}, joint: {name: j, at: [0, 0, 0], axis: [0, 0, 1], limits: [-1, 1], effort: 1, velocity: 1}}\n";
  try {
    parse_model(orphan, "orphan.yaml");
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("orphan.yaml:3:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("links[1].parent: unknown link 'body'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_model("/nonexistent/nao.yaml"), ModelError);
  // Keyframe motions and the seat name what exists.
  const std::string base = "links:\n  - {name: torso, mass: 1, shape: {sphere: 0.1}}\npostures:\n  rest: {}\n";
  const Model ok = parse_model(base + "keyframes:\n  sit_down: [[rest, 1.5]]\nseat: [torso]\n", "ok.yaml");
  ASSERT_EQ(ok.keyframes.at("sit_down").size(), 1u);
  EXPECT_EQ(ok.keyframes.at("sit_down")[0].first, "rest");
  EXPECT_EQ(ok.seat, std::vector<std::string>{"torso"});
  try {
    parse_model(base + "keyframes:\n  sit_down: [[nap, 1.5]]\n", "k.yaml");
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_STREQ(e.what(), "k.yaml:6:15: keyframes.sit_down: unknown posture 'nap'");
  }
  try {
    parse_model(base + "seat: [chair]\n", "s.yaml");
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_STREQ(e.what(), "s.yaml:5:8: seat: unknown link 'chair'");
  }
  // The built-in motions.
  const Model& m = builtin_model();
  EXPECT_EQ(m.keyframes.at("sit_down").back().first, "sit");
  EXPECT_EQ(m.keyframes.at("stand_up").back().first, "stand");
  EXPECT_TRUE(m.seat.empty());
}

TEST(NaoGait, LegInverseKinematicsInvertsForwardKinematics) {
  const Model& m = builtin_model();
  cv::RNG rng(7);
  for (const bool left : {true, false}) {
    const LegChain leg = LegChain::of(m, left);
    const double lo[6] = {-0.5, -0.3, -1.0, 0.2, -0.9, -0.3}, hi[6] = {0.3, 0.3, 0.3, 1.8, 0.5, 0.3};
    for (int k = 0; k < 500; ++k) {
      std::vector<double> q(m.links.size(), 0.0);
      for (int j = 0; j < 6; ++j) q[static_cast<std::size_t>(leg.links[j])] = rng.uniform(lo[j], hi[j]);
      const Pose3 ankle = forward_kinematics(m, q)[static_cast<std::size_t>(leg.links[5])];
      double sol[6];
      ASSERT_TRUE(leg.solve(ankle, sol));
      for (int j = 0; j < 6; ++j) EXPECT_NEAR(sol[j], q[static_cast<std::size_t>(leg.links[j])], 1e-9) << "joint " << j;
    }
  }
}

TEST(NaoGait, PreviewControlTracksTheZmpReference) {
  // A ZMP reference that steps sideways by 5 cm at t = 1 s: the pendulum's ZMP follows it and settles there,
  // starting to move before the step (the preview), with the centre of mass converging to the new ZMP.
  const PreviewController pc(0.01, 0.26);
  PreviewController::State s;
  auto ref = [](double t) { return t < 1.0 ? 0.0 : 0.05; };
  double moved_before = 0, worst_after = 0;
  for (int k = 0; k < 400; ++k) {
    const double t = k * 0.01;
    pc.step(s, [&](int j) { return ref(t + j * 0.01); });
    if (t < 0.99) moved_before = std::max(moved_before, std::abs(s.c));
    if (t > 2.0) worst_after = std::max(worst_after, std::abs(s.zmp(0.26) - 0.05));
  }
  EXPECT_GT(moved_before, 0.005);  // it anticipates
  EXPECT_LT(worst_after, 0.001);
  EXPECT_NEAR(s.c, 0.05, 0.001);
}

TEST(NaoSimulation, StandsSixtySecondsWithLessThanOneCentimetreDrift) {
  NaoSim sim(builtin_model());
  const Vec3 c0 = sim.centre_of_mass();
  double worst_tilt = 0;
  for (int i = 0; i < 60 * 500; ++i) {
    sim.step();
    worst_tilt = std::max(worst_tilt, sim.tilt());
  }
  const Vec3 c = sim.centre_of_mass();
  EXPECT_LT(std::hypot(c[0] - c0[0], c[1] - c0[1]), 0.01);
  EXPECT_LT(worst_tilt, 1 * kDeg);
  EXPECT_NEAR(sim.time(), 60, 1e-6);
  std::printf("stand 60 s: centre of mass drift %.4f m, worst tilt %.3f deg\n", std::hypot(c[0] - c0[0], c[1] - c0[1]), worst_tilt / kDeg);
}

TEST(NaoMotion, WalksSixteenStepsStraight) {
  const MotionRecord r = run_motion("walk_forward", 16);
  const double dist = std::hypot(r.x1 - r.x0, r.y1 - r.y0);
  EXPECT_GE(dist, 0.60);
  EXPECT_LE(std::abs(r.y1 - r.y0), 0.10 * dist);
  EXPECT_LE(std::abs(turned(r)), 5 * kDeg);
  EXPECT_EQ(r.steps_taken, 16);
  EXPECT_FALSE(r.fell);
  std::printf("walk_forward(16): %d steps, %.3f m, lateral %.3f m, heading %.2f deg, %.1f s\n", r.steps_taken, dist, r.y1 - r.y0,
              turned(r) / kDeg, r.t_end - r.t_start);
}

TEST(NaoMotion, WalkOfNStepsTakesNStepsCountedFromContacts) {
  for (int n : {1, 2, 5, 9}) {
    const MotionRecord r = run_motion("walk_forward", n);
    EXPECT_EQ(r.steps_taken, n) << "walk_forward(" << n << ")";
  }
  const MotionRecord b = run_motion("walk_backward", 4);
  EXPECT_EQ(b.steps_taken, 4);
  EXPECT_LT(b.x1 - b.x0, -0.05);
}

TEST(NaoMotion, TurnsByStepping) {
  const MotionRecord l = run_motion("turn_left");
  EXPECT_NEAR(turned(l), 90 * kDeg, 5 * kDeg);
  EXPECT_LE(std::hypot(l.x1 - l.x0, l.y1 - l.y0), 0.05);
  const MotionRecord r = run_motion("turn_right");
  EXPECT_NEAR(turned(r), -90 * kDeg, 5 * kDeg);
  EXPECT_LE(std::hypot(r.x1 - r.x0, r.y1 - r.y0), 0.05);
  const MotionRecord b = run_motion("turn_back");
  EXPECT_NEAR(std::abs(turned(b)), 180 * kDeg, 8 * kDeg);
  EXPECT_LE(std::hypot(b.x1 - b.x0, b.y1 - b.y0), 0.05);
  for (const MotionRecord* m : {&l, &r, &b})
    std::printf("%s: %.1f deg in %d steps, position drift %.3f m\n", m->motion.c_str(), turned(*m) / kDeg, m->steps_taken,
                std::hypot(m->x1 - m->x0, m->y1 - m->y0));
}

TEST(NaoMotion, SitsDownAndStandsUpAndOnlyStandsUpWhenSitting) {
  NaoRobot robot(builtin_model());
  robot.advance_to(0.5);
  ASSERT_TRUE(robot.request("sit_down"));
  ASSERT_TRUE(robot.settle(20));
  EXPECT_EQ(robot.status().phase, "sitting");
  EXPECT_LT(robot.status().z, 0.25);  // crouched
  std::string why;
  EXPECT_FALSE(robot.request("walk_forward", 3, &why));
  EXPECT_EQ(why, "sitting: only stand_up is accepted");
  robot.advance_to(robot.time() + 5);  // rests
  EXPECT_FALSE(robot.status().fallen);
  ASSERT_TRUE(robot.request("stand_up"));
  ASSERT_TRUE(robot.settle(20));
  robot.advance_to(robot.time() + 1);
  const NaoStatus s = robot.status();
  EXPECT_FALSE(s.fallen) << s.fall_reason;
  EXPECT_EQ(s.phase, "standing");
  EXPECT_NEAR(s.z, 0.306, 0.01);
  EXPECT_LT(s.tilt, 2 * kDeg);
  EXPECT_FALSE(robot.request("stand_up", 0, &why));
  EXPECT_EQ(why, "already standing");
}

TEST(NaoMotion, ANewCommandEndsTheWalkAtItsNextSafePhase) {
  NaoRobot robot(builtin_model());
  robot.advance_to(0.5);
  ASSERT_TRUE(robot.request("walk_forward", 16));
  robot.advance_to(3.0);
  ASSERT_TRUE(robot.request("turn_left"));
  EXPECT_EQ(robot.status().phase, "stopping");
  ASSERT_TRUE(robot.settle(30));
  robot.advance_to(robot.time() + 0.5);
  ASSERT_EQ(robot.records().size(), 2u);
  const MotionRecord& walk = robot.records()[0];
  EXPECT_TRUE(walk.preempted);
  EXPECT_GT(walk.steps_taken, 3);
  EXPECT_LT(walk.steps_taken, 12);
  EXPECT_GE(robot.records()[1].t_start, walk.t_end);
  EXPECT_NEAR(turned(robot.records()[1]), 90 * kDeg, 5 * kDeg);
  EXPECT_FALSE(robot.status().fallen);
}

TEST(NaoMotion, DetectsAFallAndIgnoresMotionsUntilReset) {
  NaoRobot robot(builtin_model());
  robot.advance_to(0.5);
  robot.sim().push(Vec3(2.5, 0, 0));  // a hard shove forward
  robot.advance_to(3.0);
  const NaoStatus s = robot.status();
  ASSERT_TRUE(s.fallen);
  EXPECT_FALSE(s.fall_reason.empty());
  std::string why;
  EXPECT_FALSE(robot.request("walk_forward", 2, &why));
  EXPECT_EQ(why.rfind("fallen (", 0), 0u) << why;
  robot.reset();
  robot.advance_to(robot.time() + 1);
  EXPECT_FALSE(robot.status().fallen);
  EXPECT_TRUE(robot.request("walk_forward", 2));
}

// A NaN shove mid-walk: the physics state goes non-finite. Not a pose any fall check would see (NaN compares false):
// the simulation is marked diverged, stops stepping (its clock still follows), and the robot is fallen with that reason.
TEST(NaoMotion, ADivergedSimulationIsDetectedAndTheRobotMarkedFallen) {
  NaoRobot robot(builtin_model());
  robot.advance_to(0.5);
  ASSERT_TRUE(robot.request("walk_forward", 4));
  robot.advance_to(1.5);
  ASSERT_FALSE(robot.sim().diverged());
  robot.sim().push(Vec3(std::nan(""), 0, 0));
  robot.advance_to(2.0);
  EXPECT_TRUE(robot.sim().diverged());
  EXPECT_NEAR(robot.time(), 2.0, 1e-6) << "its clock still follows";
  const NaoStatus s = robot.status();
  EXPECT_TRUE(s.fallen);
  EXPECT_EQ(s.fall_reason, "the simulation diverged (a non-finite pose or velocity)");
  ASSERT_FALSE(robot.records().empty());
  EXPECT_TRUE(robot.records().back().fell);
  EXPECT_FALSE(robot.request("walk_forward", 2));
  robot.reset();
  robot.advance_to(robot.time() + 1);
  EXPECT_FALSE(robot.sim().diverged()) << "a reset builds it afresh";
  EXPECT_FALSE(robot.status().fallen);
}

TEST(NaoMotion, ShortSweepOfRandomSequencesWithPreemptionNeverFalls) {
  // The full sweep (100 + 100 sequences) is `gestureflow nao-sweep`; its figures are in docs/nao.md.
  for (const bool perturb : {false, true}) {
    SweepOptions o;
    o.sequences = 3;
    o.perturb = perturb;
    o.seed = 11;
    const SweepReport rep = run_sweep(builtin_model(), o);
    ASSERT_EQ(rep.runs.size(), 3u);
    int preempted = 0;
    for (const auto& r : rep.runs) {
      preempted += r.preempted;
      EXPECT_FALSE(r.fell) << (perturb ? "perturbed" : "nominal") << " sequence " << r.index << ": " << r.fall_reason;
    }
    EXPECT_GT(preempted, 3);  // the sequences really cut motions short
  }
}

TEST(NaoView, RendersTheRobotAndAFootprintPlot) {
  NaoRobot robot(builtin_model());
  robot.advance_to(0.5);
  robot.request("walk_forward", 4);
  robot.settle(20);
  cv::Mat img = render_frame(robot, {320, 240}, follow_camera(robot.status()));
  ASSERT_EQ(img.size(), cv::Size(320, 240));
  // The robot's white shell is in the middle of the picture, the sky (light blue-grey) at the top.
  cv::Mat centre = img(cv::Rect(140, 90, 40, 80));
  cv::Mat white;
  cv::inRange(centre, cv::Scalar(150, 150, 150), cv::Scalar(255, 255, 255), white);
  EXPECT_GT(cv::countNonZero(white), 200);
  const cv::Vec3b sky = img.at<cv::Vec3b>(120, 2);
  const cv::Vec3b ground = img.at<cv::Vec3b>(235, 2);
  EXPECT_NE(sky, ground);
  gf::test::TempDir dir("nao");
  ASSERT_TRUE(write_footprint_plot(dir.str("f.png"), robot, "test"));
  EXPECT_GT(std::filesystem::file_size(dir.str("f.png")), 5000u);
  EXPECT_EQ(robot.touchdowns().size(), 4u);
  EXPECT_FALSE(write_footprint_plot("/nonexistent/dir/f.png", robot, "test"));
}

TEST(NaoView, TheFootprintPlotShowsTheCommandedPathAndALegend) {
  NaoRobot robot(builtin_model());
  robot.advance_to(0.5);
  robot.request("walk_forward", 4);
  robot.settle(20);
  robot.request("turn_left");
  robot.settle(20);
  robot.request("walk_forward", 2);
  robot.settle(20);
  // The ideal robot: 4 steps = 3 x 0.05 m ahead (the 4th closes the stance), a quarter turn left, 2 steps = 0.05 m
  // along +y.
  const auto ideal = commanded_poses(robot);
  ASSERT_EQ(ideal.size(), 4u);
  EXPECT_EQ(ideal[0].command, -1);
  EXPECT_NEAR(ideal[1].x - ideal[0].x, 0.15, 1e-6);
  EXPECT_NEAR(ideal[2].heading - ideal[0].heading, M_PI / 2, 1e-9);
  EXPECT_NEAR(ideal[3].x - ideal[0].x, 0.15, 1e-3);
  EXPECT_NEAR(ideal[3].y - ideal[0].y, 0.05, 1e-3);
  EXPECT_EQ(ideal[3].command, 3);
  // The real one got near it.
  const auto s = robot.status();
  std::printf("commanded end (%.3f, %.3f), simulated (%.3f, %.3f) m\n", ideal[3].x, ideal[3].y, s.x, s.y);
  EXPECT_NEAR(s.x, ideal[3].x, 0.03);
  EXPECT_NEAR(s.y, ideal[3].y, 0.03);
  gf::test::TempDir dir("nao_plot");
  ASSERT_TRUE(write_footprint_plot(dir.str("f.png"), robot, "test"));
  const cv::Mat img = cv::imread(dir.str("f.png"));
  ASSERT_EQ(img.size(), cv::Size(900, 900));
  // The commanded path's grey dashes and the legend's white box with its border at the top right.
  cv::Mat grey;
  cv::inRange(img, cv::Scalar(145, 145, 145), cv::Scalar(155, 155, 155), grey);
  EXPECT_GT(cv::countNonZero(grey), 100);
  EXPECT_EQ(img.at<cv::Vec3b>(78, 522), cv::Vec3b(180, 180, 180));  // the legend box's top-left corner
}

TEST(NaoPipeline, P1NaoRunsItsScriptExactlyAndNeverFalls) {
  gf::test::TempDir dir("nao");
  std::string out;
  const int rc = gf::test::shell("cd " + kSrc + " && " + kCli + " run pipelines/p1_nao.yaml --set robot.footprints=" +
                                     dir.str("footprints.png") + " --robot-video " + dir.str("robot.avi") +
                                     " --set overlay.path=" + dir.str("overlay.avi") + " --set results.path=" +
                                     dir.str("results.jsonl") + " 2>&1",
                                 out);
  ASSERT_EQ(rc, 0) << out;
  // The NAO executed exactly the scripted commands, in order.
  std::vector<std::string> executed;
  const std::regex done(R"(nao: (\w+) at [0-9.]+ s -> [0-9.]+ s: (\d+) steps)");
  for (auto it = std::sregex_iterator(out.begin(), out.end(), done); it != std::sregex_iterator(); ++it) executed.push_back((*it)[1]);
  EXPECT_EQ(executed, (std::vector<std::string>{"walk_forward", "turn_left", "turn_back", "sit_down", "stand_up"})) << out;
  // P1's rules are visible in the log: the refractory time, the step cap, sit -> only stand.
  EXPECT_NE(out.find("policy: suppressed gesture 3 -> refractory"), std::string::npos) << out;
  EXPECT_NE(out.find("walk_forward at 0.14 s"), std::string::npos) << out;
  EXPECT_NE(out.find("16 steps of 16 planned"), std::string::npos) << out;
  EXPECT_NE(out.find("policy: suppressed gesture 2 -> blocked: after sit_down only stand_up"), std::string::npos) << out;
  EXPECT_NE(out.find("cut short by the next command"), std::string::npos) << out;
  EXPECT_EQ(out.find("FELL"), std::string::npos) << out;
  EXPECT_EQ(out.find("FALLEN"), std::string::npos) << out;
  EXPECT_NE(out.find(", standing\n"), std::string::npos) << out;
  // The robot video: about 25 frames per simulated second.
  cv::VideoCapture cap(dir.str("robot.avi"));
  ASSERT_TRUE(cap.isOpened());
  int frames = 0;
  cv::Mat f;
  while (cap.read(f)) ++frames;
  EXPECT_GT(frames, 25 * 30);
  EXPECT_TRUE(std::filesystem::exists(dir.str("footprints.png")));
  // The overlay has the robot beside it (NaoBullet's VIEW on OverlayWriter's SIDE): 640 + 480 x 480/360 wide.
  cv::VideoCapture ov(dir.str("overlay.avi"));
  ASSERT_TRUE(ov.isOpened());
  ASSERT_TRUE(ov.read(f));
  EXPECT_EQ(f.size(), cv::Size(1280, 480));
}

TEST(NaoPipeline, RobotVideoNeedsARobotBackend) {
  std::string out;
  const int rc = gf::test::shell("cd " + kSrc + " && " + kCli + " run pipelines/p2_rules.yaml --robot-video /tmp/x.avi 2>&1", out);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("error: --robot-video: no node in pipelines/p2_rules.yaml takes a robot video"), std::string::npos) << out;
}

TEST(NaoSweepCli, RunsAsAnExternalCommandOfGestureflow) {
  std::string out;
  ASSERT_EQ(gf::test::shell(kCli + " --help 2>&1", out), 0) << out;
  EXPECT_NE(out.find("External commands:\n  nao-sweep"), std::string::npos) << out;
  ASSERT_EQ(gf::test::shell(kCli + " nao-sweep --help 2>&1", out), 0) << out;
  EXPECT_NE(out.find("the NAO robustness sweep"), std::string::npos) << out;
  gf::test::TempDir dir("nao_sweep");
  ASSERT_EQ(gf::test::shell(kCli + " nao-sweep --sequences 1 --commands 2 --mode nominal -q --out " + dir.str("s.json") + " 2>&1", out), 0)
      << out;
  EXPECT_NE(out.find("nominal: 1 sequences x 2 commands: 0 falls"), std::string::npos) << out;
  const std::string json = gf::test::read_file(dir.str("s.json"));
  EXPECT_NE(json.find("\"nominal\""), std::string::npos);
  EXPECT_NE(json.find("\"commands\""), std::string::npos);
  EXPECT_EQ(gf::test::shell(kCli + " nao-sweep --mode sideways 2>&1", out), 2) << out;
}

// The project's model against the reference URDF beside the repository (read in place; skipped without it):
// every joint both have agrees on its limits and its offset from the parent joint, every link both name on its
// mass. Centres of mass and inertias are the model's own estimates (uniform colliders): their differences are
// printed, not asserted.
TEST(NaoModel, AgreesWithTheReferenceUrdf) {
  const std::string shared = gf::test::shared_data();
  const std::string urdf_path = shared.empty() ? "" : (std::filesystem::path(shared).parent_path() / "robots/nao/nao_v50.urdf").string();
  if (urdf_path.empty() || !std::filesystem::exists(urdf_path)) GTEST_SKIP() << "../shared/robots/nao/nao_v50.urdf not found: skipped";
  const std::string urdf = gf::test::read_file(urdf_path);
  const Model& m = builtin_model();
  int joints = 0, links = 0;
  const std::regex joint_re(R"re(<joint name="(\w+)" type="revolute">([\s\S]*?)</joint>)re");
  const std::regex origin_re(R"re(<origin rpy="[^"]*" xyz="([-0-9.e]+) ([-0-9.e]+) ([-0-9.e]+)"/>)re");
  const std::regex limit_re(R"re(<limit effort="([-0-9.e]+)" lower="([-0-9.e]+)" upper="([-0-9.e]+)" velocity="([-0-9.e]+)"/>)re");
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), joint_re); it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[1], body = (*it)[2];
    const int i = m.joint_index(name);
    if (i < 0) continue;
    const Link& l = m.links[static_cast<std::size_t>(i)];
    std::smatch o, lim;
    ASSERT_TRUE(std::regex_search(body, o, origin_re)) << name;
    ASSERT_TRUE(std::regex_search(body, lim, limit_re)) << name;
    ++joints;
    EXPECT_NEAR(l.lo, std::stod(lim[2]), 2e-3) << name;
    EXPECT_NEAR(l.hi, std::stod(lim[3]), 2e-3) << name;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(l.origin[k], std::stod(o[k + 1]), 0.016) << name << " offset " << k;
    if (name.find("Hip") != std::string::npos || name.find("Knee") != std::string::npos || name.find("Ankle") != std::string::npos) {
      EXPECT_NEAR(l.effort, std::stod(lim[1]), 0.35) << name;
      EXPECT_NEAR(l.velocity, std::stod(lim[4]), 0.05) << name;
    }
  }
  const std::regex link_re(
      R"re(<link name="(\w+)">\s*<inertial>\s*<mass value="([-0-9.e]+)"/>\s*<inertia[^>]*/>\s*<origin rpy="[^"]*" xyz="([-0-9.e]+) ([-0-9.e]+) ([-0-9.e]+)"/>)re");
  double worst_com = 0;
  std::string worst_link;
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), link_re); it != std::sregex_iterator(); ++it) {
    const int i = m.link_index((*it)[1]);
    if (i < 0) continue;
    ++links;
    const Link& l = m.links[static_cast<std::size_t>(i)];
    EXPECT_NEAR(l.mass, std::stod((*it)[2]), 1e-4) << l.name;
    const double d = cv::norm(l.shape.at - Vec3(std::stod((*it)[3]), std::stod((*it)[4]), std::stod((*it)[5])));
    if (d > worst_com) worst_com = d, worst_link = l.name;
  }
  EXPECT_GE(joints, 20);
  EXPECT_GE(links, 15);
  std::printf("reference URDF: %d joints and %d links compared; centre of mass estimates differ by up to %.3f m (%s)\n", joints, links,
              worst_com, worst_link.c_str());
}
