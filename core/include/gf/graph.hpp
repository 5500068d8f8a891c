#pragma once
/// @file graph.hpp
/// The runtime: builds the nodes of a validated GraphConfig and runs them on a worker pool with bounded queues.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gf/graph_config.hpp"

namespace gf {

struct LatencySummary {
  std::uint64_t count = 0;
  double median_us = 0, p95_us = 0, p99_us = 0, max_us = 0, mean_us = 0;
};
GF_API LatencySummary summarize_latency(std::vector<float> samples_us);

struct NodeStats {
  std::string id, type;
  std::uint64_t processed = 0, errors = 0;
  LatencySummary latency;
};

struct StreamStats {
  std::string stream, consumer;  ///< consumer node id
  QueuePolicy policy = QueuePolicy::Block;
  int capacity = 0;
  std::uint64_t pushed = 0;
  std::uint64_t dropped = 0;    ///< by the queue policy
  std::uint64_t unmatched = 0;  ///< dropped because another input of the consumer lacked that frame
  std::size_t max_depth = 0;
};

struct GraphStats {
  std::vector<NodeStats> nodes;
  std::vector<StreamStats> streams;
  double wall_s = 0;
  GF_API std::string table() const;  ///< the `--stats` text
};

/// One failed process() call: which node, on which frame, and whether the frame was skipped (on_error: skip).
struct NodeError {
  std::string node;
  std::uint64_t frame = 0;
  std::string message;
  bool skipped = false;
};

struct RunResult {
  bool ok = true;
  bool stalled = false;
  std::vector<std::string> errors;  ///< node errors as reported (also the skipped ones)
  std::vector<NodeError> node_errors;  ///< the same failures of process(), structured
  std::string stop_reason;          ///< why the graph stopped early, if it did
};

struct RunOptions {
  std::optional<int> threads;  ///< overrides the pipeline's `threads:`
  std::optional<double> stall_timeout_s;
  /// Lockstep: a source emits its next frame only while fewer than this many of its frames are anywhere
  /// downstream of it (queued, being processed, or waiting at a join), so a frame's end-to-end time is its own,
  /// not the wait behind frames read ahead. Unset or 0: sources run as far ahead as the queues allow.
  std::optional<int> max_in_flight;
  /// Also measure each process() call's CPU time on its thread (TraceEntry::cpu_us): a node's own
  /// cost, without the time its thread waited for a core. Two clock reads more per call (≈ 0.7 µs here).
  bool cpu_time = false;
};

/// OpenCV's own thread pool beside the graph's: with `threads` workers on C cores, OpenCV keeps at most
/// max(1, C − threads + 1) threads (never more than it had), so the two pools do not oversubscribe the cores.
/// `threads` 0 (one thread runs every node) leaves OpenCV as it is; −1 is one worker per core, as in Graph::run.
/// Process-wide (cv::setNumThreads): call it before other threads use OpenCV, i.e. before Graph::create. Returns
/// OpenCV's thread count after the call.
GF_API int share_cores_with_opencv(int threads);

/// What Graph::reconfigure() did: node ids by what happened to them, and the first frame the new graph sees.
struct SwapReport {
  std::vector<std::string> kept, rebuilt, added, removed;
  std::uint64_t from_frame = 0;
  bool changed() const { return !rebuilt.empty() || !added.empty() || !removed.empty(); }
};

class GF_API Graph {
 public:
  /// Builds (constructs and opens) every node. Errors go to `diag`; returns null on failure.
  static std::unique_ptr<Graph> create(const GraphConfig& cfg, const Registry& registry, Diagnostics& diag);
  ~Graph();
  Graph(const Graph&) = delete;
  Graph& operator=(const Graph&) = delete;

  /// Calls `fn` with every packet on `stream`, on the producer's thread, in order. Before run(). Never after run()
  /// has returned: a node stuck past the stall timeout that comes back later emits to no observer.
  bool observe(const std::string& stream, std::function<void(const Packet&)> fn);

  /// Runs to the end of every source (or an error, or stop()). Closes every node. Call once.
  RunResult run(const RunOptions& opts = {});

  /// Replaces the graph by `next` between two frames while it runs (`run --watch`). The sources pause, the frames
  /// already read finish through the old graph, then: a node whose config is unchanged (id, type, params, ports,
  /// on_error) is kept as it is (open, with its state and stats); a changed or new node is built and opened; a
  /// node no longer there is closed; queues and observers are wired to the new graph and the sources resume. The
  /// sources must be unchanged. `next` must be validated. Blocks until done; on refusal (a changed source, an
  /// open() that fails, a run that ended first) the old graph runs on unchanged and `diag` says why. Call from
  /// another thread than run()'s, before or during run().
  bool reconfigure(const GraphConfig& next, const Registry& registry, Diagnostics& diag, SwapReport* report = nullptr);

  /// Asks the graph to stop: sources stop, queued frames drain. Safe from any thread or a signal handler.
  void stop();

  GraphStats stats() const;

  struct Impl;

 private:
  Graph();
  std::shared_ptr<Impl> impl_;
};

}  // namespace gf
