#pragma once
/// @file learn.hpp
/// Trainable classifiers shared by the SvmClassifier/TemplateClassifier nodes and `gestureflow train`:
/// the training set, the versioned model file, and the common prediction result.
///
/// A model file is one YAML document (docs/models.md):
///   gestureflow_model: 1          # format version; a reader refuses other versions
///   kind: svm | template
///   features: [hu1, ..., fingertips]  # the feature layout the model reads: names, in order
///   classes: ["0", "1", ...]          # class index -> gesture label
///   training: {...}                    # how it was trained (informative)
///   svm: {...} | template: {...}       # the kind's own part
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace gf::learn {

constexpr int kModelVersion = 1;

/// A bad, unreadable or mismatching model file; the message names the file.
struct ModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Labeled feature vectors. `classes` fixes the class order: y[i] indexes it.
struct TrainSet {
  std::vector<std::string> layout;   ///< feature names, in vector order
  std::vector<std::string> classes;  ///< class index -> label
  std::vector<std::vector<double>> x;
  std::vector<int> y;
  std::size_t size() const { return y.size(); }
  /// Samples per class, in class order.
  std::vector<std::size_t> per_class() const;
};

struct Prediction {
  int cls = -1;       ///< class index
  double score = 0;   ///< in [0, 1]: the SVM's probability, or the template margin
  double distance = 0;  ///< templates: distance to the nearest template (0 for the SVM)
};

/// The parts every model file has.
struct ModelHeader {
  int version = kModelVersion;
  std::string kind;
  std::vector<std::string> features;
  std::vector<std::string> classes;
  YAML::Node training;  ///< map, informative
};

/// Reads a model file and checks version and kind (`want_kind` empty: any). Throws ModelError.
YAML::Node read_model_file(const std::string& path, const std::string& want_kind, ModelHeader& header);
/// Writes header + body (the kind's map under key `kind`) atomically (temp file, then rename). Throws ModelError.
void write_model_file(const std::string& path, const ModelHeader& header, const YAML::Node& body);

/// "model M reads features [a, b] but the stream carries [c, d]" when they differ; empty when they match.
std::string layout_mismatch(const std::string& model_path, const std::vector<std::string>& model_layout,
                            const std::vector<std::string>& stream_layout);

/// Stratified, seeded assignment of each sample to one of `folds` folds (as LIBSVM's cross-validation).
std::vector<int> stratified_folds(const std::vector<int>& y, int n_classes, int folds, unsigned seed);

}  // namespace gf::learn
