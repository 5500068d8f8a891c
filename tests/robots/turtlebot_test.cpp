// TurtlebotBullet's simulation: every expected figure is what the velocity smoother's acceleration-limited
// profile predicts for the command, computed here; then the node in a graph driven by CommandPolicy.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "diff_drive_sim.hpp"
#include "gf/graph.hpp"
#include "io_env.hpp"

using namespace gf;
using namespace gf::robots;

namespace {

constexpr double kDeg = M_PI / 180;

// Distance (or angle) covered by a trapezoidal profile: ramp to `speed` at `accel`, hold the command for `hold`
// seconds from t = 0, then brake at `brake`. Integrated in small steps like the smoother does.
double profile(double speed, double accel, double brake, double hold, double timeout = 1e9) {
  const double dt = 1e-4;
  double v = 0, s = 0;
  const double cut = std::min(hold, timeout);
  for (double t = 0; t < cut + speed / brake + 1; t += dt) {
    const double target = t < cut ? speed : 0;
    v = target > v ? std::min(target, v + accel * dt) : std::max(target, v - brake * dt);
    s += v * dt;
  }
  return s;
}

// Holds (v, w) with a fresh command every 50 ms for `hold` s, then commands a stop and lets it settle.
void drive(DiffDriveSim& sim, double v, double w, double hold, double settle = 2.0) {
  const double t0 = sim.time();
  for (double t = 0; t < hold - 1e-9; t += 0.05) {
    sim.command(v, w, t0 + t);
    sim.advance_to(t0 + std::min(t + 0.05, hold));
  }
  sim.command(0, 0, t0 + hold);
  sim.advance_to(t0 + hold + settle);
}

}  // namespace

TEST(TurtlebotSim, StraightRunMatchesTheSmoothersProfile) {
  DiffDriveSim sim;
  const Pose2 a = sim.truth();
  drive(sim, 0.2, 0, 5.0);
  const Pose2 b = sim.truth();
  const DiffDriveParams dp;
  const double want = profile(0.2, dp.accel_linear, dp.brake_linear, 5.0);  // 1.0 m less the slow ramp up's loss
  const double got = std::hypot(b.x - a.x, b.y - a.y);
  EXPECT_NEAR(got, want, 0.03 * want) << "travelled " << got << " m, predicted " << want;
  EXPECT_LE(std::abs(b.theta - a.theta), 2 * kDeg) << "heading drift";
  EXPECT_NEAR(b.x - a.x, want, 0.03 * want) << "straight ahead (+x)";
}

TEST(TurtlebotSim, TurnsThePredictedAngle) {
  for (double deg : {90.0, -90.0, 180.0}) {
    DiffDriveSim sim;
    const double w = deg > 0 ? 1.0 : -1.0;
    const double hold = std::abs(deg) * kDeg / 1.0;  // 1.0 rad/s for the angle's time, less the ramps' loss
    drive(sim, 0, w, hold);
    const DiffDriveParams dp;
    const double want = std::copysign(profile(1.0, dp.accel_angular, dp.brake_angular, hold), w);
    const double got = std::remainder(sim.truth().theta, 2 * M_PI);
    EXPECT_NEAR(std::remainder(got - want, 2 * M_PI), 0, 3 * kDeg) << deg << " deg: got " << got / kDeg << ", predicted " << want / kDeg;
    EXPECT_LT(std::hypot(sim.truth().x, sim.truth().y), 0.02) << "turns on the spot";
  }
}

TEST(TurtlebotSim, SpeedAndAccelerationLimitsHold) {
  DiffDriveParams p;
  DiffDriveSim sim(p);
  double vmax = 0, amax = 0, prev = 0;
  for (int i = 0; i < 80; ++i) {  // ask for 2 m/s: limited to 0.7 m/s, reached at 0.3 m/s^2
    sim.command(2.0, 0, i * 0.05);
    sim.advance_to((i + 1) * 0.05);
    const double v = sim.speed();
    vmax = std::max(vmax, v);
    amax = std::max(amax, (v - prev) / 0.05);
    prev = v;
  }
  EXPECT_LE(vmax, p.max_linear * 1.02);
  EXPECT_NEAR(vmax, p.max_linear, 0.03) << "reaches the limit within 4 s";
  EXPECT_LE(amax, p.accel_linear * 1.1);
  EXPECT_LE(sim.commanded_v(), p.max_linear);
  double wmax = 0;
  DiffDriveSim t(p);
  for (int i = 0; i < 40; ++i) {
    t.command(0, 10.0, i * 0.05);
    t.advance_to((i + 1) * 0.05);
    wmax = std::max(wmax, std::abs(t.turn_rate()));
  }
  EXPECT_LE(wmax, p.max_angular * 1.03);
}

TEST(TurtlebotSim, CommandTimeoutStopsTheRobot) {
  DiffDriveParams p;
  DiffDriveSim sim(p);
  sim.command(0.2, 0, 0.0);  // one command, never refreshed
  double stopped_at = -1;
  for (int i = 1; i <= 400; ++i) {
    sim.advance_to(i * 0.01);
    if (stopped_at < 0 && i * 0.01 > p.command_timeout && std::abs(sim.commanded_v()) < 1e-9) stopped_at = i * 0.01;
  }
  // Accelerates for command_timeout s (0.3 s, to 0.09 m/s), then brakes at brake_linear: stopped by the timeout
  // plus 0.09 / 4.0 s, well within 0.5 s of the command.
  const double v_at_timeout = std::min(0.2, p.accel_linear * p.command_timeout);
  const double brake = v_at_timeout / p.brake_linear;
  ASSERT_GT(stopped_at, 0);
  EXPECT_LE(stopped_at, p.command_timeout + brake + 0.02);
  EXPECT_LE(stopped_at, 0.5);
  EXPECT_LT(std::abs(sim.speed()), 0.005);
  const double want = profile(0.2, p.accel_linear, p.brake_linear, p.command_timeout);
  EXPECT_NEAR(sim.truth().x, want, 0.03 * want + 0.002) << "the timeout's acceleration plus the braking distance";
}

TEST(TurtlebotSim, BrakesAtTheBrakingLimitAndSpeedsUpAtTheAccelerationLimit) {
  DiffDriveParams p;
  DiffDriveSim sim(p);
  for (int i = 0; i < 60; ++i) {  // 3 s forward at 0.5 m/s: reached after 1.67 s at 0.3 m/s^2
    sim.command(0.5, 0, i * 0.05);
    sim.advance_to((i + 1) * 0.05);
  }
  EXPECT_NEAR(sim.commanded_v(), 0.5, 1e-6);
  sim.command(0, 0, 3.0);  // a stop: 0.5 / 4.0 = 0.125 s of braking
  double stopped = -1;
  for (int i = 1; i <= 100 && stopped < 0; ++i) {
    sim.advance_to(3.0 + i * 0.005);
    if (sim.commanded_v() == 0) stopped = i * 0.005;
  }
  EXPECT_NEAR(stopped, 0.5 / p.brake_linear, 0.01);
  sim.advance_to(4.0);
  for (int i = 0; i < 10; ++i) {  // and backwards: speeds up at the acceleration limit again
    sim.command(-0.2, 0, 4.0 + i * 0.05);
    sim.advance_to(4.0 + (i + 1) * 0.05);
  }
  EXPECT_NEAR(sim.commanded_v(), -std::min(0.2, 0.5 * p.accel_linear), 0.01);
}

TEST(TurtlebotSim, OdometryAfterAFiveMetreSquare) {
  DiffDriveSim sim;
  for (int side = 0; side < 4; ++side) {
    drive(sim, 0.2, 0, 1.25 / 0.2, 1.0);       // 1.25 m
    drive(sim, 0, 1.0, M_PI / 2, 1.0);         // 90 degrees left
  }
  const Pose2 t = sim.truth(), o = sim.odometry();
  const double err = std::hypot(t.x - o.x, t.y - o.y);
  EXPECT_LE(err, 0.03 * 5.0) << "odometry error " << err << " m after 5 m";
  // Each side: 1.25 m commanded, less what the slow ramp up (0.3 m/s^2) loses against the quick brake (4 m/s^2).
  const DiffDriveParams dp;
  const double want = 4 * profile(0.2, dp.accel_linear, dp.brake_linear, 1.25 / 0.2);
  EXPECT_NEAR(sim.distance(), want, 0.03 * want) << "predicted " << want << " m";
  std::printf("square: truth (%.3f, %.3f, %.1f deg), odometry (%.3f, %.3f, %.1f deg), error %.3f m over %.2f m\n", t.x, t.y,
              t.theta / kDeg, o.x, o.y, o.theta / kDeg, err, sim.distance());
}

TEST(TrajectoryPlot, TheCommandedPathIsTheTwistsIntegratedAndThePlotShowsIt) {
  using namespace gf::robots;
  // forward 2 s at 0.2 m/s, a left turn of pi/2 (1 rad/s for pi/2 s), forward 1 s, a turn back capped at pi.
  const std::vector<CommandMark> cmds = {{0, "forward", 0.2, 0, 0},
                                         {2, "turn_left", 0, 1.0, 0},
                                         {2 + M_PI / 2, "forward", 0.2, 0, 0},
                                         {3 + M_PI / 2, "turn_back", 0, 1.0, M_PI},
                                         {10, "stop", 0, 0, 0}};
  const auto path = commanded_path(cmds, 12, 0.001);
  ASSERT_FALSE(path.empty());
  const Pose2& e = path.back();
  EXPECT_NEAR(e.x, 0.4, 2e-3);
  EXPECT_NEAR(e.y, 0.2, 2e-3);
  EXPECT_NEAR(std::remainder(e.theta - 1.5 * M_PI, 2 * M_PI), 0, 2e-3) << "pi/2 + pi, the turn back capped";
  EXPECT_NEAR(e.t, 12, 1e-6);
  // The plot: the commanded path is drawn (dashed grey) and each command gets a numbered marker and a list entry.
  gf::test::TempDir dir("traj");
  std::vector<Pose2> truth;
  for (const auto& p : path) truth.push_back(p);
  ASSERT_TRUE(write_trajectory_plot(dir.str("t.png"), truth, truth, "test", cmds));
  cv::Mat img = cv::imread(dir.str("t.png"));
  ASSERT_FALSE(img.empty());
  cv::Mat grey_dashes;
  cv::inRange(img, cv::Scalar(105, 105, 105), cv::Scalar(115, 115, 115), grey_dashes);
  EXPECT_GT(cv::countNonZero(grey_dashes), 100);
  // Without commands the plot still works (no commanded path, no list).
  ASSERT_TRUE(write_trajectory_plot(dir.str("u.png"), truth, truth, "test"));
  EXPECT_FALSE(write_trajectory_plot("/nonexistent/dir/t.png", truth, truth, "test", cmds));
}

TEST(TurtlebotBullet, FollowsGesturesThroughThePolicyAndPlotsTheRun) {
  test::load_plugins();
  test::TempDir d("turtlebot");
  // Scripted gestures at 30 fps: forward 3 s, turn left 1.5 s, forward 2 s, stop.
  std::vector<RobotState> states;
  const std::string yaml =
      "threads: 0\nnodes:\n"
      "  - {id: g, type: TestGestureSource, params: {fps: 30, script: " +
      std::string(90, 'F') + std::string(45, 'L') + std::string(60, 'F') + std::string(30, 'S') + "}, outputs: {GESTURE: gesture}}\n"
      "  - {id: policy, type: CommandPolicy, params: {commands: {F: forward, L: turn_left, S: stop}}, inputs: {GESTURE: gesture}, outputs: {COMMAND: command}}\n"
      "  - {id: robot, type: TurtlebotBullet, params: {trajectory: " + d.str("traj.png") + ", robot_video: " + d.str("robot.avi") + "}, inputs: {COMMAND: command}, outputs: {STATE: state}}\n";
  RunResult r = test::run_yaml(yaml, nullptr, {{"state", [&](const Packet& p) { states.push_back(p.get<RobotState>()); }}});
  ASSERT_TRUE(r.ok) << r.stop_reason;
  ASSERT_EQ(states.size(), 225u);
  // Forward 3 s at 0.2 m/s (~0.53 m by t = 3 s, still rolling), a 1.5 rad turn left, forward again.
  EXPECT_GT(states[89].x, 0.45);
  EXPECT_NEAR(states[89].y, 0, 0.02);
  EXPECT_GT(states[200].y, 0.1) << "after turning left it drives towards +y";
  EXPECT_EQ(states[100].mode, "turn_left");
  const cv::Mat plot = cv::imread(d.str("traj.png"));
  ASSERT_FALSE(plot.empty());
  EXPECT_EQ(plot.size(), cv::Size(1030, 750)) << "the plot area, its axes and the legend and command panel";
  // The robot video: 25 frames per simulated second (7.5 s of commands, then the brake to a stop), the dark
  // Kobuki shell in the middle of every frame (the camera follows it).
  cv::VideoCapture cap(d.str("robot.avi"));
  ASSERT_TRUE(cap.isOpened());
  int frames = 0, with_robot = 0;
  cv::Mat f;
  while (cap.read(f)) {
    ++frames;
    cv::Mat dark;
    cv::inRange(f(cv::Rect(f.cols / 2 - 40, f.rows / 2 - 30, 80, 60)), cv::Scalar(0, 0, 0), cv::Scalar(90, 90, 90), dark);
    with_robot += cv::countNonZero(dark) > 300 ? 1 : 0;
  }
  EXPECT_GE(frames, 25 * 8);
  EXPECT_EQ(with_robot, frames);
}
