// Reading a pipeline for the subcommands that run one (run, validate, train): parse, --source, --set, validate.
#include "prepare.hpp"

#include <iostream>

#include "gf/log.hpp"

namespace gf::cli {

using gf::GraphConfig, gf::NodeConfig, gf::PortBinding, gf::ParamValue;

// `run --source KIND`: swaps the pipeline's one frame source (same id and outputs) for another kind of source.
bool swap_source(gf::GraphConfig& cfg, const std::string& kind) {
  gf::NodeConfig* src = nullptr;
  int n = 0;
  for (auto& node : cfg.nodes)
    if (node.inputs.empty())
      for (auto& b : node.outputs)
        if (b.tag == "FRAME") src = &node, ++n;
  if (n != 1) {
    std::cerr << "error: --source: the pipeline has " << n << " frame sources; --source replaces exactly one\n";
    return false;
  }
  auto set = [&](const std::string& k, const YAML::Node& v) {
    gf::ParamValue pv;
    pv.value = v;
    src->params[k] = pv;
  };
  const auto colon = kind.find(':');
  const std::string what = kind.substr(0, colon), arg = colon == std::string::npos ? "" : kind.substr(colon + 1);
  if (what == "synth-sequence") {
    if (src->type != "SynthSource" || !src->params.count("sequence")) {
      src->params.clear();
      set("sequence", YAML::Node("5:2,1:2,2:2,3:2,4:2,0:2"));
    }
    src->type = "SynthSource";
  } else if (what == "camera") {
    src->type = "CameraSource";
    src->params.clear();
    if (!arg.empty()) set("device", YAML::Node(arg));
  } else if (what == "video" && !arg.empty()) {
    src->type = "VideoFileSource";
    src->params.clear();
    set("path", YAML::Node(arg));
  } else if (what == "dataset" && !arg.empty()) {
    src->type = "ImageFolderSource";
    src->params.clear();
    set("path", YAML::Node(arg));
  } else {
    std::cerr << "error: --source: '" << kind << "' is not one of synth-sequence, camera[:DEVICE], video:PATH, dataset:PATH\n";
    return false;
  }
  gf::log().info("--source {}: node '{}' is now a {}", kind, src->id, src->type);
  return true;
}

// Parses, swaps the source, applies --set, validates. Prints every error. Returns false on any.
bool prepare(const std::string& file, const std::vector<std::string>& sets, gf::GraphConfig& cfg,
             const std::string& source) {
  gf::Diagnostics diag;
  cfg = gf::parse_graph_file(file, diag);
  const bool readable = !cfg.nodes.empty() || diag.empty();  // a syntax error leaves nothing to check
  if (readable && diag.empty() && !source.empty() && !swap_source(cfg, source)) return false;
  gf::apply_overrides(cfg, sets, diag);
  if (readable) gf::validate_graph(cfg, gf::Registry::global(), diag);
  if (!diag.empty()) {
    diag.sort();
    std::cerr << diag.str();
    std::cerr << file << ": " << diag.size() << (diag.size() == 1 ? " error" : " errors") << "\n";
    return false;
  }
  return true;
}

int guarded(const std::function<int()>& fn) {
  try {
    return fn();
  } catch (const Failure& f) {
    std::cerr << "error: " << f.message << "\n";
    return f.code;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

// Where a stream comes from.
std::map<std::string, int> producers(const GraphConfig& cfg) {
  std::map<std::string, int> p;
  for (std::size_t i = 0; i < cfg.nodes.size(); ++i)
    for (auto& b : cfg.nodes[i].outputs) p[b.stream] = static_cast<int>(i);
  return p;
}

const PortBinding* binding(const std::vector<PortBinding>& v, const std::string& tag) {
  for (auto& b : v)
    if (b.tag == tag) return &b;
  return nullptr;
}

std::set<int> upstream(const GraphConfig& cfg, int start) {
  const auto prod = producers(cfg);
  std::set<int> seen;
  std::vector<int> todo{start};
  while (!todo.empty()) {
    const int i = todo.back();
    todo.pop_back();
    if (!seen.insert(i).second) continue;
    for (auto& b : cfg.nodes[static_cast<std::size_t>(i)].inputs)
      if (auto it = prod.find(b.stream); it != prod.end()) todo.push_back(it->second);
  }
  return seen;
}

GraphConfig subgraph(const GraphConfig& cfg, const std::set<int>& keep) {
  GraphConfig sub;
  sub.name = cfg.name;
  sub.file = cfg.file;
  sub.threads = cfg.threads;
  sub.stall_timeout_s = cfg.stall_timeout_s;
  std::set<std::string> used;
  for (int i : keep) {
    const auto& n = cfg.nodes[static_cast<std::size_t>(i)];
    sub.nodes.push_back(n);
    for (auto& b : n.inputs) used.insert(b.stream);
    for (auto& b : n.outputs) used.insert(b.stream);
  }
  for (auto& s : cfg.streams)
    if (used.count(s.name)) sub.streams.push_back(s);
  return sub;
}

NodeConfig* find(GraphConfig& cfg, const std::string& id) {
  for (auto& n : cfg.nodes)
    if (n.id == id) return &n;
  return nullptr;
}

void set_param(NodeConfig& n, const std::string& name, YAML::Node v) {
  ParamValue pv;
  pv.value = std::move(v);
  n.params[name] = pv;
}

}  // namespace gf::cli
