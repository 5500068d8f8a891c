#pragma once
/// @file graph_config.hpp
/// A pipeline as read from YAML: nodes, named streams, queue policies, includes; and the pure validation pass.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "gf/diagnostics.hpp"
#include "gf/node.hpp"
#include "gf/registry.hpp"

namespace gf {

/// `on_error:` of a node: skip the failing frame, or stop the graph cleanly.
enum class ErrorPolicy { Stop, Skip };

struct PortBinding {
  std::string tag;
  std::string stream;
  SourceLoc loc;  ///< of the tag key
  SourceLoc stream_loc;  ///< of the stream name
};

struct ParamValue {
  YAML::Node value;
  SourceLoc loc;  ///< of the key
  SourceLoc value_loc;
};

struct NodeConfig {
  std::string id, type;
  SourceLoc loc, id_loc, type_loc;
  std::map<std::string, ParamValue> params;
  std::vector<PortBinding> inputs, outputs;
  ErrorPolicy on_error = ErrorPolicy::Stop;
};

struct StreamConfig {
  std::string name;
  std::optional<QueuePolicy> policy;
  std::optional<int> capacity;
  SourceLoc loc;
};

struct GF_API GraphConfig {
  std::string name;
  std::string file;  ///< the top-level file
  int threads = -1;  ///< -1 = auto (one per core); 0 = the calling thread, topological order
  double stall_timeout_s = 10.0;
  std::vector<NodeConfig> nodes;
  std::vector<StreamConfig> streams;

  const NodeConfig* find_node(const std::string& id) const;
  const StreamConfig* find_stream(const std::string& name) const;
};

constexpr int kDefaultQueueCapacity = 8;

/// Parses `path` and its includes. Syntax and structure errors go to `diag` (it still returns what it could read).
GF_API GraphConfig parse_graph_file(const std::string& path, Diagnostics& diag);
/// The same from a string (tests); `name` stands for the file in messages.
GF_API GraphConfig parse_graph_string(const std::string& yaml, const std::string& name, Diagnostics& diag);

/// Applies `node.param=value` overrides (value parsed as YAML). Unknown nodes are errors.
GF_API void apply_overrides(GraphConfig& cfg, const std::vector<std::string>& sets, Diagnostics& diag);

/// The validation pass: constructs no node; collects every error (types, params, ports, streams, cycles).
GF_API void validate_graph(const GraphConfig& cfg, const Registry& registry, Diagnostics& diag);

/// Checks one node's params against its schema (unknown, type, range, choices, required).
GF_API void check_node_params(const NodeConfig& n, const NodeSpec& spec, Diagnostics& diag);

/// The parameter values for node `n` with defaults filled in (assumes a validated graph).
GF_API Params resolve_params(const NodeConfig& n, const NodeSpec& spec);

/// Node indices in topological order (assumes no cycle).
GF_API std::vector<int> topological_order(const GraphConfig& cfg);

}  // namespace gf
