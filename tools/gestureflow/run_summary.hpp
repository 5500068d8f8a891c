#pragma once
// The end of `gestureflow run`: where every file the run wrote is (the params node types declare with
// ParamSpec::output()), the accuracy of every results file on its labeled frames, and a summary.md with both.
#include <string>

#include "gf/graph_config.hpp"

namespace gf::cli {

struct RunSummaryOptions {
  std::string pipeline_file;
  double wall_s = 0;
  std::string summary_path;  ///< empty: summary.md in the folder that holds every output (none if they differ)
};

/// Prints the summary to stdout and writes the summary file; returns the file written (or empty).
std::string print_run_summary(const GraphConfig& cfg, const RunSummaryOptions& o);

}  // namespace gf::cli
