// Reading a pipeline for the subcommands that run one (run, validate, train): parse, --source, --set, validate.
#include "prepare.hpp"

#include <algorithm>
#include <filesystem>
#include <csignal>
#include <iostream>

#include "gf/graph.hpp"
#include "gf/registry.hpp"

#include "gf/log.hpp"

namespace gf::cli {

std::string lower_ext(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

const NodeTypeInfo* source_for(const std::string& uri, std::string& arg, std::string& why) {
  const Registry& reg = Registry::global();
  std::vector<std::string> schemes;
  const auto colon = uri.find(':');
  const std::string scheme = uri.substr(0, colon);
  for (auto& t : reg.types()) {
    const NodeTypeInfo* info = reg.find(t);
    if (!info->spec.source_uri) continue;
    for (auto& s : info->spec.source_uri->schemes) {
      schemes.push_back(s);
      if (s == scheme) {
        arg = colon == std::string::npos ? "" : uri.substr(colon + 1);
        return info;
      }
    }
  }
  // A path: by its extension, or a folder.
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool dir = fs::is_directory(uri, ec);
  const std::string ext = lower_ext(uri);
  for (auto& t : reg.types()) {
    const NodeTypeInfo* info = reg.find(t);
    if (!info->spec.source_uri) continue;
    const auto& u = *info->spec.source_uri;
    if ((dir && u.directories) ||
        (!dir && !ext.empty() && std::find(u.extensions.begin(), u.extensions.end(), ext) != u.extensions.end())) {
      arg = uri;
      return info;
    }
  }
  std::sort(schemes.begin(), schemes.end());
  std::string list;
  for (auto& s : schemes) list += (list.empty() ? "" : ", ") + s + ":";
  why = "'" + uri + "' is not a scheme a loaded source declares (" + list + ") nor a file or folder one of them opens";
  return nullptr;
}

bool swap_source(gf::GraphConfig& cfg, const std::string& uri) {
  gf::NodeConfig* src = nullptr;
  int n = 0;
  for (auto& node : cfg.nodes) {
    const NodeTypeInfo* info = Registry::global().find(node.type);
    if (!node.inputs.empty() || !info) continue;
    for (auto& b : node.outputs) {
      const int k = info->spec.output_index(b.tag);
      if (k >= 0 && info->spec.outputs[static_cast<std::size_t>(k)].type == PortType::Frame) src = &node, ++n;
    }
  }
  if (n != 1) {
    std::cerr << "error: --source: the pipeline has " << n << " frame sources; --source replaces exactly one\n";
    return false;
  }
  std::string arg, why;
  const NodeTypeInfo* info = source_for(uri, arg, why);
  if (!info) {
    std::cerr << "error: --source: " << why << "\n";
    return false;
  }
  const SourceUriSpec& u = *info->spec.source_uri;
  if (arg.empty() && src->type == info->spec.type && !u.bare_defaults.empty() &&
      std::all_of(u.bare_defaults.begin(), u.bare_defaults.end(), [&](auto& kv) { return src->params.count(kv.first) != 0; })) {
    // A bare scheme (e.g. `--source synth-sequence`) on a source of the same type that sets those params: keep them.
  } else {
    src->params.clear();
    for (auto& [k, v] : u.bare_defaults) set_param(*src, k, YAML::Node(v));
    if (!arg.empty()) set_param(*src, u.arg_param, YAML::Node(arg));
  }
  src->type = info->spec.type;
  gf::log().info("--source {}: node '{}' is now a {}", uri, src->id, src->type);
  return true;
}

bool read_pipeline(const std::string& file, const std::vector<std::string>& sets, gf::GraphConfig& cfg,
                   const std::string& source, gf::Diagnostics& diag) {
  cfg = gf::parse_graph_file(file, diag);
  const bool readable = !cfg.nodes.empty() || diag.empty();  // a syntax error leaves nothing to check
  if (readable && diag.empty() && !source.empty() && !swap_source(cfg, source)) return false;
  gf::apply_overrides(cfg, sets, diag);
  if (readable) gf::validate_graph(cfg, gf::Registry::global(), diag);
  diag.sort();
  return diag.empty();
}

bool prepare(const std::string& file, const std::vector<std::string>& sets, gf::GraphConfig& cfg,
             const std::string& source) {
  gf::Diagnostics diag;
  if (!read_pipeline(file, sets, cfg, source, diag) && diag.empty()) return false;  // --source said why
  if (!diag.empty()) {
    diag.sort();
    std::cerr << diag.str();
    std::cerr << file << ": " << diag.size() << (diag.size() == 1 ? " error" : " errors") << "\n";
    return false;
  }
  return true;
}

namespace {
gf::Graph* g_stop_target = nullptr;
volatile std::sig_atomic_t g_signal = 0;
void on_stop_signal(int sig) {
  g_signal = sig;
  if (g_stop_target) g_stop_target->stop();
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C kills
  std::signal(SIGTERM, SIG_DFL);
}
}  // namespace

StopOnSignal::StopOnSignal(gf::Graph* graph) {
  g_stop_target = graph;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

int StopOnSignal::received() { return g_signal; }

void StopOnSignal::retarget(gf::Graph* graph) {
  g_stop_target = graph;
  if (graph && g_signal) graph->stop();
}

std::string StopOnSignal::name(int sig) { return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "signal " + std::to_string(sig); }

StopOnSignal::~StopOnSignal() {
  g_stop_target = nullptr;
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

bool set_robot_video(gf::GraphConfig& cfg, const std::string& pipeline, const std::string& file) {
  std::vector<gf::NodeConfig*> robots;
  for (auto& n : cfg.nodes) {
    const gf::NodeTypeInfo* info = gf::Registry::global().find(n.type);
    if (!info) continue;
    for (const auto& p : info->spec.params)
      if (p.name == "robot_video") robots.push_back(&n);
  }
  if (robots.empty()) {
    std::cerr << "error: --robot-video: no node in " << pipeline
              << " takes a robot video (robot backends declare a robot_video param; gestureflow inspect TYPE shows it)\n";
    return false;
  }
  for (gf::NodeConfig* n : robots) {
    std::string path = file;
    if (robots.size() > 1) {
      const std::filesystem::path f(file);
      path = (f.parent_path() / (f.stem().string() + "-" + n->id + f.extension().string())).string();
    }
    gf::SourceLoc loc{"<command line>", 0, 0, "--robot-video " + file};
    n->params["robot_video"] = gf::ParamValue{YAML::Node(path), loc, loc};
    gf::log().info("robot video of {}: {}", n->id, path);
  }
  return true;
}

bool set_show(gf::GraphConfig& cfg, const std::string& pipeline) {
  int n = 0;
  for (auto& node : cfg.nodes) {
    const gf::NodeTypeInfo* info = gf::Registry::global().find(node.type);
    if (!info) continue;
    for (const auto& p : info->spec.params)
      if (p.name == "show" && p.type == gf::ParamType::Bool) {
        gf::SourceLoc loc{"<command line>", 0, 0, "--show"};
        node.params["show"] = gf::ParamValue{YAML::Node(true), loc, loc};
        ++n;
      }
  }
  if (n == 0) {
    std::cerr << "error: --show: no node in " << pipeline
              << " can show its frames (overlay writers declare a show param; gestureflow inspect TYPE shows it)\n";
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
    return kExitRuntime;
  }
}

}  // namespace gf::cli
