// Ros2TwistPublisher against a Cyclone DDS subscriber in this test: on DDS topic rt/<topic> with ROS 2's type name
// geometry_msgs::msg::dds_::Twist_, the Twists come at the set rate, with the commanded values, and the last
// message is a zero (after a stop, and at exit or Ctrl-C). Loopback only (CYCLONEDDS_URI), one domain per process.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <dds/dds.h>

#include "Twist.h"

namespace {

struct Msg {
  double t, v, w;
};

int shell(const std::string& cmd, std::string& out) {
  out.clear();
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  char buf[4096];
  while (std::size_t k = fread(buf, 1, sizeof buf, p)) out.append(buf, k);
  const int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

int domain() { return 100 + static_cast<int>(getpid() % 100); }

void loopback_only() {
  setenv("CYCLONEDDS_URI",
         "<CycloneDDS><Domain><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
         "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>",
         1);
}

// A ROS 2-style subscriber: reads every Twist on rt/<topic> from a thread until stopped.
class Subscriber {
 public:
  explicit Subscriber(const std::string& topic) {
    pp_ = dds_create_participant(static_cast<dds_domainid_t>(domain()), nullptr, nullptr);
    const dds_entity_t t = dds_create_topic(pp_, &geometry_msgs_msg_dds__Twist__desc, ("rt/" + topic).c_str(), nullptr, nullptr);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 100);
    reader_ = dds_create_reader(pp_, t, q, nullptr);
    dds_delete_qos(q);
    t0_ = std::chrono::steady_clock::now();
    thread_ = std::thread([this] {
      while (!quit_) {
        geometry_msgs_msg_dds__Twist_ msg{};
        void* samples[1] = {&msg};
        dds_sample_info_t info[1];
        const dds_return_t n = dds_take(reader_, samples, info, 1, 1);
        if (n > 0 && info[0].valid_data) {
          std::lock_guard<std::mutex> lk(mu_);
          got_.push_back({std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(), msg.linear.x, msg.angular.z});
        } else {
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
      }
    });
  }
  ~Subscriber() {
    quit_ = true;
    thread_.join();
    dds_delete(pp_);
  }
  bool ok() const { return pp_ > 0 && reader_ > 0; }
  std::vector<Msg> messages() {
    std::lock_guard<std::mutex> lk(mu_);
    return got_;
  }

 private:
  dds_entity_t pp_ = 0, reader_ = 0;
  std::chrono::steady_clock::time_point t0_;
  std::atomic<bool> quit_{false};
  std::mutex mu_;
  std::vector<Msg> got_;
  std::thread thread_;
};

std::string pipeline(const std::string& script, const std::string& topic) {
  const std::string path = std::string(GF_BUILD_DIR) + "/ros2_pipeline_" + topic + ".yaml";
  std::ofstream f(path);
  f << "nodes:\n"
       "  - {id: g, type: TestGestureSource, params: {script: '" << script << "', fps: 30, live: true}, outputs: {GESTURE: gesture}}\n"
       "  - {id: policy, type: CommandPolicy, params: {commands: {F: forward, L: turn_left, S: stop}}, inputs: {GESTURE: gesture}, outputs: {COMMAND: command}}\n"
       "  - {id: ros2, type: Ros2TwistPublisher, params: {topic: " << topic << ", rate: 10, domain: " << domain()
    << "}, inputs: {COMMAND: command}}\n";
  return path;
}

std::string cli() { return std::string(GF_CLI) + " --plugin-dir " + GF_TEST_PLUGIN_DIR + " run "; }

}  // namespace

TEST(Ros2Twist, PublishesOnRtCmdVelAtTheRateAndZeroLast) {
  loopback_only();
  Subscriber sub("gf_cmd_vel");
  ASSERT_TRUE(sub.ok());
  // A lead-in (S, during which discovery completes), forward 1.5 s, turn left 1 s, stop 1 s; live at 30 fps.
  const std::string script = std::string(15, 'S') + std::string(45, 'F') + std::string(30, 'L') + std::string(30, 'S');
  std::string out;
  ASSERT_EQ(shell(cli() + pipeline(script, "gf_cmd_vel"), out), 0) << out;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::vector<Msg> got = sub.messages();
  ASSERT_GE(got.size(), 15u) << out;
  std::vector<Msg> fwd, left;
  for (auto& m : got) {
    if (m.v > 0) fwd.push_back(m);
    if (m.w > 0) left.push_back(m);
  }
  EXPECT_GE(fwd.size(), 13u);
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
  ASSERT_FALSE(dt.empty());
  EXPECT_NEAR(dt[dt.size() / 2], 0.1, 0.02) << "10 Hz";
  std::cout << "received " << got.size() << " Twists: " << fwd.size() << " forward, " << left.size()
            << " turning; median period " << dt[dt.size() / 2] << " s\n";
  // After the turn: a zero for the stop, nothing moving after it, and the last message is zero (exit).
  auto after = std::find_if(got.begin(), got.end(), [&](const Msg& m) { return m.t > left.back().t; });
  ASSERT_NE(after, got.end()) << "a zero after the turn";
  for (auto it = after; it != got.end(); ++it) EXPECT_TRUE(it->v == 0 && it->w == 0);
  EXPECT_TRUE(got.back().v == 0 && got.back().w == 0);
  EXPECT_NE(out.find("on gf_cmd_vel (DDS rt/gf_cmd_vel, domain " + std::to_string(domain()) + ")"), std::string::npos) << out;
  EXPECT_NE(out.find("zero sent at shutdown"), std::string::npos) << out;
}

TEST(Ros2Twist, CtrlCWhileMovingSendsAZeroLast) {
  loopback_only();
  Subscriber sub("gf_cmd_vel_int");
  ASSERT_TRUE(sub.ok());
  std::string out;
  const int rc = shell("timeout --foreground --preserve-status -s INT 2.5 " + cli() + pipeline(std::string(300, 'F'), "gf_cmd_vel_int"), out);
  // A Ctrl-C stops the graph cleanly, and says so: 128 + SIGINT, not a success that read all its input.
  EXPECT_EQ(rc, 130) << out;
  EXPECT_NE(out.find("interrupted by SIGINT after "), std::string::npos) << out;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::vector<Msg> got = sub.messages();
  ASSERT_GE(got.size(), 5u) << out;
  EXPECT_GT(got[got.size() - 2].v, 0) << "moving until the interrupt";
  EXPECT_TRUE(got.back().v == 0 && got.back().w == 0) << "the last Twist is zero";
}
