// Reading a pipeline for the subcommands that run one (run, validate, train): parse, --source, --set, validate.
#include "prepare.hpp"

#include <iostream>

#include "gf/log.hpp"

namespace gf::cli {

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

}  // namespace gf::cli
