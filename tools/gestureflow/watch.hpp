#pragma once
// `run --watch`: the running graph follows its YAML files.
#include <atomic>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "gf/graph.hpp"

namespace gf::cli {

/// Polls every file a pipeline was read from (the file, its includes). When one changes (and has stayed unchanged
/// for a moment, so a half-written save is not read), `reread` reads and validates the pipeline again. Valid: the
/// graph is swapped between two frames (Graph::reconfigure) and a line says which nodes were rebuilt from which
/// frame. Invalid: the errors are printed, with file and line, and the old graph runs on. Stops with the run.
class Watcher {
 public:
  using Reread = std::function<bool(gf::GraphConfig& cfg, gf::Diagnostics& diag)>;
  /// `current` is the running graph's config; it is updated after each swap (read it once the Watcher is gone).
  Watcher(gf::Graph& graph, gf::GraphConfig& current, Reread reread, double poll_s = 0.2);
  ~Watcher();  ///< stops and joins
  Watcher(const Watcher&) = delete;
  Watcher& operator=(const Watcher&) = delete;

 private:
  void loop();
  gf::Graph& graph_;
  gf::GraphConfig& current_;
  Reread reread_;
  double poll_s_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// The files a pipeline was read from: its top file and every file a node or stream of it comes from.
std::vector<std::string> pipeline_files(const gf::GraphConfig& cfg);

}  // namespace gf::cli
