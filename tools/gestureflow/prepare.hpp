#pragma once
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "gf/graph_config.hpp"

namespace gf::cli {
/// An error that ends a subcommand: its exit code and the sentence to print after "error: ".
struct Failure {
  int code;
  std::string message;
};
/// Runs `fn`; a Failure or any other exception becomes "error: ..." on stderr and an exit code (1 for exceptions).
int guarded(const std::function<int()>& fn);

/// `run --source KIND`: swaps the pipeline's one frame source (same id and outputs) for synth-sequence,
/// camera[:DEVICE], video:PATH or dataset:PATH. Prints the error and returns false when it cannot.
bool swap_source(gf::GraphConfig& cfg, const std::string& kind);
/// Parses `file`, swaps the source (`source` non-empty), applies --set overrides, validates against the global
/// registry. Prints every error with a count line; returns false on any.
bool prepare(const std::string& file, const std::vector<std::string>& sets, gf::GraphConfig& cfg,
             const std::string& source = {});

// Graph surgery shared by train and compare.
/// Stream name -> index of the node that produces it.
std::map<std::string, int> producers(const gf::GraphConfig& cfg);
/// The binding of port `tag`, or null.
const gf::PortBinding* binding(const std::vector<gf::PortBinding>& v, const std::string& tag);
/// Node `start` and every node upstream of it (indices).
std::set<int> upstream(const gf::GraphConfig& cfg, int start);
/// The nodes `keep` with the streams they use.
gf::GraphConfig subgraph(const gf::GraphConfig& cfg, const std::set<int>& keep);
gf::NodeConfig* find(gf::GraphConfig& cfg, const std::string& id);
void set_param(gf::NodeConfig& n, const std::string& name, YAML::Node v);
}  // namespace gf::cli
