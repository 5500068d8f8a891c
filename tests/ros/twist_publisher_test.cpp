// RosTwistPublisher against a real roscore on a free loopback port (started here, stopped by its pid): the Twist
// sequence a subscriber receives (rate, values, zero on stop and at process exit), a master that is killed and
// started again mid-run, and the error without a master.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <mutex>
#include <thread>

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>

namespace {

int free_port() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  getsockname(s, reinterpret_cast<sockaddr*>(&a), &n);
  const int port = ntohs(a.sin_port);
  close(s);
  return port;
}

int shell(const std::string& cmd, std::string& out) {
  out.clear();
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  char buf[4096];
  while (std::size_t k = fread(buf, 1, sizeof buf, p)) out.append(buf, k);
  const int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

struct Msg {
  double t, v, w;
};

class RosTwist : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    port_ = free_port();
    const std::string home = "/tmp/gf_ros_home_" + std::to_string(getpid());
    setenv("ROS_HOME", home.c_str(), 1);
    setenv("ROS_LOG_DIR", (home + "/log").c_str(), 1);
    setenv("ROS_MASTER_URI", ("http://127.0.0.1:" + std::to_string(port_)).c_str(), 1);
    setenv("ROS_IP", "127.0.0.1", 1);
    std::map<std::string, std::string> remap;
    ros::init(remap, "gf_twist_test", ros::init_options::NoSigintHandler | ros::init_options::NoRosout);
    up_ = start_master();
  }
  static void TearDownTestSuite() { stop_master(); }
  /// roscore on port_ (its own process group); true once it answers (30 s at most).
  static bool start_master() {
    const std::string log = std::string(getenv("ROS_HOME")) + ".roscore.log";
    pid_ = fork();
    if (pid_ == 0) {
      setpgid(0, 0);  // roscore and its rosmaster child in one group, stopped together
      freopen(log.c_str(), "a", stdout);
      freopen(log.c_str(), "a", stderr);
      execlp("roscore", "roscore", "-p", std::to_string(port_).c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    const auto t0 = std::chrono::steady_clock::now();
    while (!ros::master::check() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30))
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    return ros::master::check();
  }
  static void stop_master() {
    if (pid_ > 0) {
      kill(-pid_, SIGINT);
      for (int i = 0; i < 100 && waitpid(pid_, nullptr, WNOHANG) == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
      kill(-pid_, SIGKILL);
      waitpid(pid_, nullptr, WNOHANG);
      pid_ = -1;
    }
  }
  static int port_;
  static pid_t pid_;
  static bool up_;
};
int RosTwist::port_ = 0;
pid_t RosTwist::pid_ = -1;
bool RosTwist::up_ = false;

std::string pipeline(const std::string& dir, const std::string& script, const std::string& topic, double master_timeout = 3,
                     const std::string& name = "ros_pipeline") {
  const std::string path = dir + "/" + name + ".yaml";
  std::ofstream f(path);
  f << "nodes:\n"
       "  - {id: g, type: TestGestureSource, params: {script: '" << script << "', fps: 30, live: true}, outputs: {GESTURE: gesture}}\n"
       "  - {id: policy, type: CommandPolicy, params: {commands: {F: forward, L: turn_left, S: stop}}, inputs: {GESTURE: gesture}, outputs: {COMMAND: command}}\n"
       "  - {id: ros, type: RosTwistPublisher, params: {topic: " << topic << ", rate: 10, master_timeout: " << master_timeout
    << "}, inputs: {COMMAND: command}}\n";
  return path;
}

}  // namespace

TEST_F(RosTwist, PublishesTheCommandAtTenHertzAndZeroOnStopAndExit) {
  ASSERT_TRUE(up_) << "roscore did not come up on port " << port_;
  std::mutex mu;
  std::vector<Msg> got;
  ros::NodeHandle nh;
  const auto t0 = std::chrono::steady_clock::now();
  auto now = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  ros::Subscriber sub = nh.subscribe<geometry_msgs::Twist>("/gf_test/cmd_vel", 100, [&](const geometry_msgs::Twist::ConstPtr& m) {
    std::lock_guard<std::mutex> lk(mu);
    got.push_back({now(), m->linear.x, m->angular.z});
  });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  // A little lead-in (S), forward 1.5 s, turn left 1 s, stop 1 s; the live source paces it at 30 fps.
  const std::string script = std::string(6, 'S') + std::string(45, 'F') + std::string(30, 'L') + std::string(30, 'S');
  std::string out;
  ASSERT_EQ(shell(std::string(GF_CLI) + " --plugin-dir " + GF_TEST_PLUGIN_DIR + " run " +
                      pipeline(std::string(GF_BUILD_DIR), script, "/gf_test/cmd_vel"),
                  out),
            0)
      << out;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  spinner.stop();
  std::lock_guard<std::mutex> lk(mu);
  ASSERT_GE(got.size(), 15u) << out;
  std::vector<Msg> fwd, left;
  for (auto& m : got) {
    if (m.v > 0) fwd.push_back(m);
    if (m.w > 0) left.push_back(m);
  }
  // ~1.5 s forward and ~1 s turning at 10 Hz (the first message or two may go before the subscriber connects).
  EXPECT_GE(fwd.size(), 12u);
  EXPECT_LE(fwd.size(), 17u);
  EXPECT_GE(left.size(), 8u);
  EXPECT_LE(left.size(), 12u);
  for (auto& m : fwd) {
    EXPECT_DOUBLE_EQ(m.v, 0.2);
    EXPECT_DOUBLE_EQ(m.w, 0.0);
  }
  for (auto& m : left) EXPECT_DOUBLE_EQ(m.w, 1.0);
  std::vector<double> dt;
  for (std::size_t i = 1; i < fwd.size(); ++i) dt.push_back(fwd[i].t - fwd[i - 1].t);
  std::sort(dt.begin(), dt.end());
  EXPECT_NEAR(dt[dt.size() / 2], 0.1, 0.02) << "10 Hz";
  // After the turn: a zero Twist for the stop, nothing moving after it, and the last message is zero (exit).
  auto after = std::find_if(got.begin(), got.end(), [&](const Msg& m) { return m.t > left.back().t; });
  ASSERT_NE(after, got.end()) << "a zero after the turn";
  EXPECT_EQ(after->v, 0.0);
  EXPECT_EQ(after->w, 0.0);
  for (auto it = after; it != got.end(); ++it) EXPECT_TRUE(it->v == 0 && it->w == 0);
  EXPECT_TRUE(got.back().v == 0 && got.back().w == 0);
  EXPECT_NE(out.find("zero sent at shutdown"), std::string::npos) << out;
}

TEST_F(RosTwist, CtrlCSendsAZeroTwist) {
  ASSERT_TRUE(up_) << "roscore did not come up on port " << port_;
  std::mutex mu;
  std::vector<Msg> got;
  ros::NodeHandle nh;
  ros::Subscriber sub = nh.subscribe<geometry_msgs::Twist>("/gf_test/cmd_vel_int", 100, [&](const geometry_msgs::Twist::ConstPtr& m) {
    std::lock_guard<std::mutex> lk(mu);
    got.push_back({0, m->linear.x, m->angular.z});
  });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  // Ten seconds of "forward", interrupted (one SIGINT, as Ctrl-C; --foreground: without it timeout signals the
  // process twice, and a second Ctrl-C kills) after 2 s while the robot is moving.
  std::string out;
  const int rc = shell("timeout --foreground --preserve-status -s INT 2 " + std::string(GF_CLI) + " --plugin-dir " + GF_TEST_PLUGIN_DIR +
                           " run " + pipeline(std::string(GF_BUILD_DIR), std::string(300, 'F'), "/gf_test/cmd_vel_int"),
                       out);
  // A Ctrl-C stops the graph cleanly, and says so: 128 + SIGINT, not a success that read all its input.
  EXPECT_EQ(rc, 130) << out;
  EXPECT_NE(out.find("interrupted by SIGINT after "), std::string::npos) << out;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  spinner.stop();
  std::lock_guard<std::mutex> lk(mu);
  ASSERT_GE(got.size(), 5u) << out;
  EXPECT_GT(got[got.size() - 2].v, 0) << "moving until the interrupt";
  EXPECT_TRUE(got.back().v == 0 && got.back().w == 0) << "the last Twist is zero";
}

TEST_F(RosTwist, NoMasterIsAClearError) {
  const int port = free_port();  // nothing listens there
  std::string out;
  const std::string cmd = "ROS_MASTER_URI=http://127.0.0.1:" + std::to_string(port) + " " + GF_CLI + " --plugin-dir " +
                          GF_TEST_PLUGIN_DIR + " run " + pipeline(std::string(GF_BUILD_DIR), "FFF", "/gf_test/none", 0.5);
  EXPECT_EQ(shell(cmd, out), 1) << out;
  EXPECT_NE(out.find("no ROS master at http://127.0.0.1:" + std::to_string(port) +
                     " (start roscore, or set ROS_MASTER_URI to where it runs)"),
            std::string::npos)
      << out;
}

// roscore killed mid-run and started again on its port: the publisher registers with the new master (rostopic and
// rosnode see it), a subscriber that connects then gets a zero Twist first and the commands after it, and a
// subscriber connected all along was never cut off.
TEST_F(RosTwist, AMasterThatComesBackKnowsThePublisherAgainAndANewSubscriberGetsAZeroFirst) {
  ASSERT_TRUE(up_) << "roscore did not come up on port " << port_;
  const std::string topic = "/gf_test/cmd_vel_master";
  std::mutex mu;
  std::vector<Msg> before, after;
  bool restarted = false;
  ros::NodeHandle nh;
  auto record = [&](const geometry_msgs::Twist::ConstPtr& m) {
    std::lock_guard<std::mutex> lk(mu);
    (restarted ? after : before).push_back({0, m->linear.x, m->angular.z});
  };
  ros::Subscriber old_sub = nh.subscribe<geometry_msgs::Twist>(topic, 100, record);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  // 16 s of "forward" at 30 fps, in the background; its log goes to a file.
  const std::string log = std::string(GF_BUILD_DIR) + "/ros_master_restart.log";
  std::thread run([&] {
    std::string out;
    shell(std::string(GF_CLI) + " --plugin-dir " + GF_TEST_PLUGIN_DIR + " run " +
              pipeline(std::string(GF_BUILD_DIR), std::string(480, 'F'), topic, 3, "ros_restart") + " > " + log,
          out);
  });
  std::this_thread::sleep_for(std::chrono::seconds(3));
  stop_master();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  {
    std::lock_guard<std::mutex> lk(mu);
    restarted = true;
  }
  const bool up_again = start_master();
  // A new subscriber in a process of its own registers with the new master, as a robot driver started again would
  // (one in this process would share the subscription made before the restart). Its CSV: time,linear.x,...,angular.z
  std::string echoed;
  std::thread echo([&] { shell("timeout -s INT 7 rostopic echo -p " + topic, echoed); });
  std::this_thread::sleep_for(std::chrono::seconds(4));
  std::string info, nodes;
  shell("rostopic info " + topic, info);
  shell("rosnode list", nodes);
  echo.join();
  run.join();
  spinner.stop();
  std::string out;
  {
    std::ifstream f(log);
    out.assign(std::istreambuf_iterator<char>(f), {});
  }
  ASSERT_TRUE(up_again) << "roscore did not come up again on port " << port_;
  EXPECT_NE(info.find("Publishers: \n * /gestureflow"), std::string::npos) << info << out;
  EXPECT_NE(nodes.find("/gestureflow"), std::string::npos) << nodes << out;
  EXPECT_NE(out.find("the master is back"), std::string::npos) << out;
  std::lock_guard<std::mutex> lk(mu);
  ASSERT_GE(before.size(), 10u) << out;
  std::vector<Msg> fresh;
  std::istringstream lines(echoed);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '%') continue;
    std::vector<double> f;
    std::istringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) f.push_back(std::atof(c.c_str()));
    if (f.size() == 7) fresh.push_back({f[0], f[1], f[6]});
  }
  ASSERT_GE(fresh.size(), 10u) << "the new subscriber gets the commands: " << echoed << out;
  EXPECT_TRUE(fresh.front().v == 0 && fresh.front().w == 0) << "a zero first: " << echoed << out;
  EXPECT_DOUBLE_EQ(fresh[1].v, 0.2) << echoed << out;
  const std::vector<Msg>& kept = after;
  // The subscriber connected before the master went away kept receiving through the outage and after it.
  EXPECT_GE(kept.size(), 40u) << out;
  EXPECT_TRUE(kept.back().v == 0 && kept.back().w == 0) << out;
}
