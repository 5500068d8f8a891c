#pragma once
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace gf::cli {

/// The flags of `gestureflow train` (see its --help).
struct TrainArgs {
  std::string pipeline, dataset, classes, split, out, node, export_dir, report, grid = "full", metric = "i1";
  std::string template_features = "hu1,hu2,hu3,hu4,hu5,hu6,hu7";
  std::vector<std::string> sets;
  std::string source;  ///< swap the pipeline's source first, as `run --source` (compare: dataset:PATH)
  int folds = 5, jobs = 0, templates_per_class = 1;
  unsigned seed = 1;
  bool no_evaluate = false;
};

/// Adds `gestureflow train`; returns a function that runs it (exit code) once parsed. `load_plugins` loads the
/// plugins and reports rejections (false: some were rejected).
std::function<int()> add_train_command(CLI::App& app, std::function<bool()> load_plugins);

/// Runs `gestureflow train` with these arguments, the plugins being loaded (compare trains through it). Prints
/// what train prints; returns its exit code.
int train(const TrainArgs& a);

}  // namespace gf::cli
