#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace gf::cli {

/// The flags of `gestureflow train` (see its --help).
struct TrainArgs {
  std::string pipeline, dataset, classes, split, out, node, report, type;
  std::vector<std::string> sets;
  std::vector<std::string> options;  ///< --opt NAME=VALUE, in command-line order
  std::vector<std::string> data;     ///< --data FILE: a file trainer's input
  std::string source;                ///< swap the pipeline's source first, as `run --source` (compare: dataset:PATH)
  std::string augment = "none";      ///< --augment: none, or mirror (the train part also mirrored left to right)
  int jobs = 0;
  bool no_evaluate = false;
  /// Trainers' legacy flags given on the command line (e.g. --folds 5 -> {"folds", "5"}): aliases of --opt.
  std::map<std::string, std::string> legacy;
};

/// Adds `gestureflow train` (and every trainer's command aliases, e.g. `fit-skin`) to `app`, with the flag aliases
/// the registered trainers declare; the plugins are loaded before. Returns a function that runs whichever of them
/// was parsed (exit code), or null when none was.
/// `plugin_flags`: also the registered trainers' flags and command aliases (which lists every node type, so loads
/// every plugin); `run` and `validate`, which load plugins lazily, leave them out.
std::function<std::function<int()>()> add_train_commands(CLI::App& app, bool plugin_flags = true);

/// Runs `gestureflow train` with these arguments, the plugins being loaded (compare trains through it). Prints
/// what train prints; returns its exit code.
int train(const TrainArgs& a);

}  // namespace gf::cli
