#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include <opencv2/core/utility.hpp>

#include "gf/plugin.hpp"
#include "test_env.hpp"

using namespace gf;
using Clock = std::chrono::steady_clock;

namespace {

std::string chain(int count, const std::string& threads, const std::string& extra_params = "",
                  const std::string& on_error = "stop") {
  return "threads: " + threads + R"(
nodes:
  - id: src
    type: SyntheticSource
    params: {count: )" + std::to_string(count) + R"(, width: 64, height: 48}
    outputs: {FRAME: a}
  - id: p1
    type: Identity
    inputs: {IN: a}
    outputs: {OUT: b}
  - id: flaky
    type: Identity
    on_error: )" + on_error + R"(
    params: {)" + extra_params + R"(}
    inputs: {IN: b}
    outputs: {OUT: c}
  - id: slow
    type: Identity
    params: {sleep_ms: 0.05}
    inputs: {IN: c}
    outputs: {OUT: out}
)";
}


const StreamStats& stream_stats(const GraphStats& s, const std::string& stream, const std::string& consumer) {
  for (auto& x : s.streams)
    if (x.stream == stream && x.consumer == consumer) return x;
  throw std::runtime_error("no stream " + stream);
}
const NodeStats& node_stats(const GraphStats& s, const std::string& id) {
  for (auto& x : s.nodes)
    if (x.id == id) return x;
  throw std::runtime_error("no node " + id);
}

}  // namespace

class Lossless : public ::testing::TestWithParam<std::string> {};

TEST_P(Lossless, DeliversNofNInOrder) {
  auto g = test::graph(chain(500, GetParam()));
  std::vector<std::uint64_t> seen;
  ASSERT_TRUE(g->observe("out", [&](const Packet& p) { seen.push_back(p.seq()); }));
  RunResult r = g->run();
  ASSERT_TRUE(r.ok) << r.stop_reason;
  ASSERT_EQ(seen.size(), 500u);
  for (std::size_t i = 0; i < seen.size(); ++i) ASSERT_EQ(seen[i], i);
  GraphStats s = g->stats();
  for (auto& q : s.streams) {
    EXPECT_EQ(q.pushed, 500u) << q.stream;
    EXPECT_EQ(q.dropped + q.unmatched, 0u) << q.stream;
    EXPECT_LE(q.max_depth, static_cast<std::size_t>(kDefaultQueueCapacity)) << q.stream;
  }
  EXPECT_EQ(node_stats(s, "slow").processed, 500u);
}
INSTANTIATE_TEST_SUITE_P(Threads, Lossless, ::testing::Values("0", "1", "2", "auto"));

TEST(Scheduler, PacketsCarryTheirPathAndOrigin) {
  auto g = test::graph(chain(5, "0", "sleep_ms: 2"));
  std::vector<Packet> out;
  g->observe("out", [&](const Packet& p) { out.push_back(p); });
  double before = steady_seconds();
  ASSERT_TRUE(g->run().ok);
  ASSERT_EQ(out.size(), 5u);
  const auto& t = out[4].trace();
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0].node, "src");
  EXPECT_EQ(t[2].node, "flaky");
  EXPECT_GE(t[2].process_us, 2000.f);
  EXPECT_EQ(t[3].node, "slow");
  EXPECT_GT(out[4].origin(), before);
  EXPECT_LT(out[4].origin(), steady_seconds());
}

TEST(Scheduler, CpuTimeIsMeasuredOnlyWhenAskedAndLeavesOutTheWaits) {
  for (bool cpu_time : {false, true}) {
    SCOPED_TRACE(cpu_time);
    auto g = test::graph(chain(5, "2", "sleep_ms: 3"));
    std::vector<Packet> out;
    g->observe("out", [&](const Packet& p) { out.push_back(p); });
    RunOptions opts;
    opts.cpu_time = cpu_time;
    ASSERT_TRUE(g->run(opts).ok);
    ASSERT_EQ(out.size(), 5u);
    for (const Packet& p : out) {
      const auto& t = p.trace();
      ASSERT_EQ(t.size(), 4u);
      if (!cpu_time) {
        for (const TraceEntry& e : t) EXPECT_EQ(e.cpu_us, -1.f) << e.node;
        continue;
      }
      for (const TraceEntry& e : t) {
        EXPECT_GE(e.cpu_us, 0.f) << e.node;
        // The CPU clock's reads enclose the wall clock's, but the kernel's thread CPU time can run ahead of the wall
        // clock after a context switch: up to 67 us over 20,000 short windows on a loaded 2-core machine (a CI run
        // failed a 50 us margin in compare's test). 250 us still catches a figure that is not this thread's time.
        EXPECT_LE(e.cpu_us, e.process_us + 250.f) << e.node;
      }
      EXPECT_GE(t[2].process_us, 3000.f);
      EXPECT_LT(t[2].cpu_us, 1500.f);  // 3 ms asleep cost no CPU (measured ≈ 0.02 ms)
    }
  }
}

TEST(Scheduler, OpenCvsThreadsMakeRoomForTheGraphsWorkers) {
  const int before = cv::getNumThreads();
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  cv::setNumThreads(cores);
  const int full = cv::getNumThreads();
  EXPECT_EQ(share_cores_with_opencv(0), full);  // one thread runs every node: OpenCV as it was
  EXPECT_EQ(share_cores_with_opencv(cores), 1);  // the workers fill the cores
  EXPECT_EQ(cv::getNumThreads(), 1);
  cv::setNumThreads(cores);
  EXPECT_EQ(share_cores_with_opencv(-1), 1);  // -1: one worker per core
  cv::setNumThreads(cores);
  EXPECT_EQ(share_cores_with_opencv(1), std::min(full, cores));  // one worker: OpenCV keeps every core
  cv::setNumThreads(1);
  EXPECT_EQ(share_cores_with_opencv(1), 1);  // never raised
  cv::setNumThreads(before);
}

TEST(Scheduler, InlineModeIsDeterministic) {
  auto trace = [] {
    auto g = test::graph(R"(
threads: 0
nodes:
  - {id: src, type: SyntheticSource, params: {count: 40, width: 32, height: 32}, outputs: {FRAME: a}}
  - {id: x, type: Identity, params: {drop_every: 3}, inputs: {IN: a}, outputs: {OUT: b}}
  - {id: y, type: Identity, inputs: {IN: a}, outputs: {OUT: c}}
  - {id: mix, type: Blend, inputs: {A: b, B: c}, outputs: {OUT: d}}
)");
    std::vector<std::string> events;
    for (std::string s : {"a", "b", "c", "d"})
      g->observe(s, [&events, s](const Packet& p) { events.push_back(s + std::to_string(p.seq())); });
    EXPECT_TRUE(g->run().ok);
    return events;
  };
  auto first = trace();
  EXPECT_EQ(first.size(), 40u + 26u + 40u + 26u);
  EXPECT_EQ(first, trace());
}

TEST(Scheduler, FrameDroppedOnOneInputIsDroppedOnAll) {
  // Blend fails if it is ever handed A and B from different frames.
  auto g = test::graph(R"(
threads: 2
streams:
  lossy: {policy: drop_oldest, capacity: 1}
nodes:
  - {id: src, type: SyntheticSource, params: {count: 200, width: 32, height: 32}, outputs: {FRAME: a}}
  - {id: fast, type: Identity, inputs: {IN: a}, outputs: {OUT: lossy}}
  - {id: slow, type: Identity, params: {sleep_ms: 0.3}, inputs: {IN: lossy}, outputs: {OUT: b}}
  - {id: mix, type: Blend, inputs: {A: a, B: b}, outputs: {OUT: d}}
)");
  std::vector<std::uint64_t> seen;
  g->observe("d", [&](const Packet& p) { seen.push_back(p.seq()); });
  RunResult r = g->run();
  ASSERT_TRUE(r.ok) << r.stop_reason;
  GraphStats s = g->stats();
  const auto& lossy = stream_stats(s, "lossy", "slow");
  EXPECT_GT(lossy.dropped, 0u);
  EXPECT_EQ(node_stats(s, "mix").errors, 0u);
  EXPECT_EQ(node_stats(s, "mix").processed, node_stats(s, "slow").processed);
  EXPECT_EQ(stream_stats(s, "a", "mix").unmatched, lossy.dropped);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
}

TEST(Scheduler, LatestKeepsOneFrameInFlightAndCountsDrops) {
  // A live 500 fps camera into a 2-stage pipeline that needs ~8 ms per frame.
  auto g = test::graph(R"(
threads: 2
streams:
  frames: {policy: latest}
nodes:
  - {id: cam, type: SyntheticSource, params: {count: 150, width: 64, height: 48, fps: 500, live: true}, outputs: {FRAME: frames}}
  - {id: a, type: Identity, params: {sleep_ms: 4}, inputs: {IN: frames}, outputs: {OUT: x}}
  - {id: b, type: Identity, params: {sleep_ms: 4}, inputs: {IN: x}, outputs: {OUT: y}}
)");
  std::mutex mu;
  std::vector<std::pair<char, std::uint64_t>> events;
  g->observe("x", [&](const Packet& p) { std::lock_guard l(mu); events.push_back({'a', p.seq()}); });
  g->observe("y", [&](const Packet& p) { std::lock_guard l(mu); events.push_back({'b', p.seq()}); });
  RunResult r = g->run();
  ASSERT_TRUE(r.ok) << r.stop_reason;
  ASSERT_GE(events.size(), 4u);
  // One frame in flight: stage a never starts frame k+1 before stage b has finished frame k.
  for (std::size_t i = 0; i < events.size(); ++i) {
    ASSERT_EQ(events[i].first, i % 2 == 0 ? 'a' : 'b') << "event " << i;
    if (i % 2 == 1) {
      ASSERT_EQ(events[i].second, events[i - 1].second);
    }
  }
  GraphStats s = g->stats();
  const auto& q = stream_stats(s, "frames", "a");
  EXPECT_EQ(q.pushed, 150u);
  EXPECT_GT(q.dropped, 50u);
  EXPECT_EQ(q.pushed, q.dropped + node_stats(s, "a").processed);
  EXPECT_LE(q.max_depth, 1u);
}

TEST(Scheduler, AJoinOfALatestFrameAndItsResultLosesNoComputedFrame) {
  // The live results writer's shape: the camera's `latest` frames into a slow recognizer and, beside it, straight
  // into the join that pairs each frame with its result. Newer frames keep coming while the recognizer works; the
  // join must still find the frame it was computed from (it lost 23-30% of them at 120 fps, #16). With 0 or 1
  // threads the paced camera's waits hold the only thread, so nothing is dropped: 2 and 3 threads.
  for (const char* threads : {"2", "3"}) {
    auto g = test::graph(std::string(R"(
threads: )") + threads + R"(
streams:
  frames: {policy: latest}
nodes:
  - {id: cam, type: SyntheticSource, params: {count: 150, width: 32, height: 32, fps: 500, live: true}, outputs: {FRAME: frames}}
  - {id: slow, type: Identity, params: {sleep_ms: 4}, inputs: {IN: frames}, outputs: {OUT: x}}
  - {id: mix, type: Blend, inputs: {A: frames, B: x}, outputs: {OUT: d}}
)");
    std::mutex mu;
    std::vector<std::uint64_t> computed, joined;
    g->observe("x", [&](const Packet& p) { std::lock_guard l(mu); computed.push_back(p.seq()); });
    g->observe("d", [&](const Packet& p) { std::lock_guard l(mu); joined.push_back(p.seq()); });
    RunResult r = g->run();
    ASSERT_TRUE(r.ok) << r.stop_reason;
    GraphStats s = g->stats();
    EXPECT_GT(stream_stats(s, "frames", "slow").dropped, 50u) << "threads " << threads << ": the camera outran the recognizer";
    EXPECT_EQ(joined, computed) << "threads " << threads;
    EXPECT_EQ(stream_stats(s, "frames", "mix").unmatched, 0u) << "threads " << threads;
    EXPECT_EQ(stream_stats(s, "x", "mix").unmatched, 0u) << "threads " << threads;
    // Newest wins at the join too: besides the awaited frame at most the newest one waits.
    EXPECT_LE(stream_stats(s, "frames", "mix").max_depth, 2u) << "threads " << threads;
    const auto& q = stream_stats(s, "frames", "mix");
    EXPECT_EQ(q.pushed, q.dropped + node_stats(s, "mix").processed) << "threads " << threads;
  }
}

TEST(Scheduler, MaxInFlightHoldsTheSourceUntilItsFramesAreThrough) {
  for (int limit : {1, 3})
    for (const char* threads : {"0", "1", "2"}) {
      auto g = test::graph(chain(200, threads));
      std::mutex mu;
      std::uint64_t emitted = 0, done = 0, most = 0;
      g->observe("a", [&](const Packet&) {
        std::lock_guard l(mu);
        most = std::max(most, ++emitted - done);
      });
      g->observe("out", [&](const Packet&) { std::lock_guard l(mu); ++done; });
      RunOptions o;
      o.max_in_flight = limit;
      RunResult r = g->run(o);
      ASSERT_TRUE(r.ok) << r.stop_reason;
      EXPECT_EQ(done, 200u) << "threads " << threads;
      EXPECT_LE(most, static_cast<std::uint64_t>(limit)) << "threads " << threads;
    }
}

TEST(Scheduler, MaxInFlightLetsGoOfFramesDroppedBeforeAJoin) {
  // A frame that fails on one branch can never meet its other half at the join: it must not hold the source.
  auto g = test::graph(R"(
threads: 2
nodes:
  - {id: src, type: SyntheticSource, params: {count: 60, width: 32, height: 32}, outputs: {FRAME: a}}
  - {id: flaky, type: Identity, on_error: skip, params: {fail_every: 4, fail_offset: 1}, inputs: {IN: a}, outputs: {OUT: b}}
  - {id: after, type: Identity, inputs: {IN: b}, outputs: {OUT: c}}
  - {id: mix, type: Blend, inputs: {A: a, B: c}, outputs: {OUT: d}}
)");
  std::vector<std::uint64_t> seen;
  g->observe("d", [&](const Packet& p) { seen.push_back(p.seq()); });
  RunOptions o;
  o.max_in_flight = 1;
  o.stall_timeout_s = 5;
  RunResult r = g->run(o);
  ASSERT_TRUE(r.ok) << r.stop_reason;
  EXPECT_FALSE(r.stalled);
  EXPECT_EQ(seen.size(), 45u);
  for (auto q : seen) EXPECT_NE(q % 4, 1u);
}

TEST(Scheduler, OnErrorSkipLosesOnlyTheFailingFrames) {
  auto g = test::graph(chain(100, "2", "fail_every: 10, fail_offset: 3", "skip"));
  std::vector<std::uint64_t> seen;
  g->observe("out", [&](const Packet& p) { seen.push_back(p.seq()); });
  RunResult r = g->run();
  EXPECT_TRUE(r.ok);
  ASSERT_EQ(r.errors.size(), 10u);
  EXPECT_EQ(r.errors[0], "node 'flaky' (Identity) failed on frame 3: planted failure");
  ASSERT_EQ(seen.size(), 90u);
  for (auto s : seen) EXPECT_NE(s % 10, 3u);
  EXPECT_EQ(node_stats(g->stats(), "flaky").errors, 10u);
}

TEST(Scheduler, OnErrorStopStopsCleanlyAndClosesNodes) {
  auto g = test::graph(chain(100000, "2", "fail_every: 1000000, fail_offset: 20, throw: true", "stop"));
  std::vector<std::uint64_t> seen;
  g->observe("out", [&](const Packet& p) { seen.push_back(p.seq()); });
  auto t0 = Clock::now();
  RunResult r = g->run();
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 10.0);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.stalled);
  EXPECT_EQ(r.stop_reason, "node 'flaky' (Identity) failed on frame 20: exception: planted exception");
  ASSERT_EQ(seen.size(), 20u) << "frames before the failure went through";
  EXPECT_LT(node_stats(g->stats(), "src").processed, 100000u) << "the source stopped";
}

// A graph whose node 'stuck' sleeps 4 s on every frame, with a 0.3 s stall timeout; how long run() took.
RunResult run_hung(const std::string& threads, double& took) {
  auto g = test::graph("threads: " + threads + R"(
stall_timeout: 0.3
nodes:
  - {id: src, type: SyntheticSource, params: {count: 50, width: 32, height: 32}, outputs: {FRAME: a}}
  - {id: stuck, type: Identity, params: {sleep_ms: 4000}, inputs: {IN: a}, outputs: {OUT: b}}
  - {id: sink, type: FrameCounter, inputs: {FRAME: b}}
)");
  auto t0 = Clock::now();
  RunResult r = g->run();
  took = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

TEST(Scheduler, HungNodeIsReportedWithinTheStallTimeout) {
  double took = 0;
  RunResult r = run_hung("2", took);
  EXPECT_LT(took, 2.0);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.stalled);
  EXPECT_NE(r.stop_reason.find("graph made no progress for 0."), std::string::npos) << r.stop_reason;
  EXPECT_NE(r.stop_reason.find("node 'stuck' (Identity) has been in process() for 0."), std::string::npos)
      << r.stop_reason;
  EXPECT_NE(r.stop_reason.find("on frame 0; full queues: 'a' -> node 'stuck' 8/8"), std::string::npos)
      << r.stop_reason;
}

// threads: 0 used to run nodes on the calling thread with no supervisor: a hung node hung the command, and the
// stall timeout never fired. The nodes now run on one worker thread (the same order) and the caller supervises.
TEST(Scheduler, HungNodeIsReportedWithinTheStallTimeoutWithThreads0) {
  double took = 0;
  RunResult r = run_hung("0", took);
  EXPECT_LT(took, 2.0);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.stalled);
  EXPECT_NE(r.stop_reason.find("node 'stuck' (Identity) has been in process() for 0."), std::string::npos) << r.stop_reason;
}

// A node stuck past the stall timeout comes back from process() after run() returned, the graph was destroyed and
// the caller freed its registry. ThreadSanitizer found it reading its ports from the registry's freed spec (at the
// process's exit, in CI); each node now holds its own copy. Under ASan and TSan (asan_core_tests, tsan_scheduler)
// this test fails on the old code with a heap-use-after-free.
class StuckNodeAfterRun : public ::testing::TestWithParam<const char*> {
 protected:
  // A source, then a node that sleeps 800 ms on its first frame (stall timeout 0.2 s), then `rest` (YAML node lines);
  // built from registry_, which a test frees while the node sleeps. Null (with the failure reported) if it cannot be.
  std::unique_ptr<Graph> stuck_graph(const std::string& rest = "") {
    registry_ = std::make_unique<Registry>();
    const auto rep = load_plugins(*registry_, {GF_PLUGIN_DIR});
    EXPECT_TRUE(rep.errors.empty());
    Diagnostics d;
    GraphConfig cfg = parse_graph_string(std::string("threads: ") + GetParam() + R"(
stall_timeout: 0.2
nodes:
  - {id: src, type: SyntheticSource, params: {count: 5, width: 32, height: 32}, outputs: {FRAME: a}}
  - {id: stuck, type: Identity, params: {sleep_ms: 800}, inputs: {IN: a}, outputs: {OUT: b}}
)" + rest, "stuck.yaml", d);
    validate_graph(cfg, *registry_, d);
    EXPECT_TRUE(d.empty()) << d.str();
    if (!d.empty()) return nullptr;
    auto g = Graph::create(cfg, *registry_, d);
    EXPECT_TRUE(g) << d.str();
    return g;
  }
  std::unique_ptr<Registry> registry_;
};

TEST_P(StuckNodeAfterRun, ReadsItsPortsFromTheGraphNotTheRegistry) {
  auto g = stuck_graph("  - {id: sink, type: FrameCounter, inputs: {FRAME: b}}\n");
  ASSERT_TRUE(g);
  const auto t0 = Clock::now();
  const RunResult r = g->run();
  EXPECT_TRUE(r.stalled) << r.stop_reason;
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 0.8) << "run() returned before the node did";
  g.reset();
  registry_.reset();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the node comes back, emits, and its thread ends
}

// The same node, back after run() returned, does not call the caller's observers: their captured state may be gone
// (here it is: a plain pointer to a freed int, which ASan and TSan report when touched). Before this was guarded the
// observer ran once more, ~0.6 s after run() returned.
TEST_P(StuckNodeAfterRun, NeverCallsTheCallersObserversAgain) {
  auto g = stuck_graph();
  ASSERT_TRUE(g);
  auto returned = std::make_shared<std::atomic<bool>>(false);
  auto calls_after = std::make_shared<std::atomic<int>>(0);
  auto callers_state = std::make_unique<int>(0);
  ASSERT_TRUE(g->observe("b", [returned, calls_after, state = callers_state.get()](const Packet&) {
    if (returned->load())
      ++*calls_after;  // not *state: it is gone by then
    else
      ++*state;
  }));
  const auto t0 = Clock::now();
  const RunResult r = g->run();
  returned->store(true);
  EXPECT_TRUE(r.stalled) << r.stop_reason;
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 0.8) << "run() returned before the node did";
  EXPECT_EQ(*callers_state, 0) << "the stuck node's first frame is its only one, and it came back too late";
  g.reset();
  registry_.reset();
  callers_state.reset();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the node comes back, emits, and its thread ends
  EXPECT_EQ(calls_after->load(), 0) << "an observer was called after run() returned";
}

INSTANTIATE_TEST_SUITE_P(Threads, StuckNodeAfterRun, ::testing::Values("0", "2"),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string("threads") + i.param; });

TEST(Scheduler, StopWithThreads0StopsWhileANodeIsSlow) {
  auto g = test::graph(R"(
threads: 0
nodes:
  - {id: src, type: SyntheticSource, params: {count: 0, width: 32, height: 32}, outputs: {FRAME: a}}
  - {id: slow, type: Identity, params: {sleep_ms: 20}, inputs: {IN: a}, outputs: {OUT: b}}
)");
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    g->stop();  // as a signal handler does
  });
  auto t0 = Clock::now();
  RunResult r = g->run();
  stopper.join();
  EXPECT_TRUE(r.ok) << r.stop_reason;
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 1.0);  // an endless source, stopped
}

TEST(Scheduler, NodeIsNeverRunConcurrentlyWithItself) {
  auto g = test::graph(R"(
threads: 4
nodes:
  - {id: src, type: SyntheticSource, params: {count: 400, width: 16, height: 16, share: true}, outputs: {FRAME: a}}
  - {id: probe, type: TestReentrancyProbe, params: {sleep_ms: 0.1}, inputs: {IN: a}, outputs: {OUT: b}}
  - {id: probe2, type: TestReentrancyProbe, params: {sleep_ms: 0.1}, inputs: {IN: b}, outputs: {OUT: c}}
)");
  RunResult r = g->run();
  EXPECT_TRUE(r.ok) << r.stop_reason;
  EXPECT_EQ(node_stats(g->stats(), "probe2").processed, 400u);
}

TEST(Scheduler, DifferentNodesWorkOnDifferentFramesAtOnce) {
  // Three 10 ms stages over 30 frames: 900 ms one after another, about 300 ms pipelined.
  auto g = test::graph(R"(
threads: 3
nodes:
  - {id: src, type: SyntheticSource, params: {count: 30, width: 16, height: 16}, outputs: {FRAME: a}}
  - {id: s1, type: Identity, params: {sleep_ms: 10}, inputs: {IN: a}, outputs: {OUT: b}}
  - {id: s2, type: Identity, params: {sleep_ms: 10}, inputs: {IN: b}, outputs: {OUT: c}}
  - {id: s3, type: Identity, params: {sleep_ms: 10}, inputs: {IN: c}, outputs: {OUT: d}}
)");
  ASSERT_TRUE(g->run().ok);
  EXPECT_LT(g->stats().wall_s, 0.7);
}

TEST(Scheduler, BlockingIoNodesRunOnTheirOwnThread) {
  auto g = test::graph(R"(
threads: 2
nodes:
  - {id: cam, type: TestIoSource, params: {count: 30}, outputs: {FRAME: a}}
  - {id: p1, type: Identity, params: {sleep_ms: 0.5}, inputs: {IN: a}, outputs: {OUT: b}}
  - {id: p2, type: Identity, params: {sleep_ms: 0.5}, inputs: {IN: b}, outputs: {OUT: c}}
)");
  std::mutex mu;
  std::set<std::thread::id> io_threads, pool_threads;
  g->observe("a", [&](const Packet&) { std::lock_guard l(mu); io_threads.insert(std::this_thread::get_id()); });
  for (std::string s : {"b", "c"})
    g->observe(s, [&](const Packet&) { std::lock_guard l(mu); pool_threads.insert(std::this_thread::get_id()); });
  ASSERT_TRUE(g->run().ok);
  ASSERT_EQ(io_threads.size(), 1u) << "one I/O thread";
  EXPECT_EQ(pool_threads.count(*io_threads.begin()), 0u) << "no pool node ran on the I/O thread";
  EXPECT_EQ(pool_threads.count(std::this_thread::get_id()), 0u) << "nor on the caller's thread";
}

TEST(Scheduler, StopDrainsQueuedFrames) {
  auto g = test::graph(R"(
threads: 2
nodes:
  - {id: src, type: SyntheticSource, params: {count: 0, width: 32, height: 32}, outputs: {FRAME: a}}
  - {id: slow, type: Identity, params: {sleep_ms: 1}, inputs: {IN: a}, outputs: {OUT: b}}
)");
  std::uint64_t delivered = 0;
  g->observe("b", [&](const Packet&) { ++delivered; });
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    g->stop();
  });
  RunResult r = g->run();
  stopper.join();
  EXPECT_TRUE(r.ok);
  GraphStats s = g->stats();
  EXPECT_GT(delivered, 10u);
  EXPECT_EQ(delivered, stream_stats(s, "a", "slow").pushed) << "every frame emitted before stop was processed";
}

TEST(Scheduler, OpenFailureNamesTheNode) {
  test::load_plugins();
  GraphConfig cfg = test::config(R"(
nodes:
  - {id: gs, type: TestGestureSource, outputs: {GESTURE: g}}
  - {id: spec, type: TestSpec, params: {model: missing.svm, fail_open: true}, inputs: {GESTURE: g}}
)");
  Diagnostics d;
  EXPECT_EQ(Graph::create(cfg, Registry::global(), d), nullptr);
  EXPECT_EQ(d.str(), "test.yaml:4:5: node 'spec' (TestSpec): open failed: cannot read model 'missing.svm'\n");
}

TEST(Scheduler, NonFramePortsFlow) {
  auto g = test::graph(R"(
threads: 1
nodes:
  - {id: gs, type: TestGestureSource, params: {count: 12}, outputs: {GESTURE: g}}
  - {id: spec, type: TestSpec, params: {model: m}, inputs: {GESTURE: g}, outputs: {COMMAND: c}}
)");
  std::vector<std::string> actions;
  g->observe("c", [&](const Packet& p) { actions.push_back(p.get<Command>().action); });
  ASSERT_TRUE(g->run().ok);
  ASSERT_EQ(actions.size(), 12u);
  EXPECT_EQ(actions[7], "1");
}

TEST(Scheduler, ObserveUnknownStreamIsRefused) {
  auto g = test::graph(chain(1, "0"));
  EXPECT_FALSE(g->observe("nope", [](const Packet&) {}));
}

// run --watch: a param edited mid-run applies from the swap's frame on; the source is not restarted, no frame is
// lost or repeated, the observers follow the rebuilt node.
class Reconfigure : public ::testing::TestWithParam<std::string> {};

// Polls `ready` (under `mu`, which the observers fill the vectors under) until it holds.
void wait_until(std::mutex& mu, const std::function<bool()>& ready) {
  for (;;) {
    {
      std::lock_guard l(mu);
      if (ready()) return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

std::string swap_graph(const std::string& threads, int drop_every, int count = 400) {
  return "threads: " + threads + R"(
nodes:
  - {id: src, type: SyntheticSource, params: {count: )" + std::to_string(count) + R"(, width: 32, height: 32}, outputs: {FRAME: a}}
  - {id: x, type: Identity, params: {sleep_ms: 0.5}, inputs: {IN: a}, outputs: {OUT: b}}
  - {id: y, type: Identity, params: {drop_every: )" + std::to_string(drop_every) + R"(}, inputs: {IN: b}, outputs: {OUT: out}}
)";
}

TEST_P(Reconfigure, AnEditedParamAppliesFromTheNextFrame) {
  auto g = test::graph(swap_graph(GetParam(), 0));
  std::mutex mu;
  std::vector<std::uint64_t> src, out;
  g->observe("a", [&](const Packet& p) { std::lock_guard l(mu); src.push_back(p.seq()); });
  g->observe("out", [&](const Packet& p) { std::lock_guard l(mu); out.push_back(p.seq()); });
  const GraphConfig next = test::config(swap_graph(GetParam(), 2));
  SwapReport rep;
  bool swapped = false;
  std::string why;
  std::thread editor([&] {
    wait_until(mu, [&] { return out.size() >= 60; });
    Diagnostics diag;
    swapped = g->reconfigure(next, Registry::global(), diag, &rep);
    why = diag.str();
  });
  RunResult r = g->run();
  editor.join();
  ASSERT_TRUE(r.ok) << r.stop_reason;
  ASSERT_TRUE(swapped) << why;
  EXPECT_EQ(rep.rebuilt, std::vector<std::string>{"y"});
  EXPECT_EQ(rep.kept, (std::vector<std::string>{"src", "x"}));
  EXPECT_TRUE(rep.added.empty() && rep.removed.empty());
  ASSERT_GE(rep.from_frame, 60u);
  ASSERT_LT(rep.from_frame, 400u);
  // The source ran once: every frame 0..399, once.
  ASSERT_EQ(src.size(), 400u);
  for (std::size_t i = 0; i < src.size(); ++i) ASSERT_EQ(src[i], i);
  // Before the swap every frame came through; from it on, y drops the even ones.
  std::vector<std::uint64_t> want;
  for (std::uint64_t s = 0; s < 400; ++s)
    if (s < rep.from_frame || s % 2 != 0) want.push_back(s);
  EXPECT_EQ(out, want);
  const auto st = g->stats();
  EXPECT_EQ(node_stats(st, "x").processed, 400u);  // kept: its counts go on
  EXPECT_EQ(node_stats(st, "y").processed, 400u - rep.from_frame);  // rebuilt: counted from the swap
}
INSTANTIATE_TEST_SUITE_P(Threads, Reconfigure, ::testing::Values("0", "2"));

TEST(Reconfigure, AChangedSourceIsRefusedAndTheOldGraphRunsOn) {
  auto g = test::graph(swap_graph("2", 0, 1000));
  std::atomic<int> out{0};
  g->observe("out", [&](const Packet&) { ++out; });
  bool swapped = true;
  std::string why;
  std::thread editor([&] {
    while (out < 30) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    Diagnostics diag;
    swapped = g->reconfigure(test::config(swap_graph("2", 2, 50)), Registry::global(), diag);
    why = diag.str();
  });
  RunResult r = g->run();
  editor.join();
  ASSERT_TRUE(r.ok) << r.stop_reason;
  EXPECT_FALSE(swapped);
  EXPECT_NE(why.find("node 'src' (SyntheticSource) is a source and it changed"), std::string::npos) << why;
  EXPECT_EQ(out.load(), 1000);  // y never dropped a frame: the old graph ran to the end
}

TEST(Reconfigure, NodesCanBeAddedAndRemoved) {
  auto g = test::graph(swap_graph("0", 0));
  std::mutex mu;
  std::vector<std::uint64_t> out;
  g->observe("out", [&](const Packet& p) { std::lock_guard l(mu); out.push_back(p.seq()); });
  const GraphConfig next = test::config(R"(
threads: 0
nodes:
  - {id: src, type: SyntheticSource, params: {count: 400, width: 32, height: 32}, outputs: {FRAME: a}}
  - {id: x, type: Identity, params: {sleep_ms: 0.5}, inputs: {IN: a}, outputs: {OUT: out}}
  - {id: z, type: Identity, params: {drop_every: 3}, inputs: {IN: a}, outputs: {OUT: extra}}
)");
  SwapReport rep;
  bool swapped = false;
  std::thread editor([&] {
    wait_until(mu, [&] { return out.size() >= 30; });
    Diagnostics diag;
    swapped = g->reconfigure(next, Registry::global(), diag, &rep);
  });
  ASSERT_TRUE(g->run().ok);
  editor.join();
  ASSERT_TRUE(swapped);
  EXPECT_EQ(rep.rebuilt, std::vector<std::string>{"x"});  // its output stream changed
  EXPECT_EQ(rep.removed, std::vector<std::string>{"y"});
  EXPECT_EQ(rep.added, std::vector<std::string>{"z"});
  // "out" came from y, then from x: the observer follows the stream.
  ASSERT_EQ(out.size(), 400u);
  for (std::size_t i = 0; i < out.size(); ++i) ASSERT_EQ(out[i], i);
}

TEST(Reconfigure, AfterTheRunThereIsNothingToSwap) {
  auto g = test::graph(swap_graph("0", 0, 5));
  ASSERT_TRUE(g->run().ok);
  Diagnostics diag;
  EXPECT_FALSE(g->reconfigure(test::config(swap_graph("0", 2, 5)), Registry::global(), diag));
  EXPECT_NE(diag.str().find("the run has ended"), std::string::npos) << diag.str();
}

TEST(Latency, Summary) {
  std::vector<float> v;
  for (int i = 1; i <= 100; ++i) v.push_back(static_cast<float>(i));
  LatencySummary s = summarize_latency(v);
  EXPECT_EQ(s.count, 100u);
  EXPECT_DOUBLE_EQ(s.median_us, 51);
  EXPECT_DOUBLE_EQ(s.p99_us, 99);
  EXPECT_DOUBLE_EQ(s.max_us, 100);
  EXPECT_DOUBLE_EQ(s.mean_us, 50.5);
}
