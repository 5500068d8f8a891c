#pragma once
#include <string>
#include <vector>

#include "gf/graph_config.hpp"

namespace gf::cli {
/// `run --source KIND`: swaps the pipeline's one frame source (same id and outputs) for synth-sequence,
/// camera[:DEVICE], video:PATH or dataset:PATH. Prints the error and returns false when it cannot.
bool swap_source(gf::GraphConfig& cfg, const std::string& kind);
/// Parses `file`, swaps the source (`source` non-empty), applies --set overrides, validates against the global
/// registry. Prints every error with a count line; returns false on any.
bool prepare(const std::string& file, const std::vector<std::string>& sets, gf::GraphConfig& cfg,
             const std::string& source = {});
}  // namespace gf::cli
