#include "gf/graph.hpp"
#include "gf/graph_model.hpp"
#include "gf/crash.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <iomanip>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include <time.h>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "gf/log.hpp"
#include <spdlog/fmt/fmt.h>

namespace gf {

using Clock = std::chrono::steady_clock;

LatencySummary summarize_latency(std::vector<float> s) {
  LatencySummary r;
  r.count = s.size();
  if (s.empty()) return r;
  std::sort(s.begin(), s.end());
  auto q = [&](double p) {
    std::size_t i = static_cast<std::size_t>(p * static_cast<double>(s.size() - 1) + 0.5);
    return static_cast<double>(s[std::min(i, s.size() - 1)]);
  };
  r.median_us = q(0.5);
  r.p95_us = q(0.95);
  r.p99_us = q(0.99);
  r.max_us = s.back();
  double sum = 0;
  for (float v : s) sum += v;
  r.mean_us = sum / static_cast<double>(s.size());
  return r;
}

namespace {
// OpenCV makes each of its matrix-expression operators (cv::MatOp, behind Mat::zeros, a + b, a > 0, ...) on first use,
// under a lock, and reads the pointer without one afterwards. So the first use of one from two graph workers at once
// is a race: ThreadSanitizer reported compare's pack_mask (Mat::zeros) on two workers, 2026-12-25. Making them all
// once, before any worker starts, puts that first use before every other.
void warm_opencv_expressions() {
  static std::once_flag once;
  std::call_once(once, [] {
    const cv::Mat f = cv::Mat::eye(2, 2, CV_32F), g = cv::Mat::ones(2, 2, CV_32F), b = cv::Mat::zeros(2, 2, CV_8U);
    cv::Mat r;
    r = f + g;
    r = f * 2.0;
    r = f.mul(g);
    r = f / g;
    r = cv::abs(f);
    r = cv::min(f, g);
    r = cv::max(f, 1.0);
    r = f * g;
    r = f.t();
    r = f.inv();
    r = f.inv() * g;
    r = b > 0;
    r = b == b;
    r = b & b;
    r = ~b;
  });
}

// A node's process() times for its stats, in bounded memory: the exact samples while there are few (every short
// run reports exact figures), then a histogram of 1%-wide bins, so a run of any length (the soak) keeps a few KB
// per node and its median/p95/p99 within 1%.
class LatencyRecord {
 public:
  void add(float us) {
    last_ = us;
    ++count_;
    sum_ += us;
    max_ = std::max(max_, us);
    if (hist_.empty()) {
      exact_.push_back(us);
      if (exact_.size() >= kExact) {
        hist_.assign(kBins, 0);
        for (float v : exact_) ++hist_[static_cast<std::size_t>(bin(v))];
        std::vector<float>().swap(exact_);
      }
    } else {
      ++hist_[static_cast<std::size_t>(bin(us))];
    }
  }
  float last() const { return last_; }
  LatencySummary summary() const {
    if (hist_.empty()) return summarize_latency(exact_);
    LatencySummary r;
    r.count = count_;
    r.max_us = max_;
    r.mean_us = sum_ / static_cast<double>(count_);
    auto q = [&](double p) {
      const auto rank = static_cast<std::uint64_t>(p * static_cast<double>(count_ - 1) + 0.5);
      std::uint64_t seen = 0;
      for (int b = 0; b < kBins; ++b) {
        seen += hist_[static_cast<std::size_t>(b)];
        if (seen > rank) return std::min<double>(value(b), max_);
      }
      return static_cast<double>(max_);
    };
    r.median_us = q(0.5);
    r.p95_us = q(0.95);
    r.p99_us = q(0.99);
    return r;
  }

 private:
  static constexpr std::size_t kExact = 4096;
  static constexpr int kBins = 2600;  // 0.1 us * 1.01^2600: past 10^10 us
  static int bin(float us) {
    if (!(us > 0.1f)) return 0;
    return std::min(kBins - 1, 1 + static_cast<int>(std::log(static_cast<double>(us) / 0.1) / std::log(1.01)));
  }
  static double value(int b) { return b == 0 ? 0.1 : 0.1 * std::pow(1.01, b - 0.5); }
  std::vector<float> exact_;
  std::vector<std::uint32_t> hist_;
  std::uint64_t count_ = 0;
  double sum_ = 0;
  float max_ = 0, last_ = 0;
};

struct Queue {
  std::string stream;
  int producer = -1, consumer = -1, port = -1;
  QueuePolicy policy = QueuePolicy::Block;
  int capacity = kDefaultQueueCapacity;
  std::deque<Packet> items;
  std::uint64_t bound = 0;  // no packet with a smaller seq will arrive any more
  bool closed = false;
  int gate = -1;
  std::uint64_t pushed = 0, dropped = 0, unmatched = 0;
  std::size_t max_depth = 0;
};

// Frames in flight in a region of the graph: downstream of a `latest` stream (at most one), or downstream of a
// source under RunOptions::max_in_flight (at most that many, counting the frames queued at the region's entry).
struct Gate {
  int queue = -1;   // the `latest` stream's queue, or -1
  int source = -1;  // the source node, or -1
  std::vector<bool> region;  // nodes downstream of the queue's consumer (itself included), or of the source
  std::size_t limit = 1;
  std::set<std::uint64_t> seqs;  // the frames in the region
  bool full() const { return seqs.size() >= limit; }
};

struct RtNode {
  const NodeConfig* cfg = nullptr;
  // The node's own copy of its type's spec (its context reads the ports from it): a node stuck in process() can
  // return after run() did and the caller freed the registry; the Impl it holds alive has all it touches.
  std::unique_ptr<const NodeSpec> spec;
  std::unique_ptr<Node> impl;
  Params params;
  std::vector<int> in_q;               // per input port; -1 when unconnected
  std::vector<std::vector<int>> out_q;  // per output port
  std::vector<std::vector<std::function<void(const Packet&)>>> observers;  // per output port
  std::unique_ptr<ProcessContext> ctx;
  bool source = false, io = false;
  bool opened = false, running = false, finished = false;
  std::uint64_t running_seq = 0;
  Clock::time_point started;
  int topo = 0;
  LatencyRecord lat_us;
  std::uint64_t processed = 0, errors = 0;
  double emit_time = 0;  // sources: when the last process() returned
  float cpu_us = -1;     // the last process() call's CPU time on its thread (RunOptions::cpu_time), else -1
  bool emitted_any = false;
  std::uint64_t last_emitted = 0;
  int source_gate = -1;  // sources under RunOptions::max_in_flight
  std::string who() const { return "node '" + cfg->id + "' (" + cfg->type + ")"; }
  std::string label;  // who(), kept for the crash report (CrashScope)
};

// A node's runtime fields from its entry and its type's spec (its implementation is not constructed yet).
void init_node(RtNode& n, const NodeConfig& cfg, const NodeSpec& spec) {
  n.cfg = &cfg;
  n.spec = std::make_unique<const NodeSpec>(spec);
  n.source = spec.is_source();
  n.io = spec.blocking_io;
  n.ctx = std::make_unique<ProcessContext>(*n.spec, cfg.id);
  n.params = resolve_params(cfg, spec);
  n.label = n.who();
}

// Constructs the node's implementation and opens it. The error, or "" when it opened (then n.opened is set).
std::string open_node(RtNode& n, const Registry& registry) {
  std::string err;
  try {
    CrashScope in_node(n.label.c_str(), "open()");
    n.impl = registry.find(n.cfg->type)->factory();
    Status st = n.impl->open(n.params);
    if (st.is_error()) err = st.message();
  } catch (const std::exception& e) {
    err = std::string("exception: ") + e.what();
  } catch (...) {
    err = "unknown exception";
  }
  n.opened = err.empty();
  return err;
}

}  // namespace

struct Graph::Impl : std::enable_shared_from_this<Graph::Impl> {
  GraphConfig cfg;
  std::vector<RtNode> nodes;
  std::vector<int> order;  // topological
  std::vector<Queue> queues;
  std::vector<Gate> gates;

  std::mutex mu;
  std::condition_variable cv;
  std::atomic<bool> stop_requested{false};
  bool draining = false;  // sources stop; queued frames finish
  std::optional<std::uint64_t> cutoff;  // after an on_error: stop, frames from this one on are discarded
  bool halted = false;    // a stall: nothing new starts
  bool done = false;
  bool ran = false;
  bool cpu_time = false;  // RunOptions::cpu_time, set before the workers start
  int running = 0;
  Clock::time_point last_progress;
  RunResult result;
  double wall_s = 0;
  bool over = false;  // run() has returned
  // The caller's observers are never called once run() has returned: a node stuck past the stall timeout that comes
  // back later would call them on state the caller may have freed. Lock-free (the observers run outside `mu`): a
  // thread counts itself in `observing` and then reads `observers_closed`; run() sets `observers_closed` and then
  // waits for `observing` to reach 0 (sequentially consistent: one of the two sees the other).
  std::atomic<bool> observers_closed{false};
  std::atomic<int> observing{0};

  // Observers by stream name, kept so a reconfigured graph can attach them to its new producers.
  struct Observer {
    std::string stream;
    std::function<void(const Packet&)> fn;
  };
  std::vector<Observer> observed;
  std::optional<int> max_in_flight;  // RunOptions::max_in_flight of the run (its gates are rebuilt on a swap)
  bool io_thread = false;            // run_threads started a thread for blocking-I/O nodes

  // A pending reconfigure(): the sources pause until the graph is drained, then check_end() swaps.
  struct Swap {
    GraphConfig cfg;
    const Registry* registry = nullptr;
    bool done = false, ok = false;
    std::string error;
    SwapReport report;
  };
  std::shared_ptr<Swap> swap;
  std::condition_variable swap_cv;

  // --- all below run with `mu` held ---

  bool outputs_have_room(const RtNode& n) const {
    for (auto& ports : n.out_q)
      for (int q : ports) {
        const Queue& Q = queues[q];
        if (Q.policy == QueuePolicy::Block && static_cast<int>(Q.items.size()) >= Q.capacity) return false;
      }
    return true;
  }

  void finish(RtNode& n) {
    if (n.finished) return;
    n.finished = true;
    for (auto& ports : n.out_q)
      for (int q : ports) queues[q].closed = true;
  }

  // Aligns the heads of the input queues on one sequence number, dropping packets that can never be
  // matched (a frame dropped on one input is dropped on all). True when a full set is at the heads.
  bool inputs_aligned(RtNode& n) {
    for (;;) {
      std::uint64_t target = 0;
      bool any_empty = false;
      for (int q : n.in_q) {
        if (q < 0) continue;
        Queue& Q = queues[q];
        if (!Q.items.empty()) {
          target = std::max(target, Q.items.front().seq());
        } else if (Q.closed) {
          // No complete set can ever form again.
          for (int q2 : n.in_q)
            if (q2 >= 0) {
              queues[q2].unmatched += queues[q2].items.size();
              queues[q2].items.clear();
            }
          finish(n);
          return false;
        } else {
          target = std::max(target, Q.bound);
          any_empty = true;
        }
      }
      bool dropped = false;
      for (int q : n.in_q) {
        if (q < 0) continue;
        Queue& Q = queues[q];
        while (!Q.items.empty() && Q.items.front().seq() < target) {
          Q.items.pop_front();
          ++Q.unmatched;
          dropped = true;
        }
        if (Q.items.empty()) any_empty = true;
      }
      if (!any_empty) return true;
      if (!dropped) return false;
    }
  }

  void purge_after_cutoff(RtNode& n) {
    for (int q : n.in_q) {
      if (q < 0) continue;
      auto& items = queues[q].items;
      while (!items.empty() && items.back().seq() >= *cutoff) {
        items.pop_back();
        ++queues[q].dropped;
      }
    }
  }

  bool ready(RtNode& n) {
    if (n.running || n.finished || halted) return false;
    if (cutoff && !n.source) purge_after_cutoff(n);
    if (n.source) {
      if (draining) {
        finish(n);
        return false;
      }
      if (swap) return false;  // a reconfigure() waits for the graph to drain
      if (n.source_gate >= 0 && gates[n.source_gate].full()) return false;
      return outputs_have_room(n);
    }
    if (!inputs_aligned(n)) return false;
    for (int q : n.in_q)
      if (q >= 0 && queues[q].gate >= 0 && gates[queues[q].gate].full()) return false;
    return outputs_have_room(n);
  }

  // Pops the aligned inputs into the node's context and marks it running.
  void take(RtNode& n) {
    ProcessContext& ctx = *n.ctx;
    if (!n.source) {
      std::uint64_t seq = 0;
      double ts = 0;
      bool first = true;
      for (std::size_t i = 0; i < n.in_q.size(); ++i) {
        int q = n.in_q[i];
        if (q < 0) continue;
        Queue& Q = queues[q];
        ctx.inputs()[i] = std::move(Q.items.front());
        Q.items.pop_front();
        if (first) {
          seq = ctx.inputs()[i].seq();
          ts = ctx.inputs()[i].timestamp();
          first = false;
        }
        if (Q.gate >= 0) gates[Q.gate].seqs.insert(seq);
      }
      ctx.reset(seq, ts);
    } else {
      ctx.reset(ctx.seq(), ctx.timestamp());
    }
    n.running = true;
    n.running_seq = ctx.seq();
    n.started = Clock::now();
    ++running;
  }

  void push(RtNode& n, std::size_t port, const Packet& p) {
    for (int q : n.out_q[port]) {
      Queue& Q = queues[q];
      ++Q.pushed;
      if (Q.policy == QueuePolicy::DropOldest && static_cast<int>(Q.items.size()) >= Q.capacity) {
        Q.items.pop_front();
        ++Q.dropped;
      } else if (Q.policy == QueuePolicy::Latest) {
        drop_unawaited(Q);
      }
      Q.items.push_back(p);
      Q.max_depth = std::max(Q.max_depth, Q.items.size());
      Q.bound = std::max(Q.bound, p.seq() + 1);
    }
  }

  // `latest`: newest wins, except a frame the consumer still awaits from another branch. At a join (the results
  // writer's `latest` frame beside the gesture computed from that frame) the queued frame whose other half is being
  // worked on inside another `latest` region the consumer belongs to stays, so the join finds it when the other half
  // arrives; dropping it lost every result computed while newer frames came in. At most one such frame per region.
  void drop_unawaited(Queue& Q) {
    for (auto it = Q.items.begin(); it != Q.items.end();) {
      const std::uint64_t seq = it->seq();
      const bool awaited = std::any_of(gates.begin(), gates.end(), [&](const Gate& g) {
        return g.queue >= 0 && g.queue != Q.gate && g.region[static_cast<std::size_t>(Q.consumer)] && g.seqs.count(seq);
      });
      if (awaited) {
        ++it;
      } else {
        it = Q.items.erase(it);
        ++Q.dropped;
      }
    }
  }

  // The smallest sequence number node `n` can still form an input set for: a queued packet below it can never be
  // matched (inputs_aligned drops it when the node is next considered).
  std::uint64_t align_target(const RtNode& n) const {
    std::uint64_t target = 0;
    for (int q : n.in_q)
      if (q >= 0) target = std::max(target, queues[q].items.empty() ? queues[q].bound : queues[q].items.front().seq());
    return target;
  }

  // A node that is not running emits nothing below the smallest sequence number waiting at (or still to come to)
  // its inputs: raise its outputs' bounds to that, so a frame dropped upstream (a failure, a gate) is known to be
  // gone at a join further down, not only once a later frame reaches it.
  void propagate_bounds() {
    for (int i : order) {
      RtNode& n = nodes[static_cast<std::size_t>(i)];
      if (n.source || n.running) continue;
      std::optional<std::uint64_t> b;
      for (int q : n.in_q)
        if (q >= 0) {
          const Queue& Q = queues[q];
          const std::uint64_t v = Q.items.empty() ? Q.bound : Q.items.front().seq();
          b = b ? std::min(*b, v) : v;
        }
      if (!b) continue;
      for (auto& ports : n.out_q)
        for (int q : ports) queues[q].bound = std::max(queues[q].bound, *b);
    }
  }

  void update_gates() {
    if (gates.empty()) return;
    propagate_bounds();
    for (auto& g : gates) {
      for (auto it = g.seqs.begin(); it != g.seqs.end();) {
        const std::uint64_t seq = *it;
        bool in_flight = false;
        for (std::size_t i = 0; i < nodes.size() && !in_flight; ++i)
          if (g.region[i] && nodes[i].running && nodes[i].running_seq == seq) in_flight = true;
        for (auto& Q : queues) {
          if (in_flight) break;
          // Queued inside the region, or (a source's gate) at its entry; not a packet that can never be matched.
          if (Q.producer >= 0 && (g.region[Q.producer] || Q.producer == g.source) &&
              seq >= align_target(nodes[Q.consumer]))
            for (auto& p : Q.items)
              if (p.seq() == seq) {
                in_flight = true;
                break;
              }
        }
        it = in_flight ? std::next(it) : g.seqs.erase(it);
      }
    }
  }

  // The path of the frame so far (the union of the inputs' paths) plus this node's call.
  std::shared_ptr<const std::vector<TraceEntry>> make_trace(const RtNode& n, double& origin) {
    auto t = std::make_shared<std::vector<TraceEntry>>();
    std::size_t cap = 1;
    for (const Packet& in : n.ctx->inputs()) cap += in.trace().size();
    t->reserve(cap);
    origin = 0;
    for (const Packet& in : n.ctx->inputs()) {
      if (in.empty()) continue;
      if (origin == 0 || (in.origin() > 0 && in.origin() < origin)) origin = in.origin();
      for (const TraceEntry& e : in.trace())
        if (std::none_of(t->begin(), t->end(), [&](const TraceEntry& x) { return x.node == e.node; })) t->push_back(e);
    }
    if (n.source) origin = n.emit_time;
    t->push_back({n.cfg->id, n.lat_us.last(), n.cpu_us});
    return t;
  }

  void complete(RtNode& n, Status st) {
    n.running = false;
    --running;
    ++n.processed;
    ProcessContext& ctx = *n.ctx;
    bool emitted_any = false;
    if (st.is_error()) {
      ++n.errors;
      // A source fails on the frame it was trying to make: the one after the last it emitted.
      const std::uint64_t frame = n.source ? (n.emitted_any ? n.last_emitted + 1 : 0) : ctx.seq();
      std::string msg = n.who() + " failed on frame " + std::to_string(frame) + ": " + st.message();
      result.errors.push_back(msg);
      result.node_errors.push_back({n.cfg->id, frame, st.message(), n.cfg->on_error == ErrorPolicy::Skip});
      if (n.cfg->on_error == ErrorPolicy::Skip) {
        log().warn("{} (on_error: skip, frame dropped)", msg);
      } else {
        log().error("{} (on_error: stop, stopping the graph)", msg);
        if (result.stop_reason.empty()) result.stop_reason = msg;
        result.ok = false;
        // Frames before this one finish their way through the graph; this one and later ones are discarded.
        if (!cutoff || frame < *cutoff) cutoff = frame;
        draining = true;
      }
      for (auto& o : ctx.outputs()) o = Packet();
    } else {
      for (std::size_t k = 0; k < ctx.outputs().size(); ++k)
        if (!ctx.outputs()[k].empty()) {
          n.last_emitted = std::max(n.emitted_any ? n.last_emitted : 0, ctx.outputs()[k].seq());
          n.emitted_any = true;
          push(n, k, ctx.outputs()[k]);
          emitted_any = true;
          ctx.outputs()[k] = Packet();
        }
    }
    if (emitted_any && n.source_gate >= 0) gates[n.source_gate].seqs.insert(n.last_emitted);
    for (auto& in : ctx.inputs()) in = Packet();
    // Whatever was emitted, nothing at or before this frame will come from this node any more.
    if (!n.source || emitted_any)
      for (auto& ports : n.out_q)
        for (int q : ports) queues[q].bound = std::max(queues[q].bound, ctx.seq() + 1);
    if (st.is_end_of_stream()) {
      if (n.source)
        finish(n);
    }
    if (ctx.stop_requested()) {
      log().info("{} asked the graph to stop", n.who());
      draining = true;
    }
    last_progress = Clock::now();
    update_gates();
  }

  bool all_finished() const {
    return std::all_of(nodes.begin(), nodes.end(), [](const RtNode& n) { return n.finished; });
  }

  // The highest ready node in topological order (downstream first keeps queues short).
  RtNode* pick(int thread_class /* 0 pool, 1 io, 2 any */) {
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
      RtNode& n = nodes[*it];
      if (thread_class == 0 && n.io) continue;
      if (thread_class == 1 && !n.io) continue;
      if (ready(n)) return &n;
    }
    return nullptr;
  }

  std::string queue_report() const {
    std::string s;
    for (auto& Q : queues) {
      bool full = static_cast<int>(Q.items.size()) >= Q.capacity;
      if (!full) continue;
      if (!s.empty()) s += ", ";
      s += "'" + Q.stream + "' -> node '" + nodes[Q.consumer].cfg->id + "' " + std::to_string(Q.items.size()) + "/" +
           std::to_string(Q.capacity);
    }
    return s.empty() ? "no queue is full" : "full queues: " + s;
  }

  void report_stall(const std::string& what) {
    std::string msg = what + "; " + queue_report();
    log().error("{}", msg);
    result.ok = false;
    result.stalled = true;
    if (result.stop_reason.empty()) result.stop_reason = msg;
    halted = true;
  }

  // True when the run is over (or cannot go on).
  bool check_end() {
    if (running > 0) return false;
    if (halted || all_finished()) {
      end_swap("the run ended before the graph could be swapped");
      return true;
    }
    // Nothing running and nothing ready: nothing will ever change. A scan may itself finish nodes whose inputs
    // closed (one per scan, since it runs downstream first), so scan until that settles.
    for (;;) {
      auto finished_before = std::count_if(nodes.begin(), nodes.end(), [](const RtNode& n) { return n.finished; });
      if (pick(2)) return false;
      auto finished_after = std::count_if(nodes.begin(), nodes.end(), [](const RtNode& n) { return n.finished; });
      if (finished_after == finished_before) break;
    }
    if (swap && !all_finished()) {  // drained: nothing runs, nothing can
      do_swap();
      return false;
    }
    {
      if (all_finished()) {
        end_swap("the run ended before the graph could be swapped");
        return true;
      }
      std::string waiting;
      for (auto& n : nodes)
        if (!n.finished) waiting += (waiting.empty() ? "" : ", ") + ("'" + n.cfg->id + "'");
      report_stall("graph stalled: no node can run (waiting: " + waiting + ")");
      return true;
    }
    return false;
  }

  // Answers a pending reconfigure() that cannot happen any more.
  void end_swap(const std::string& why) {
    if (!swap) return;
    swap->done = true;
    swap->ok = false;
    swap->error = why;
    swap.reset();
    swap_cv.notify_all();
  }

  // Builds the queues between the nodes of `cfg` (every node's spec set, its in_q/out_q sized), the topological
  // order and the gates of `latest` streams and of max_in_flight.
  void wire() {
    const auto& C = cfg;
    const GraphModel model = GraphModel::build(C);
    queues.clear();
    gates.clear();
    for (auto& n : nodes) {
      n.in_q.assign(n.spec->inputs.size(), -1);
      n.out_q.assign(n.spec->outputs.size(), {});
      n.observers.assign(n.spec->outputs.size(), {});
      n.source_gate = -1;
    }
    for (std::size_t i = 0; i < C.nodes.size(); ++i) {
      RtNode& n = nodes[i];
      for (auto& b : n.cfg->inputs) {
        auto it = model.producer.find(b.stream);
        if (it == model.producer.end()) continue;
        const int pn = it->second.node;
        const int pport = nodes[pn].spec->output_index(C.nodes[pn].outputs[it->second.binding].tag);
        Queue Q;
        Q.stream = b.stream;
        Q.producer = pn;
        Q.consumer = static_cast<int>(i);
        Q.port = n.spec->input_index(b.tag);
        const auto& pspec = nodes[pn].spec->outputs[pport];
        const StreamConfig* sc = C.find_stream(b.stream);
        Q.policy = sc && sc->policy ? *sc->policy : pspec.default_policy.value_or(QueuePolicy::Block);
        Q.capacity = Q.policy == QueuePolicy::Latest ? 1 : (sc && sc->capacity ? *sc->capacity : kDefaultQueueCapacity);
        int qi = static_cast<int>(queues.size());
        n.in_q[Q.port] = qi;
        nodes[pn].out_q[pport].push_back(qi);
        queues.push_back(std::move(Q));
      }
    }
    order = model.order;
    for (std::size_t k = 0; k < order.size(); ++k) nodes[order[k]].topo = static_cast<int>(k);
    // Gates: the region of a `latest` stream is its consumer and everything downstream of it.
    for (std::size_t qi = 0; qi < queues.size(); ++qi) {
      if (queues[qi].policy != QueuePolicy::Latest) continue;
      Gate gt;
      gt.queue = static_cast<int>(qi);
      gt.region = downstream({queues[qi].consumer});
      queues[qi].gate = static_cast<int>(gates.size());
      gates.push_back(std::move(gt));
    }
    if (max_in_flight && *max_in_flight > 0) add_source_gates(static_cast<std::size_t>(*max_in_flight));
    for (auto& o : observed) attach(o);
  }

  bool attach(const Observer& o) {
    for (auto& n : nodes)
      for (auto& b : n.cfg->outputs)
        if (b.stream == o.stream) {
          n.observers[n.spec->output_index(b.tag)].push_back(o.fn);
          return true;
        }
    return false;
  }

  static bool same_node(const NodeConfig& a, const NodeConfig& b) {
    if (a.id != b.id || a.type != b.type || a.on_error != b.on_error || a.params.size() != b.params.size() ||
        a.inputs.size() != b.inputs.size() || a.outputs.size() != b.outputs.size())
      return false;
    for (auto ia = a.params.begin(), ib = b.params.begin(); ia != a.params.end(); ++ia, ++ib)
      if (ia->first != ib->first || YAML::Dump(ia->second.value) != YAML::Dump(ib->second.value)) return false;
    auto same_ports = [](const std::vector<PortBinding>& x, const std::vector<PortBinding>& y) {
      for (std::size_t i = 0; i < x.size(); ++i)
        if (x[i].tag != y[i].tag || x[i].stream != y[i].stream) return false;
      return true;
    };
    return same_ports(a.inputs, b.inputs) && same_ports(a.outputs, b.outputs);
  }

  // The swap itself, with the graph drained (nothing running, nothing ready, the sources paused).
  void do_swap() {
    Swap& S = *swap;
    const GraphConfig& next = S.cfg;
    std::vector<int> from(next.nodes.size(), -1);
    std::vector<bool> kept(nodes.size(), false);
    for (std::size_t i = 0; i < next.nodes.size(); ++i)
      for (std::size_t j = 0; j < nodes.size(); ++j)
        if (nodes[j].cfg->id == next.nodes[i].id && same_node(*nodes[j].cfg, next.nodes[i])) {
          from[i] = static_cast<int>(j);
          kept[j] = true;
        }
    auto refuse = [&](const std::string& why) {
      end_swap(why);
      cv.notify_all();  // the sources may go on
    };
    for (std::size_t j = 0; j < nodes.size(); ++j)
      if (nodes[j].source && !kept[j])
        return refuse(nodes[j].who() + " is a source and it changed or is gone: the source cannot be swapped while "
                                        "it runs (restart the run to use the new one)");
    for (std::size_t i = 0; i < next.nodes.size(); ++i) {
      const NodeTypeInfo* info = S.registry->find(next.nodes[i].type);
      if (!info) return refuse("node '" + next.nodes[i].id + "': unknown node type '" + next.nodes[i].type + "'");
      if (from[i] < 0 && info->spec.is_source())
        return refuse("node '" + next.nodes[i].id + "' is a new source: sources cannot be added while the graph runs");
    }
    // Build and open the new nodes first: when one fails, the old graph is still whole.
    std::vector<RtNode> fresh(next.nodes.size());
    std::vector<int> opened;
    const GraphModel model = GraphModel::build(next);
    for (int i : model.order) {
      if (from[i] >= 0) continue;
      RtNode& n = fresh[i];
      init_node(n, next.nodes[i], S.registry->find(next.nodes[i].type)->spec);
      n.io = n.io && io_thread;  // without an I/O thread (none at the start) the pool runs it
      const std::string err = open_node(n, *S.registry);
      if (!err.empty()) {
        for (int k : opened) try {
            fresh[k].impl->close();
          } catch (...) {
          }
        return refuse(n.who() + ": open failed: " + err);
      }
      opened.push_back(i);
    }
    SwapReport rep;
    for (auto& n : nodes)
      if (n.source && n.emitted_any) rep.from_frame = std::max(rep.from_frame, n.last_emitted + 1);
    for (int j : order) {  // close what goes, in the old order
      RtNode& n = nodes[j];
      if (kept[j]) continue;
      (std::any_of(next.nodes.begin(), next.nodes.end(), [&](const NodeConfig& c) { return c.id == n.cfg->id; })
           ? rep.rebuilt
           : rep.removed)
          .push_back(n.cfg->id);
      if (!n.opened) continue;
      try {
        Status st = n.impl->close();
        if (st.is_error()) log().warn("{}: close failed: {}", n.who(), st.message());
      } catch (const std::exception& e) {
        log().warn("{}: close failed: {}", n.who(), e.what());
      }
    }
    for (std::size_t i = 0; i < next.nodes.size(); ++i) {
      if (from[i] >= 0) {
        fresh[i] = std::move(nodes[from[i]]);
        rep.kept.push_back(next.nodes[i].id);
      } else if (std::find(rep.rebuilt.begin(), rep.rebuilt.end(), next.nodes[i].id) == rep.rebuilt.end()) {
        rep.added.push_back(next.nodes[i].id);
      }
    }
    cfg = std::move(S.cfg);
    for (std::size_t i = 0; i < fresh.size(); ++i) fresh[i].cfg = &cfg.nodes[i];
    nodes = std::move(fresh);
    wire();
    for (auto& Q : queues) Q.bound = rep.from_frame;  // nothing before this frame comes any more
    S.report = std::move(rep);
    S.ok = S.done = true;
    swap.reset();
    last_progress = Clock::now();
    swap_cv.notify_all();
    cv.notify_all();
  }

  // Runs one node's process() without the lock.
  Status execute(RtNode& n) {
    Status st;
    timespec c0{};
    if (cpu_time) clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
    auto t0 = Clock::now();
    try {
      CrashScope in_node(n.label.c_str(), "process()");
      st = n.impl->process(*n.ctx);
    } catch (const std::exception& e) {
      st = Status::error(std::string("exception: ") + e.what());
    } catch (...) {
      st = Status::error("unknown exception");
    }
    auto t1 = Clock::now();
    n.lat_us.add(std::chrono::duration<float, std::micro>(t1 - t0).count());
    if (cpu_time) {
      timespec c1{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
      n.cpu_us = static_cast<float>(double(c1.tv_sec - c0.tv_sec) * 1e6 + double(c1.tv_nsec - c0.tv_nsec) / 1e3);
    }
    if (n.source) n.emit_time = std::chrono::duration<double>(t1.time_since_epoch()).count();
    if (!st.is_error()) {
      auto& outs = n.ctx->outputs();
      std::shared_ptr<const std::vector<TraceEntry>> trace;
      double origin = 0;
      bool observed = false;
      for (std::size_t k = 0; k < outs.size(); ++k)
        if (!outs[k].empty()) {
          if (!trace) trace = make_trace(n, origin);
          outs[k].set_trace(trace, origin);
          observed = observed || !n.observers[k].empty();
        }
      if (observed) {
        observing.fetch_add(1);
        if (!observers_closed.load())
          for (std::size_t k = 0; k < outs.size(); ++k)
            if (!outs[k].empty())
              for (auto& fn : n.observers[k]) fn(outs[k]);
        observing.fetch_sub(1);
      }
    }
    return st;
  }

  // run() is returning: no observer starts any more, and one under way (a stuck node's, back just now) is waited
  // for, up to 2 s (an observer that blocks longer is the caller's bug: a warning, and run() returns).
  void close_observers() {
    observers_closed.store(true);
    const auto deadline = Clock::now() + std::chrono::seconds(2);
    while (observing.load() > 0 && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (observing.load() > 0) log().warn("graph: an observer is still running 2 s after the run ended");
  }

  void worker(int thread_class) {
    std::unique_lock lk(mu);
    while (!done) {
      if (stop_requested.load()) draining = true;
      RtNode* n = pick(thread_class);
      if (n) {
        take(*n);
        lk.unlock();
        Status st = execute(*n);
        lk.lock();
        complete(*n, st);
        cv.notify_all();
        continue;
      }
      cv.wait_for(lk, std::chrono::milliseconds(20));
    }
  }

  // The nodes reachable from `stack` along the queues (themselves included), as a mask over `nodes`.
  std::vector<bool> downstream(std::vector<int> stack) const {
    std::vector<bool> region(nodes.size(), false);
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      if (region[u]) continue;
      region[u] = true;
      for (auto& ports : nodes[u].out_q)
        for (int q : ports) stack.push_back(queues[q].consumer);
    }
    return region;
  }

  // RunOptions::max_in_flight: every source waits while that many of its frames are anywhere downstream of it.
  void add_source_gates(std::size_t limit) {
    for (std::size_t si = 0; si < nodes.size(); ++si) {
      if (!nodes[si].source) continue;
      Gate gt;
      gt.source = static_cast<int>(si);
      gt.limit = limit;
      std::vector<int> consumers;
      for (auto& ports : nodes[si].out_q)
        for (int q : ports) consumers.push_back(queues[q].consumer);
      gt.region = downstream(std::move(consumers));
      nodes[si].source_gate = static_cast<int>(gates.size());
      gates.push_back(std::move(gt));
    }
  }

  // threads: 0 — one thread runs every node in topological order (deterministic); the calling thread supervises it
  // like run_threads does, so a node stuck in process() is reported after stall_timeout and run() returns (the
  // stuck thread is detached) instead of the whole command hanging until a second signal kills it.
  void run_inline_supervised(double stall_timeout) {
    auto self = shared_from_this();
    auto finished = std::make_shared<bool>(false);  // shared: a detached thread may set it after run() returned
    std::thread t([self, finished] {
      self->run_inline();
      std::lock_guard lk(self->mu);
      *finished = true;
      self->cv.notify_all();
    });
    std::unique_lock lk(mu);
    while (!*finished) {
      cv.wait_for(lk, std::chrono::milliseconds(20));
      if (*finished) break;
      if (stop_requested.load()) draining = true;
      if (check_stalled(stall_timeout)) break;
    }
    const bool stuck = !*finished;
    lk.unlock();
    if (stuck) {
      t.detach();  // it holds the Impl (and `finished`) alive while it is inside process()
    } else {
      t.join();
    }
  }

  // A node in process() for longer than the stall timeout: report it and stop. True when it did.
  bool check_stalled(double stall_timeout) {
    const double idle = std::chrono::duration<double>(Clock::now() - last_progress).count();
    if (running == 0 || idle <= stall_timeout) return false;
    std::string who;
    for (auto& n : nodes)
      if (n.running) {
        double t = std::chrono::duration<double>(Clock::now() - n.started).count();
        who += fmt::format("{}{} has been in process() for {:.1f} s on frame {}", who.empty() ? "" : ", ", n.who(), t,
                           n.running_seq);
      }
    report_stall(fmt::format("graph made no progress for {:.1f} s (stall_timeout {} s): {}", idle, stall_timeout, who));
    done = true;
    return true;
  }

  void run_inline() {
    std::unique_lock lk(mu);
    for (;;) {
      if (stop_requested.load()) draining = true;
      if (halted) break;
      RtNode* n = pick(2);
      if (!n) {
        if (check_end()) break;
        continue;
      }
      take(*n);
      lk.unlock();
      Status st = execute(*n);
      lk.lock();
      complete(*n, st);
    }
  }

  void run_threads(int nthreads, double stall_timeout) {
    warm_opencv_expressions();
    bool any_io = std::any_of(nodes.begin(), nodes.end(), [](const RtNode& n) { return n.io; });
    std::vector<std::thread> threads;
    // Each thread holds the state alive: a thread stuck in a node's process() may outlive run().
    auto self = shared_from_this();
    for (int i = 0; i < nthreads; ++i) threads.emplace_back([self] { self->worker(0); });
    if (any_io) threads.emplace_back([self] { self->worker(1); });
    {
      std::lock_guard lk(mu);
      io_thread = any_io;
    }
    {
      std::unique_lock lk(mu);
      while (!done) {
        cv.wait_for(lk, std::chrono::milliseconds(20));
        if (stop_requested.load()) draining = true;
        if (check_end()) {
          done = true;
          break;
        }
        if (check_stalled(stall_timeout)) break;
      }
      cv.notify_all();
    }
    // A node stuck in process() keeps its thread; detach it (it holds the Impl alive) rather than hang here.
    std::unique_lock lk(mu);
    auto deadline = Clock::now() + std::chrono::milliseconds(200);
    while (running > 0 && Clock::now() < deadline) cv.wait_for(lk, std::chrono::milliseconds(10));
    bool stuck = running > 0;
    lk.unlock();
    for (auto& t : threads) {
      if (stuck)
        t.detach();
      else
        t.join();
    }
  }
};

Graph::Graph() : impl_(std::make_shared<Impl>()) {}

Graph::~Graph() = default;

std::unique_ptr<Graph> Graph::create(const GraphConfig& cfg, const Registry& registry, Diagnostics& diag) {
  std::unique_ptr<Graph> g(new Graph());
  Impl& I = *g->impl_;
  I.cfg = cfg;
  const auto& C = I.cfg;
  I.nodes.resize(C.nodes.size());
  for (std::size_t i = 0; i < C.nodes.size(); ++i) {
    const NodeConfig& c = C.nodes[i];
    const NodeTypeInfo* info = registry.find(c.type);
    if (!info) {
      diag.error(c.type_loc, "node '" + c.id + "': unknown node type '" + c.type + "'");
      return nullptr;
    }
    init_node(I.nodes[i], c, info->spec);
  }
  I.wire();
  // Open in topological order; on failure close what was opened.
  for (int i : I.order) {
    RtNode& n = I.nodes[i];
    const std::string err = open_node(n, registry);
    if (!err.empty()) {
      diag.error(n.cfg->loc, n.who() + ": open failed: " + err);
      for (int j : I.order) {
        if (I.nodes[j].opened) try {
            I.nodes[j].impl->close();
          } catch (...) {
          }
      }
      return nullptr;
    }
  }
  return g;
}

bool Graph::observe(const std::string& stream, std::function<void(const Packet&)> fn) {
  Impl& I = *impl_;
  std::lock_guard lk(I.mu);
  Impl::Observer o{stream, std::move(fn)};
  if (!I.attach(o)) return false;
  I.observed.push_back(std::move(o));
  return true;
}

bool Graph::reconfigure(const GraphConfig& next, const Registry& registry, Diagnostics& diag, SwapReport* report) {
  Impl& I = *impl_;
  auto s = std::make_shared<Impl::Swap>();
  s->cfg = next;
  s->registry = &registry;
  std::unique_lock lk(I.mu);
  const SourceLoc where{next.file, 0, 0};
  if (I.over) {
    diag.error(where, "the run has ended: there is no graph to swap");
    return false;
  }
  if (I.swap) {
    diag.error(where, "another reconfigure() is under way");
    return false;
  }
  I.swap = s;
  I.cv.notify_all();
  I.swap_cv.wait(lk, [&] { return s->done; });
  if (!s->ok) {
    diag.error(where, s->error);
    return false;
  }
  if (report) *report = s->report;
  return true;
}

void Graph::stop() { impl_->stop_requested.store(true); }

RunResult Graph::run(const RunOptions& opts) {
  Impl& I = *impl_;
  if (I.ran) {
    RunResult r;
    r.ok = false;
    r.stop_reason = "Graph::run called twice";
    return r;
  }
  I.ran = true;
  I.cpu_time = opts.cpu_time;
  if (opts.max_in_flight && *opts.max_in_flight > 0) {
    std::lock_guard lk(I.mu);
    I.max_in_flight = opts.max_in_flight;
    I.add_source_gates(static_cast<std::size_t>(*opts.max_in_flight));
  }
  int threads = opts.threads.value_or(I.cfg.threads);
  if (threads < 0) threads = std::max(1u, std::thread::hardware_concurrency());
  double stall = opts.stall_timeout_s.value_or(I.cfg.stall_timeout_s);
  auto t0 = Clock::now();
  I.last_progress = t0;
  if (threads == 0)
    I.run_inline_supervised(stall);
  else
    I.run_threads(threads, stall);
  I.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  I.close_observers();
  std::lock_guard lk(I.mu);
  I.over = true;
  I.end_swap("the run ended before the graph could be swapped");
  for (int i : I.order) {
    RtNode& n = I.nodes[i];
    if (!n.opened || n.running) continue;  // a node still in process() is not closed under its feet
    try {
      CrashScope in_node(n.label.c_str(), "close()");
      Status st = n.impl->close();
      if (st.is_error()) {
        I.result.errors.push_back(n.who() + ": close failed: " + st.message());
        I.result.ok = false;
      }
    } catch (const std::exception& e) {
      I.result.errors.push_back(n.who() + ": close failed: " + e.what());
      I.result.ok = false;
    }
    n.opened = false;
  }
  return I.result;
}

GraphStats Graph::stats() const {
  Impl& I = *impl_;
  std::lock_guard lk(I.mu);
  GraphStats s;
  s.wall_s = I.wall_s;
  for (int i : I.order) {
    const RtNode& n = I.nodes[i];
    NodeStats ns;
    ns.id = n.cfg->id;
    ns.type = n.cfg->type;
    ns.processed = n.processed;
    ns.errors = n.errors;
    ns.latency = n.lat_us.summary();
    s.nodes.push_back(std::move(ns));
  }
  for (auto& Q : I.queues) {
    StreamStats ss;
    ss.stream = Q.stream;
    ss.consumer = I.nodes[Q.consumer].cfg->id;
    ss.policy = Q.policy;
    ss.capacity = Q.capacity;
    ss.pushed = Q.pushed;
    ss.dropped = Q.dropped;
    ss.unmatched = Q.unmatched;
    ss.max_depth = Q.max_depth;
    s.streams.push_back(std::move(ss));
  }
  return s;
}

std::string GraphStats::table() const {
  std::ostringstream o;
  std::size_t w = 4;
  for (auto& n : nodes) w = std::max(w, n.id.size());
  std::size_t wt = 4;
  for (auto& n : nodes) wt = std::max(wt, n.type.size());
  o << std::left << std::setw(static_cast<int>(w) + 2) << "node" << std::setw(static_cast<int>(wt) + 2) << "type"
    << std::right << std::setw(9) << "calls" << std::setw(8) << "errors" << std::setw(12) << "median_us"
    << std::setw(12) << "p99_us" << std::setw(12) << "max_us" << "\n";
  o << std::fixed << std::setprecision(1);
  for (auto& n : nodes)
    o << std::left << std::setw(static_cast<int>(w) + 2) << n.id << std::setw(static_cast<int>(wt) + 2) << n.type
      << std::right << std::setw(9) << n.latency.count << std::setw(8) << n.errors << std::setw(12)
      << n.latency.median_us << std::setw(12) << n.latency.p99_us << std::setw(12) << n.latency.max_us << "\n";
  if (!streams.empty()) {
    std::size_t ws = 18;
    for (auto& s : streams) ws = std::max(ws, s.stream.size() + s.consumer.size() + 4);
    o << "\n"
      << std::left << std::setw(static_cast<int>(ws) + 2) << "stream -> consumer" << std::setw(13) << "policy"
      << std::right << std::setw(9) << "pushed" << std::setw(9) << "dropped" << std::setw(11) << "unmatched"
      << std::setw(11) << "max_depth" << "\n";
    for (auto& s : streams) {
      std::string name = s.stream + " -> " + s.consumer;
      std::string pol = std::string(queue_policy_name(s.policy)) + "/" + std::to_string(s.capacity);
      o << std::left << std::setw(static_cast<int>(ws) + 2) << name << std::setw(13) << pol << std::right
        << std::setw(9) << s.pushed << std::setw(9) << s.dropped << std::setw(11) << s.unmatched << std::setw(11)
        << s.max_depth << "\n";
    }
  }
  o << std::setprecision(3) << "\nwall time " << wall_s << " s\n";
  return o.str();
}

int share_cores_with_opencv(int threads) {
  int cv_threads = cv::getNumThreads();
  if (threads == 0) return cv_threads;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (threads < 0) threads = cores;  // as Graph::run: one worker per core
  const int room = std::max(1, cores - threads + 1);
  if (room < cv_threads) {
    cv::setNumThreads(room);
    cv_threads = cv::getNumThreads();
  }
  return cv_threads;
}

}  // namespace gf
