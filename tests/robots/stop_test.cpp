// Robot safety (issue 15): every backend is told to stop within 0.5 s when the vision side stops producing —
// a stalled source, a node that fails, the end of input, Ctrl-C — and no command or param gets past the speed
// limits. TurtlebotBullet and NaoBullet run through `gestureflow run` (their logs give the stop times); the two
// Twist bridges share TwistPump, tested here on its own clock (their ROS transports have their own tests).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <regex>
#include <thread>
#include <vector>

#include "diff_drive_sim.hpp"
#include "gf/command.hpp"
#include "io_env.hpp"
#include "test_env.hpp"
#include "twist_pump.hpp"

using namespace gf;

namespace {

const std::string kCli = GF_CLI;
const std::string kGf = kCli + " --plugin-dir " + GF_TEST_PLUGIN_DIR;

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

struct Sent {
  double t, v, w;
};

// Runs `gestureflow run FILE` on a pipeline written to a temp folder; returns the exit code and the output.
int run_pipeline(test::TempDir& dir, const std::string& yaml, std::string& out, const std::string& extra = "") {
  std::ofstream(dir.str("p.yaml")) << yaml;
  return test::shell(kGf + " run " + dir.str("p.yaml") + " " + extra + " 2>&1", out);
}

// TurtlebotBullet's "standing still from T s (D s later)" after the last command.
double turtlebot_stop_delay(const std::string& out) {
  std::smatch m;
  if (!std::regex_search(out, m, std::regex(R"(the last command at ([0-9.]+) s; standing still from ([0-9.]+) s \(([0-9.]+) s later\))")))
    return -1;
  return std::stod(m[3]);
}

std::string turtlebot_yaml(const std::string& source_params, const std::string& robot_params = "") {
  return "threads: 0\nnodes:\n"
         "  - {id: g, type: TestGestureSource, params: {fps: 30, " + source_params + "}, outputs: {GESTURE: gesture}}\n"
         "  - {id: policy, type: CommandPolicy, params: {commands: {F: forward, L: turn_left, S: stop}}, inputs: {GESTURE: gesture}, outputs: {COMMAND: command}}\n"
         "  - {id: robot, type: TurtlebotBullet, params: {" + robot_params + "}, inputs: {COMMAND: command}, outputs: {STATE: state}}\n";
}

}  // namespace

TEST(RobotStop, TwistPumpSendsTheZeroWhenTheTimeoutEndsNotAPeriodLater) {
  for (double timeout : {0.3, 0.5}) {
    std::mutex mu;
    std::vector<Sent> sent;
    robots::TwistPump pump(10, timeout, [&](double v, double w) {
      std::lock_guard<std::mutex> lk(mu);
      sent.push_back({now_s(), v, w});
    });
    pump.start();
    // Fresh commands every 70 ms for about 1 s (not in step with the 10 Hz period), then nothing.
    double last = 0;
    for (int i = 0; i < 15; ++i) {
      pump.command(0.2, 0);
      last = now_s();
      std::this_thread::sleep_for(std::chrono::milliseconds(70));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(900));
    std::vector<Sent> got;
    {
      std::lock_guard<std::mutex> lk(mu);
      got = sent;
    }
    pump.finish();
    ASSERT_GE(got.size(), 8u);
    std::size_t zero = got.size();
    for (std::size_t i = 0; i < got.size(); ++i)
      if (got[i].v == 0 && got[i].w == 0) {
        zero = i;
        break;
      }
    ASSERT_LT(zero, got.size()) << "a zero after the commands stopped";
    const double delay = got[zero].t - last;
    std::printf("TwistPump timeout %.1f s: zero %.3f s after the last command\n", timeout, delay);
    EXPECT_GE(delay, timeout - 0.01);
    // When the timeout ends, not at the next 10 Hz period (up to 0.1 s later); 60 ms of slack for a loaded machine.
    EXPECT_LE(delay, timeout + 0.06) << "the zero goes when the timeout ends";
    if (timeout <= 0.3) {
      EXPECT_LE(delay, 0.5) << "the default timeout stops within 0.5 s";
    }
    EXPECT_EQ(zero, got.size() - 1) << "one zero, then silence";
  }
}

TEST(RobotStop, TwistPumpStopsAtOnceOnAStopAndOnFinish) {
  std::mutex mu;
  std::vector<Sent> sent;
  robots::TwistPump pump(10, 0.3, [&](double v, double w) {
    std::lock_guard<std::mutex> lk(mu);
    sent.push_back({now_s(), v, w});
  });
  pump.start();
  pump.command(0, 0.8);
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  const double stop_at = now_s();
  pump.command(0, 0);  // an explicit stop
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  {
    std::lock_guard<std::mutex> lk(mu);
    ASSERT_FALSE(sent.empty());
    EXPECT_EQ(sent.back().w, 0);
    EXPECT_LE(sent.back().t - stop_at, 0.02) << "the stop goes out at once";
  }
  pump.command(0.2, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  pump.finish();  // the graph's close(): end of input, Ctrl-C, a failed node
  std::lock_guard<std::mutex> lk(mu);
  EXPECT_EQ(sent.back().v, 0);
  EXPECT_EQ(sent.back().w, 0);
}

TEST(RobotStop, NoCommandGetsPastTheSpeedLimits) {
  const TwistLimits lim{0.5, 2.0};
  Command c;
  c.action = "forward";
  c.linear = 5.0;
  EXPECT_DOUBLE_EQ(twist_of(c, 0.2, 1.0, lim).v, 0.5) << "a command's own speed is clamped";
  c.action = "backward";
  EXPECT_DOUBLE_EQ(twist_of(c, 0.2, 1.0, lim).v, -0.5);
  c.linear = std::nan("");
  EXPECT_EQ(twist_of(c, 0.2, 1.0, lim).v, 0) << "NaN stops";
  c.action = "turn_right";
  c.angular = -1e308;
  EXPECT_DOUBLE_EQ(twist_of(c, 0.2, 1.0, lim).w, -2.0);
  c.angular = INFINITY;
  EXPECT_EQ(twist_of(c, 0.2, 1.0, lim).w, 0);
  c.action = "forward";
  c.linear = 0;
  EXPECT_DOUBLE_EQ(twist_of(c, 0.2, 1.0, lim).v, 0.2) << "the configured speed when the command has none";
}

TEST(RobotStop, SpeedAndStopParamsOutsideTheLimitsAreValidationErrors) {
  test::TempDir dir("stop_params");
  struct Case {
    std::string robot, want;
  };
  const std::vector<Case> cases = {
      {"linear_speed: 0.6, max_linear: 0.5", "param 'linear_speed': 0.6 is above max_linear 0.5"},
      {"angular_speed: 2.5, max_angular: 2", "param 'angular_speed': 2.5 is above max_angular 2"},
      {"max_linear: 1.5", "param 'max_linear': 1.5 is outside (0, 0.7]"},
      {"command_timeout: 1.0", "param 'command_timeout': 1.0 is outside (0, 0.5]"},
      {"brake_linear: 0.5",
       "param 'command_timeout': the robot would stop 1.70 s after the last command (command_timeout 0.3 + max_linear 0.7 / "
       "brake_linear 0.5), over the 0.5 s deadline"},
  };
  for (const auto& c : cases) {
    std::string out;
    std::ofstream(dir.str("p.yaml")) << turtlebot_yaml("script: FFF", c.robot);
    const int rc = test::shell(kGf + " validate " + dir.str("p.yaml") + " 2>&1", out);
    EXPECT_NE(rc, 0) << c.robot;
    EXPECT_NE(out.find(c.want), std::string::npos) << c.robot << "\n" << out;
    EXPECT_NE(out.find("p.yaml:5:"), std::string::npos) << "names the file and the robot's line\n" << out;
  }
  for (const std::string node : {"RosTwistPublisher", "Ros2TwistPublisher"}) {
    std::string out;
    std::ofstream(dir.str("r.yaml")) << "nodes:\n  - {id: g, type: TestGestureSource, outputs: {GESTURE: gesture}}\n"
                                        "  - {id: p, type: CommandPolicy, params: {commands: {F: forward}}, inputs: {GESTURE: gesture}, outputs: {COMMAND: command}}\n"
                                        "  - {id: r, type: " + node + ", params: {linear_speed: 0.4, max_linear: 0.3}, inputs: {COMMAND: command}}\n";
    const int rc = test::shell(kGf + " validate " + dir.str("r.yaml") + " 2>&1", out);
    if (out.find("unknown node type") != std::string::npos) {
      std::printf("%s not built here (its ROS libraries are missing): its limit check is not run\n", node.c_str());
      continue;
    }
    EXPECT_NE(rc, 0) << out;
    EXPECT_NE(out.find("r.yaml:4:"), std::string::npos) << out;
    EXPECT_NE(out.find("param 'linear_speed': 0.4 is above max_linear 0.3"), std::string::npos) << out;
  }
}

TEST(RobotStop, TurtlebotStopsWithinHalfASecondWhenTheSourceStalls) {
  test::TempDir dir("stop_stall");
  std::string out;
  // Forward for 2 s, then the camera stalls for 3 s, then one more frame and the end.
  const int rc = run_pipeline(dir, turtlebot_yaml("script: " + std::string(61, 'F') + ", stall_at: 60, stall_for: 3"), out,
                              "--set robot.trajectory=" + dir.str("t.png"));
  ASSERT_EQ(rc, 0) << out;
  // The robot braked during the stall: standing still within 0.5 s of the frame before it.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(no command from ([0-9.]+) s to ([0-9.]+) s: standing still from ([0-9.]+) s \(([0-9.]+) s later\))")))
      << out;
  EXPECT_NEAR(std::stod(m[1]), 59.0 / 30, 0.01);
  EXPECT_NEAR(std::stod(m[2]), 60.0 / 30 + 3, 0.01) << "the first frame after the stall (frame 60 at 2 s + 3 s)";
  const double d = std::stod(m[4]);
  std::printf("stall: standing still %.2f s after the last command\n", d);
  EXPECT_GT(d, 0.1) << "it was moving";
  EXPECT_LE(d, 0.5) << out;
  // After the stall forward comes again; at the end of input it stops again.
  const double e = turtlebot_stop_delay(out);
  ASSERT_GE(e, 0) << out;
  EXPECT_LE(e, 0.5) << out;
}

TEST(RobotStop, TurtlebotStopsWithinHalfASecondAtTheEndOfInputAndWhenANodeFails) {
  for (const std::string& src : {"script: " + std::string(90, 'F'), "script: " + std::string(90, 'F') + ", fail_at: 45"}) {
    test::TempDir dir("stop_end");
    std::string out;
    const int rc = run_pipeline(dir, turtlebot_yaml(src), out);
    if (src.find("fail_at") != std::string::npos) {
      EXPECT_NE(rc, 0) << "a failed source fails the run\n" << out;
      EXPECT_NE(out.find("fail_at 45"), std::string::npos) << out;
    } else {
      EXPECT_EQ(rc, 0) << out;
    }
    const double d = turtlebot_stop_delay(out);
    std::printf("%s: standing still %.2f s after the last command\n", src.find("fail") != std::string::npos ? "node error" : "end of input", d);
    ASSERT_GE(d, 0) << out;
    EXPECT_LE(d, 0.5) << out;
  }
}

TEST(RobotStop, TurtlebotStopsWithinHalfASecondOnCtrlC) {
  test::TempDir dir("stop_sigint");
  std::ofstream(dir.str("p.yaml")) << turtlebot_yaml("script: " + std::string(600, 'F') + ", live: true");
  const std::string log = dir.str("log.txt");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    execl(kCli.c_str(), kCli.c_str(), "--plugin-dir", GF_TEST_PLUGIN_DIR, "run", dir.str("p.yaml").c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Once the robot drives (its first command is in the log; at most 60 s: a start under ASan on a loaded machine is
  // slow), about 1 s of driving at 30 fps, then Ctrl-C.
  auto log_text = [&] {
    std::ifstream in(log);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  for (int i = 0; i < 600 && log_text().find("turtlebot: t 0.00 s: forward") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  std::ifstream in(log);
  const std::string out((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_EQ(WEXITSTATUS(status), 130) << out;
  EXPECT_NE(out.find("interrupted by SIGINT"), std::string::npos) << out;
  const double d = turtlebot_stop_delay(out);
  std::printf("Ctrl-C: standing still %.2f s after the last command\n", d);
  ASSERT_GE(d, 0) << out;
  EXPECT_LE(d, 0.5) << out;
}

TEST(RobotStop, NaoStandsWhenCommandsStopDuringAWalk) {
  // Walk (1 = forward), then the camera stalls for 4 s mid-walk; and a walk the input ends in.
  for (const std::string& src : {"script: " + std::string(90, 'F') + ", stall_at: 60, stall_for: 4", "script: " + std::string(60, 'F')}) {
    test::TempDir dir("stop_nao");
    std::string out;
    const std::string yaml =
        "threads: 0\nnodes:\n"
        "  - {id: g, type: TestGestureSource, params: {fps: 30, " + src + "}, outputs: {GESTURE: gesture}}\n"
        "  - {id: policy, type: CommandPolicy, params: {commands: {F: forward}, max_steps: 16}, inputs: {GESTURE: gesture}, outputs: {COMMAND: command}}\n"
        "  - {id: robot, type: NaoBullet, inputs: {COMMAND: command}, outputs: {STATE: state}}\n";
    const int rc = run_pipeline(dir, yaml, out);
    ASSERT_EQ(rc, 0) << out;
    const bool stall = src.find("stall") != std::string::npos;
    std::smatch m;
    const std::regex stand(stall ? R"(nao: t ([0-9.]+) s: stand \(no command for command_timeout; the walk_forward ends)"
                                 : R"(nao: t ([0-9.]+) s: stand \(end of input; the walk_forward ends)");
    ASSERT_TRUE(std::regex_search(out, m, stand)) << out;
    const double t = std::stod(m[1]);
    const double last = stall ? 59.0 / 30 : 59.0 / 30;  // the frame before the stall; the last frame
    std::printf("nao (%s): stand requested %.2f s after the last command\n", stall ? "stall" : "end of input", t - last);
    EXPECT_LE(t - last, 0.5 + 0.011) << "within 0.5 s (at the 100 Hz control tick)";
    EXPECT_NE(out.find("cut short by the next command"), std::string::npos) << "the walk ended early\n" << out;
    EXPECT_EQ(out.find("FELL"), std::string::npos) << out;
    EXPECT_NE(out.find(", standing\n"), std::string::npos) << out;
  }
}

TEST(RobotStop, ADivergedSimulationIsDetected) {
  robots::DiffDriveParams p;
  p.wheel_radius = std::nan("");  // the wheels spin at NaN rad/s
  robots::DiffDriveSim sim(p);
  sim.command(0.2, 0, 0);
  sim.advance_to(0.5);
  EXPECT_TRUE(sim.diverged());
  EXPECT_NEAR(sim.time(), 0.5, 1e-9) << "its clock still follows";
  robots::DiffDriveSim ok;
  ok.command(0.2, 0, 0);
  ok.advance_to(0.5);
  EXPECT_FALSE(ok.diverged());
}
