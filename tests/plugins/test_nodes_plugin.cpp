// Node types used only by the tests: every param type, a required param, non-Frame ports, a probe that fails
// if it is ever entered concurrently, a node whose open() fails on request, and a trainer as slow as asked.
#include <atomic>
#include <chrono>
#include <fstream>
#include <thread>

#include "gf/plugin.hpp"

namespace {

class TestSpecNode : public gf::Node {
 public:
  static gf::NodeSpec spec() {
    gf::NodeSpec s;
    s.type = "TestSpec";
    s.summary = "Takes every kind of param; Gesture in, Command out";
    s.input("GESTURE", gf::PortType::Gesture, "a gesture");
    s.optional_input("STATE", gf::PortType::RobotState, "robot state");
    s.output("COMMAND", gf::PortType::Command, "a command");
    s.param(gf::param_required("model", gf::ParamType::String, "model file"));
    s.param(gf::param_doubles("mean", {117.4, 156.6}, "a 2-vector").size(2).range(0, 255));
    s.param(gf::param_strings("labels", {"0", "1"}, "class names"));
    s.param(gf::param_map("mapping", "label to command"));
    s.param(gf::param_double("sigma", 1, "a width").above(0).at_most(50));
    s.param(gf::param_bool("fail_open", false, "make open() fail"));
    s.example = "- id: spec\n  type: TestSpec\n  params: {model: m.svm}\n  inputs: {GESTURE: g}\n  outputs: {COMMAND: c}";
    return s;
  }
  gf::Status open(const gf::Params& p) override {
    if (p.get<bool>("fail_open")) return gf::Status::error("cannot read model '" + p.get<std::string>("model") + "'");
    return gf::Status::ok();
  }
  gf::Status process(gf::ProcessContext& ctx) override {
    gf::Command c;
    c.action = ctx.in<gf::Gesture>("GESTURE").label;
    ctx.emit("COMMAND", c);
    return gf::Status::ok();
  }
};

class TestGestureSource : public gf::Node {
 public:
  static gf::NodeSpec spec() {
    gf::NodeSpec s;
    s.type = "TestGestureSource";
    s.summary = "Emits `count` gestures labelled by seq % 6, or one per character of `script` ('_' = rejected)";
    s.output("GESTURE", gf::PortType::Gesture, "gesture");
    s.param(gf::param_int("count", 10, "how many").range(0, 1e9));
    s.param(gf::param_string("script", "", "labels, one character per frame (overrides count)"));
    s.param(gf::param_double("fps", 10, "frame rate of the timestamps").above(0));
    s.param(gf::param_bool("live", false, "pace to the wall clock at fps"));
    s.param(gf::param_int("stall_at", -1, "from this frame on, timestamps are stall_for s later (a stalled camera)"));
    s.param(gf::param_double("stall_for", 0, "length of the stall (s)").at_least(0));
    s.param(gf::param_int("fail_at", -1, "this frame's process() returns an error"));
    return s;
  }
  gf::Status open(const gf::Params& p) override {
    script_ = p.get<std::string>("script");
    count_ = script_.empty() ? p.get<long long>("count") : static_cast<long long>(script_.size());
    fps_ = p.get<double>("fps");
    live_ = p.get<bool>("live");
    stall_at_ = p.get<long long>("stall_at");
    stall_for_ = p.get<double>("stall_for");
    fail_at_ = p.get<long long>("fail_at");
    return gf::Status::ok();
  }
  gf::Status process(gf::ProcessContext& ctx) override {
    if (n_ >= count_) return gf::Status::end_of_stream();
    if (n_ == fail_at_) return gf::Status::error("fail_at " + std::to_string(n_));
    const double t = static_cast<double>(n_) / fps_ + (stall_at_ >= 0 && n_ >= stall_at_ ? stall_for_ : 0.0);
    if (live_) {
      if (n_ == 0) t0_ = gf::steady_seconds();
      gf::sleep_until_steady(t0_ + t);
    }
    ctx.set_clock(static_cast<std::uint64_t>(n_), t);
    if (script_.empty()) {
      ctx.emit("GESTURE", gf::Gesture{std::to_string(n_ % 6), 1.0, false, ""});
    } else {
      const char c = script_[static_cast<std::size_t>(n_)];
      ctx.emit("GESTURE", c == '_' ? gf::Gesture{"", 0, true, "no_skin"} : gf::Gesture{std::string(1, c), 1.0, false, ""});
    }
    ++n_;
    return gf::Status::ok();
  }

 private:
  std::string script_;
  double fps_ = 10, t0_ = 0, stall_for_ = 0;
  bool live_ = false;
  long long count_ = 0, n_ = 0, stall_at_ = -1, fail_at_ = -1;
};

// A source that blocks like a camera read: runs on the I/O thread.
class TestIoSource : public gf::Node {
 public:
  static gf::NodeSpec spec() {
    gf::NodeSpec s;
    s.type = "TestIoSource";
    s.summary = "A blocking source (1 ms per frame) that runs on the I/O thread";
    s.blocking_io = true;
    s.output("FRAME", gf::PortType::Frame, "frame");
    s.param(gf::param_int("count", 20, "how many").range(0, 1e9));
    s.param(gf::param_double("period_ms", 1, "each read blocks this long").range(0, 10000));
    s.param(gf::param_string("label", "", "every frame's label (empty: unlabeled)"));
    s.param(gf::param_string("mark", "", "a file to create at the first frame (tests wait for it)"));
    return s;
  }
  gf::Status open(const gf::Params& p) override {
    count_ = p.get<long long>("count");
    period_ms_ = p.get<double>("period_ms");
    label_ = p.get<std::string>("label");
    mark_ = p.get<std::string>("mark");
    return gf::Status::ok();
  }
  gf::Status process(gf::ProcessContext& ctx) override {
    if (n_ >= count_) return gf::Status::end_of_stream();
    if (n_ == 0 && !mark_.empty()) std::ofstream(mark_) << "reading\n";
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(period_ms_));
    ctx.set_clock(static_cast<std::uint64_t>(n_), static_cast<double>(n_));
    std::optional<std::string> label;
    if (!label_.empty()) label = label_ + std::to_string(n_ % 2);
    ctx.emit("FRAME", gf::Frame{cv::Mat(8, 8, CV_8UC3), "io", label, {}});
    ++n_;
    return gf::Status::ok();
  }

 private:
  long long count_ = 0, n_ = 0;
  double period_ms_ = 1;
  std::string label_, mark_;
};

// A trainable node whose fit() takes `seconds`, polling TrainContext::stop every 10 ms unless `poll` is false; then
// it writes its model (one line). The node itself passes nothing on.
class TestSlowTrainer : public gf::Node {
 public:
  static gf::NodeSpec spec() {
    gf::NodeSpec s;
    s.type = "TestSlowTrainer";
    s.summary = "A trainer that takes as long as asked (train's Ctrl-C tests)";
    s.input("FRAME", gf::PortType::Frame, "anything labeled");
    s.param(gf::param_string("model", "", "the model file"));
    gf::TrainerSpec t;
    t.input = "FRAME";
    t.artifact_param = "model";
    t.options = {gf::param_double("seconds", 30, "how long fit() takes").range(0, 600),
                 gf::param_bool("poll", true, "stop when asked (TrainContext::stop)"),
                 gf::param_string("mark", "", "a file to create when fit() starts (tests wait for it)")};
    t.doc = "Waits, then writes one line.";
    t.fit = [](gf::TrainContext& c, gf::TrainReport& r) {
      const double secs = c.options->get<double>("seconds");
      const bool poll = c.options->get<bool>("poll");
      if (const std::string mark = c.options->get<std::string>("mark"); !mark.empty()) std::ofstream(mark) << "fitting\n";
      const auto t0 = std::chrono::steady_clock::now();
      while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < secs) {
        if (poll && c.stop_requested()) return gf::Status::error("stopped");
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      std::ofstream(c.artifact) << "slow model of " << c.data->samples.size() << " samples\n";
      r.line("slow: " + std::to_string(c.data->samples.size()) + " samples");
      return gf::Status::ok();
    };
    s.trainable(std::move(t));
    return s;
  }
  gf::Status process(gf::ProcessContext&) override { return gf::Status::ok(); }
};

// Fails if process() is ever entered while another call is running.
class TestReentrancyProbe : public gf::Node {
 public:
  static gf::NodeSpec spec() {
    gf::NodeSpec s;
    s.type = "TestReentrancyProbe";
    s.summary = "Fails if entered concurrently";
    s.input("IN", gf::PortType::Frame);
    s.output("OUT", gf::PortType::Frame);
    s.param(gf::param_double("sleep_ms", 0.2, "time inside").range(0, 1000));
    return s;
  }
  gf::Status open(const gf::Params& p) override {
    sleep_ms_ = p.get<double>("sleep_ms");
    return gf::Status::ok();
  }
  gf::Status process(gf::ProcessContext& ctx) override {
    if (inside_.fetch_add(1) != 0) {
      inside_.fetch_sub(1);
      return gf::Status::error("entered concurrently");
    }
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(sleep_ms_));
    ctx.emit_packet(0, ctx.input(0));
    inside_.fetch_sub(1);
    return gf::Status::ok();
  }

 private:
  std::atomic<int> inside_{0};
  double sleep_ms_ = 0;
};

void register_nodes(gf::Registrar& r) {
  r.add<TestSpecNode>();
  r.add<TestGestureSource>();
  r.add<TestReentrancyProbe>();
  r.add<TestIoSource>();
  r.add<TestSlowTrainer>();
}

}  // namespace

GF_PLUGIN("test_nodes", "0.0.1", register_nodes)
