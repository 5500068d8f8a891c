#pragma once
/// @file trainer.hpp
/// Trainable nodes: a node type may declare a trainer in its spec — the input port whose packets form the
/// training set (labels from the frames they came from), the artifact param it reads (e.g. `model`), an options
/// schema validated like node params, and a `fit()` implemented in the plugin that writes the artifact and
/// returns a report. `gestureflow train` and compare's automatic training serve any node with a trainer; the
/// command knows no node type.
///
///     TrainerSpec t;
///     t.input = "FEATURES";                  // packets of this port, one per labeled frame
///     t.artifact_param = "model";
///     t.options = MyOptions::schema().specs();
///     t.fit = [](TrainContext& c, TrainReport& r) { ...; write(c.artifact); r.line("..."); return Status::ok(); };
///     spec.trainable(std::move(t));
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "gf/status.hpp"
#include "gf/types.hpp"

namespace gf {

class Params;

/// One training example: what reached the trainer's input port for one frame, with that frame's label.
struct TrainSample {
  Packet packet;
  std::string label;
  std::string source;  ///< the frame's source (file name)
  std::uint64_t frame = 0;
};

/// The training set the command collected (packet trainers), or the files it was given (file trainers).
struct TrainData {
  std::vector<TrainSample> samples;  ///< in frame order
  std::vector<std::string> classes;  ///< label order: the dataset's classes (or the labels seen, sorted)
  std::vector<std::string> files;    ///< file trainers: the --data files
  /// The held-out part's packets, for exports and reports, never for fitting: collected when first called (one
  /// extra pass over the held-out frames, so only a trainer that needs them pays for it). Empty where the command
  /// has no held-out part.
  std::function<const std::vector<TrainSample>&()> held_out;
};

/// What fit() tells the user: lines printed as they are, figures for `--report` and the artifact's provenance.
struct TrainReport {
  std::vector<std::string> lines;
  YAML::Node figures{YAML::NodeType::Map};
  void line(std::string s) { lines.push_back(std::move(s)); }
};

/// Everything fit() may use.
struct TrainContext {
  const TrainData* data = nullptr;
  const Params* options = nullptr;      ///< validated trainer options, defaults filled in
  const Params* node_params = nullptr;  ///< the node's params as the pipeline sets them
  std::string artifact;                 ///< the file to write (empty: report only, where the trainer allows it)
  YAML::Node provenance{YAML::NodeType::Map};  ///< pipeline, node, dataset, split: store it in the artifact
  int jobs = 0;                                ///< threads fit() may use (0: every core)
  /// Progress of a long stage: the command draws it as a bar. Safe to call from fit()'s own threads.
  std::function<void(const std::string& stage, long long done, long long total)> progress;
  void report_progress(const std::string& stage, long long done, long long total) const {
    if (progress) progress(stage, done, total);
  }
  /// True once the user asked to stop (Ctrl-C, SIGTERM). A long fit() polls it between units of work (a grid point,
  /// a fold) and returns an error before writing the artifact; the command then says it was interrupted and that no
  /// model was written. Safe to call from fit()'s own threads.
  std::function<bool()> stop;
  bool stop_requested() const { return stop && stop(); }
};

using TrainFn = std::function<Status(TrainContext&, TrainReport&)>;

/// The trainer declaration itself, TrainerSpec, is in gf/node.hpp (it holds ParamSpecs).

}  // namespace gf
