#pragma once
/// @file svm_model.hpp
/// P1's classifier (paper: libsvm, svm-scale to [-1, 1], RBF kernel, C and gamma chosen by a grid search with
/// cross-validation). Scaling follows svm-scale exactly; the grid follows LIBSVM's tools/grid.py
/// (log2 C in -5..15 step 2, log2 gamma in 3..-15 step -2); the folds of every grid point run in parallel. Best =
/// the highest cross-validated accuracy; ties go to the tied point nearest the centre of the tied plateau, then the
/// smaller C.
#include <functional>
#include <stdexcept>
#include <memory>
#include <string>
#include <vector>

#include "learn.hpp"

struct svm_model;

namespace gf::learn {

/// svm-scale: x' = lower + (upper - lower) (x - min) / (max - min) per feature; a constant feature maps to 0
/// (svm-scale drops it from its output, which for the RBF kernel is the same).
struct Scaling {
  double lower = -1, upper = 1;
  std::vector<double> min, max;
  void fit(const std::vector<std::vector<double>>& x);
  std::vector<double> apply(const std::vector<double>& x) const;
  /// The range file `svm-scale -s FILE` writes (readable by `svm-scale -r FILE`).
  std::string range_file_text() const;
};

struct GridPoint {
  double log2c = 0, log2g = 0;
  double accuracy = 0;  ///< cross-validated, in [0, 1]
};

struct SvmTrainOptions {
  int folds = 5;
  std::vector<double> log2c, log2g;  ///< empty: LIBSVM grid.py's defaults
  int jobs = 0;                      ///< worker threads for the folds (0: every core)
  unsigned seed = 1;                 ///< fold assignment and libsvm's probability CV
  /// Called from worker threads as (fits done, fits total); may be empty.
  std::function<void(long long, long long)> progress;
  /// Polled before every fit of the grid search (from worker threads); once true, train() throws TrainingStopped.
  std::function<bool()> stop;
};

/// SvmModel::train() was asked to stop (SvmTrainOptions::stop) before it finished: nothing was trained.
struct TrainingStopped : std::runtime_error {
  TrainingStopped() : std::runtime_error("training stopped on request") {}
};

struct SvmTrainReport {
  double c = 0, gamma = 0, cv_accuracy = 0;
  std::vector<GridPoint> grid;  ///< every point, in grid order
  int support_vectors = 0;
  double seconds = 0;
};

/// grid.py's defaults: log2 C = -5, -3, ..., 15 and log2 gamma = 3, 1, ..., -15.
std::vector<double> default_log2c();
std::vector<double> default_log2g();

class SvmModel {
 public:
  SvmModel();
  ~SvmModel();
  SvmModel(SvmModel&&) noexcept;
  SvmModel& operator=(SvmModel&&) noexcept;

  /// Scales, grid-searches C/gamma by k-fold CV, then trains the final model with probability estimates.
  /// Throws ModelError when the set is empty or has fewer than two classes.
  static SvmModel train(const TrainSet& set, const SvmTrainOptions& opt, SvmTrainReport* report);
  /// Cross-validated accuracy of one (C, gamma) on already scaled data (what the grid search runs per point).
  static double cross_validate(const std::vector<std::vector<double>>& scaled, const std::vector<int>& y,
                               int n_classes, double c, double gamma, int folds, unsigned seed, int jobs);

  /// Class with the highest probability, score = that probability. `x` is unscaled, in the model's layout.
  Prediction predict(const std::vector<double>& x) const;

  const ModelHeader& header() const { return header_; }
  ModelHeader& header() { return header_; }
  const Scaling& scaling() const { return scale_; }
  double c() const { return c_; }
  double gamma() const { return gamma_; }
  /// The model in LIBSVM's text format (what svm-train writes; svm-predict reads it).
  const std::string& libsvm_text() const { return text_; }

  void save(const std::string& path) const;
  static SvmModel load(const std::string& path);

 private:
  void set_text(const std::string& text);  ///< parses `text` with libsvm
  ModelHeader header_;
  Scaling scale_;
  double c_ = 0, gamma_ = 0, cv_accuracy_ = 0;
  std::string text_;
  svm_model* model_ = nullptr;
};

/// LIBSVM's text data format, one line per sample: "label 1:v1 2:v2 ..." (zeros written too).
std::string to_libsvm_lines(const std::vector<std::vector<double>>& x, const std::vector<int>& y);

}  // namespace gf::learn
