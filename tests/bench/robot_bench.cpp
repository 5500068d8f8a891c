// The robot side: TurtlebotBullet's simulation speed against real time (one core), and frame -> command latency
// through a graph (a gesture source -> CommandPolicy, threads: 0 and 2) against the policy called directly.
//   robot_bench            120 s simulated, 20,000 frames;   robot_bench --quick   what CI runs (20 s, 3,000)
// Targets: simulation >= 50x real time; frame -> command latency <= 1 ms p99 through the graph.
#include <chrono>
#include <cstdio>
#include <vector>

#include "bench_util.hpp"
#include "diff_drive_sim.hpp"
#include "gf/graph.hpp"
#include "gf/log.hpp"
#include "gf/plugin.hpp"

namespace {

int g_frames = 20000;

class GestureReplay : public gf::Node {
 public:
  static gf::NodeSpec spec() {
    gf::NodeSpec s;
    s.type = "BenchGestureReplay";
    s.summary = "gestures 1..5 in runs of 20 frames";
    s.output("GESTURE", gf::PortType::Gesture);
    s.param(gf::param_int("count", 1000).range(0, 1e9));
    return s;
  }
  gf::Status open(const gf::Params& p) override {
    count_ = p.get<long long>("count");
    return gf::Status::ok();
  }
  gf::Status process(gf::ProcessContext& ctx) override {
    if (n_ >= count_) return gf::Status::end_of_stream();
    ctx.set_clock(static_cast<std::uint64_t>(n_), static_cast<double>(n_) / 30);
    ctx.emit("GESTURE", gf::Gesture{std::to_string(1 + (n_ / 20) % 5), 1.0, false, ""});
    ++n_;
    return gf::Status::ok();
  }

 private:
  long long count_ = 0, n_ = 0;
};

gf::LatencySummary graph_latency(int threads) {
  const std::string yaml = "threads: " + std::to_string(threads) + R"(
nodes:
  - {id: src, type: BenchGestureReplay, params: {count: )" + std::to_string(g_frames) + R"(}, outputs: {GESTURE: gesture}}
  - id: policy
    type: CommandPolicy
    params: {commands: {"1": forward, "2": backward, "3": turn_left, "4": turn_right, "5": stop}, vote_n: 3, vote_window: 5}
    inputs: {GESTURE: gesture}
    outputs: {COMMAND: command}
)";
  gf::Diagnostics d;
  auto cfg = gf::parse_graph_string(yaml, "robot_bench.yaml", d);
  gf::validate_graph(cfg, gf::Registry::global(), d);
  auto g = gf::Graph::create(cfg, gf::Registry::global(), d);
  if (!g) {
    std::fprintf(stderr, "%s", d.str().c_str());
    std::exit(1);
  }
  std::vector<float> us;
  us.reserve(static_cast<std::size_t>(g_frames));
  g->observe("command", [&](const gf::Packet& p) { us.push_back(static_cast<float>(1e6 * (gf::steady_seconds() - p.origin()))); });
  g->run();
  return gf::summarize_latency(us);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  const bool quick = gf::bench::take_quick(argc, argv, args);
  gf::set_log_level("warn");
  auto rep = gf::load_plugins(gf::Registry::global(), {GF_PLUGIN_DIR});
  for (auto& e : rep.errors) std::fprintf(stderr, "%s\n", e.c_str());
  gf::Registry::global().add(GestureReplay::spec(), [] { return std::make_unique<GestureReplay>(); }, "<robot_bench>");
  g_frames = quick ? 3000 : 20000;

  // Simulation speed: drive a pattern (forward, turn, forward, stop) with a command every 1/30 s.
  const double sim_s = quick ? 20 : 120;
  gf::robots::DiffDriveSim sim;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < static_cast<int>(sim_s * 30); ++i) {
    const double t = i / 30.0;
    const int phase = static_cast<int>(t / 2) % 4;
    sim.command(phase == 0 || phase == 2 ? 0.2 : 0, phase == 1 ? 1.0 : 0, t);
    sim.advance_to(t + 1 / 30.0);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double factor = sim_s / wall;
  std::printf("TurtlebotBullet simulation: %.0f s simulated at 240 Hz in %.3f s wall on one core: %.0fx real time  "
              "target >= 50x: %s\n",
              sim_s, wall, factor, factor >= 50 ? "met" : "MISSED");

  for (int threads : {0, 2}) {
    const auto l = graph_latency(threads);
    std::printf("frame -> command through the graph (threads: %d, %d frames): median %.1f us, p95 %.1f, p99 %.1f, max %.1f"
                "  target p99 <= 1000 us: %s\n",
                threads, g_frames, l.median_us, l.p95_us, l.p99_us, l.max_us, l.p99_us <= 1000 ? "met" : "MISSED");
  }
  return 0;
}
