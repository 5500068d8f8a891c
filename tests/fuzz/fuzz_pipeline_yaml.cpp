// Fuzzes the pipeline loader and validator: YAML text -> parse_graph_string -> overrides -> validate_graph against
// the registry of the plugins built beside this target (gf_basic, gf_policy). Any input must end in a GraphConfig
// or diagnostics, never a crash, a hang or unbounded memory (the YAML limits: size, depth, aliases).
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_util.hpp"
#include "gf/diagnostics.hpp"
#include "gf/graph_config.hpp"
#include "gf/log.hpp"
#include "gf/plugin.hpp"
#include "gf/registry.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (!gf::fuzz::seed_dir().empty()) std::exit(0);  // its seeds are the repository's pipelines (tools/fuzz.sh)
  gf::set_log_level("off");
  gf::load_plugins(gf::Registry::global(), {GF_FUZZ_PLUGIN_DIR});
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  gf::Diagnostics diag;
  gf::GraphConfig cfg = gf::parse_graph_string(text, gf::fuzz::scratch().string() + "/fuzz.yaml", diag);
  if (!diag.empty()) return 0;
  gf::apply_overrides(cfg, {"s.count=3"}, diag);
  gf::validate_graph(cfg, gf::Registry::global(), diag);
  (void)diag.str();
  if (diag.empty()) (void)gf::topological_order(cfg);
  return 0;
}
