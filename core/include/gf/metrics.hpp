#pragma once
/// @file metrics.hpp
/// The figures `gestureflow compare` reports (see docs/compare.md for their definitions): a confusion matrix with
/// a "rejected" column, per-class precision/recall/F1, macro-F1, percentile-bootstrap intervals, McNemar's test
/// between two classifiers on the same frames, and quantiles.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gf/types.hpp"

namespace gf::metrics {

/// One labeled frame's outcome. `predicted` is empty when the pipeline rejected the frame.
struct Prediction {
  std::string truth;
  std::optional<std::string> predicted;
};

/// Rows: truth labels. Columns: predicted labels (the truth labels first, in their order, then any other label a
/// pipeline produced, sorted), then one "rejected" column: counts[row].size() == columns.size() + 1.
struct GF_API Confusion {
  std::vector<std::string> rows, columns;
  std::vector<std::vector<std::size_t>> counts;

  std::size_t total() const;
  std::size_t correct() const;   ///< the diagonal: truth label == predicted label
  std::size_t rejected() const;  ///< the last column
  std::size_t row_total(std::size_t r) const;
};

/// `classes` fixes the row order; a truth label outside it is appended (so no frame is lost).
GF_API Confusion make_confusion(const std::vector<std::string>& classes, const std::vector<Prediction>& preds);

struct ClassScores {
  std::string label;
  std::size_t support = 0;  ///< frames of this truth label
  std::size_t predicted = 0;  ///< accepted frames given this label
  double precision = 0, recall = 0, f1 = 0;
};

/// Per truth label: precision = TP / frames predicted as it, recall = TP / its frames (a rejection is a miss),
/// F1 = 2PR / (P + R). An undefined ratio (0/0) counts as 0.
GF_API std::vector<ClassScores> class_scores(const Confusion& c);

/// The mean of the per-class F1 over the truth labels that have frames.
GF_API double macro_f1(const Confusion& c);

struct Interval {
  double lo = 0, hi = 0;
};

/// Linear-interpolation quantile (R's type 7, numpy's default) of `v`, q in [0, 1]. 0 for an empty vector.
GF_API double quantile(std::vector<double> v, double q);

/// Percentile bootstrap: `resamples` times, draws n indices with replacement (std::mt19937_64 seeded with `seed`,
/// so the interval is reproducible), evaluates `stat` on them, and returns the (1-level)/2 and (1+level)/2
/// quantiles of the values.
GF_API Interval bootstrap(std::size_t n, const std::function<double(const std::vector<std::size_t>&)>& stat,
                          int resamples, std::uint64_t seed, double level = 0.95);

/// Bootstrap interval of macro_f1 over the frames of `preds`.
GF_API Interval bootstrap_macro_f1(const std::vector<std::string>& classes, const std::vector<Prediction>& preds,
                                   int resamples, std::uint64_t seed, double level = 0.95);

/// McNemar's test of two classifiers on the same frames. b: frames only A got right, c: only B.
/// statistic = (|b - c| - 1)^2 / (b + c) (continuity-corrected chi-square, 1 degree of freedom; 0 when b + c = 0).
/// p_value is the exact two-sided binomial one when b + c < 25 (method "exact"), else from the chi-square
/// (method "chi2").
struct McNemar {
  std::size_t frames = 0, b = 0, c = 0;
  double statistic = 0, p_value = 1;
  std::string method;
};
GF_API McNemar mcnemar(const std::vector<bool>& a_correct, const std::vector<bool>& b_correct);

/// Counts of `v` in `bins` equal bins over [lo, hi] (values outside are clamped into the end bins).
GF_API std::vector<std::size_t> histogram(const std::vector<double>& v, double lo, double hi, int bins);

}  // namespace gf::metrics
