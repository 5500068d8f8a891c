#pragma once
#include <functional>
#include <string>
#include <vector>

#include "gf/graph_config.hpp"
#include "gf/graph_model.hpp"

namespace gf {
class Graph;
}

namespace gf::cli {
/// The command's exit codes, defined once: success, a runtime failure, an invalid pipeline or invalid arguments.
constexpr int kExitOk = 0, kExitRuntime = 1, kExitInvalid = 2;
/// A run, train or compare stopped by SIGINT/SIGTERM: 128 + the signal, as a shell reports a killed command (130,
/// 143), after the outputs were closed and left valid.
inline int exit_for_signal(int sig) { return 128 + sig; }

/// An error that ends a subcommand: its exit code and the sentence to print after "error: ".
struct Failure {
  int code;
  std::string message;
};
/// Runs `fn`; a Failure or any other exception becomes "error: ..." on stderr and an exit code (1 for exceptions).
int guarded(const std::function<int()>& fn);

/// A path's extension in lower case, with the dot (".avi"); empty when it has none.
std::string lower_ext(const std::string& path);

/// The source node type that opens `uri`: "SCHEME:ARG" or a bare "SCHEME" by the schemes sources declare, else a
/// path by its extension (or a folder). Sets `arg` to the part the source's arg_param takes. Null when none does;
/// `why` then says what was tried.
const NodeTypeInfo* source_for(const std::string& uri, std::string& arg, std::string& why);

/// `run --source URI`: swaps the pipeline's one frame source (same id and outputs) for the source that opens URI
/// (camera:0, video:F, dataset:D, bag:F, synth-sequence, a file or folder: whatever the loaded sources declare).
/// Prints the error and returns false when it cannot.
bool swap_source(gf::GraphConfig& cfg, const std::string& uri);
/// While alive, SIGINT/SIGTERM ask `graph` to stop (queued frames drain); a second signal kills. Defined once for
/// run, train and compare.
class StopOnSignal {
 public:
  explicit StopOnSignal(gf::Graph* graph);
  ~StopOnSignal();
  /// The signal that asked for the stop (SIGINT, SIGTERM), or 0: work cut short must not look complete.
  static int received();
  /// The graph a signal stops from now on (nullptr: none, only received() is set). If a signal came already, the
  /// new graph is stopped at once.
  static void retarget(gf::Graph* graph);
  static std::string name(int sig);
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
};

/// Parses `file`, swaps the source (`source` non-empty), applies --set overrides, validates against the global
/// registry. Prints every error with a count line; returns false on any.
bool prepare(const std::string& file, const std::vector<std::string>& sets, gf::GraphConfig& cfg,
             const std::string& source = {});
/// The same, quiet: the errors are left in `diag` (sorted); false on any (a --source failure prints its own).
bool read_pipeline(const std::string& file, const std::vector<std::string>& sets, gf::GraphConfig& cfg,
                   const std::string& source, gf::Diagnostics& diag);
/// `run --robot-video FILE`: sets `robot_video` on every node whose type declares that param (the robot
/// backends); with several, FILE gets "-<node id>" before its extension. False (with a message) when none does.
bool set_robot_video(gf::GraphConfig& cfg, const std::string& pipeline, const std::string& file);
/// `run --show`: sets show=true on every node declaring a `show` param (the overlay writers: they also open a
/// live window). False, with an error on stderr, when no node has one.
bool set_show(gf::GraphConfig& cfg, const std::string& pipeline);
}  // namespace gf::cli
