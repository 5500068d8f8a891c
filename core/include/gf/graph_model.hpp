#pragma once
/// @file graph_model.hpp
/// The one structure of a pipeline's connections (producers, consumers, edges, topological order, upstream and
/// downstream sets), built once from a GraphConfig and used by validation, the scheduler and the command; and
/// the graph surgery train and compare need (a node's upstream part, a namespaced copy).
#include <map>
#include <set>
#include <string>
#include <vector>

#include "gf/graph_config.hpp"

namespace gf {

struct GF_API GraphModel {
  struct End {
    int node = -1;     ///< index into GraphConfig::nodes
    int binding = -1;  ///< index into that node's inputs or outputs
  };
  std::map<std::string, End> producer;                ///< stream -> its (first) producer
  std::map<std::string, std::vector<End>> consumers;  ///< stream -> every input that reads it
  std::vector<std::vector<int>> succ, pred;           ///< node -> nodes it feeds / is fed by (no duplicates)
  std::vector<int> order;                             ///< topological, stable in file order; short on a cycle

  static GraphModel build(const GraphConfig& cfg);

  /// The node producing `stream`, or -1.
  int producer_of(const std::string& stream) const;
  /// `node` and every node it depends on.
  std::set<int> upstream(int node) const;
  /// `node` and every node that depends on it.
  std::set<int> downstream(int node) const;
  /// The nodes of `among` that have no inputs, in index order.
  std::vector<int> sources(const GraphConfig& cfg, const std::set<int>& among) const;
};

/// The nodes `keep` (indices into cfg.nodes) with the stream settings they use; name, file and run settings kept.
GF_API GraphConfig subgraph(const GraphConfig& cfg, const std::set<int>& keep);

/// Prefixes every node id with `ns + "/"`, and every stream with the same except those in `shared` (streams the
/// namespaced part reads from outside, e.g. the frames of a shared source). Used by `include: {as: NS}` and by
/// compare's side-by-side graph, so one rule names the nodes of a pipeline inside another.
GF_API void apply_namespace(GraphConfig& cfg, const std::string& ns, const std::set<std::string>& shared);

/// "p2/p2_skin" -> {"p2", "p2_skin"}; an id without a namespace -> {"", id}.
GF_API std::pair<std::string, std::string> split_namespace(const std::string& id);

/// The binding of port `tag` in `v`, or null.
GF_API const PortBinding* find_binding(const std::vector<PortBinding>& v, const std::string& tag);

/// Sets (or adds) a param of a node in code, with no source location.
GF_API void set_param(NodeConfig& n, const std::string& name, YAML::Node value);

}  // namespace gf
