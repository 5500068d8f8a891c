#pragma once
/// @file template_model.hpp
/// P1's baseline (paper: template matching): per-class templates from the training set, nearest template by a
/// Hu-moment shape distance. The distances are cv::matchShapes' on log-scaled Hu moments m = sign(h) log10|h|
/// (ContourHuFingertips emits -m; the sign flips cancel in every formula):
///   i1 = sum |1/mA - 1/mB|,  i2 = sum |mA - mB|,  i3 = max |mA - mB| / |mA|   (A = the query)
/// terms where either |h| <= 1e-5 (|m| >= 5) are skipped, as OpenCV does. A class's templates are its k-medoids (k =
/// `per_class`): training shapes, not averages, so every template is a real hand.
/// score = 1 - d1 / d2, with d1 the nearest template's distance and d2 the nearest of any other class
/// (0 = a tie between two classes, 1 = an exact match).
#include <string>
#include <vector>

#include "learn.hpp"

namespace gf::learn {

enum class ShapeMetric { I1, I2, I3 };
ShapeMetric parse_shape_metric(const std::string& s);  ///< i1 | i2 | i3; throws ModelError
const char* shape_metric_name(ShapeMetric m);
double shape_distance(const std::vector<double>& a, const std::vector<double>& b, ShapeMetric m);

struct TemplateTrainOptions {
  ShapeMetric metric = ShapeMetric::I1;
  std::vector<std::string> features = {"hu1", "hu2", "hu3", "hu4", "hu5", "hu6", "hu7"};
  int per_class = 1;
};

struct TemplateTrainReport {
  double train_accuracy = 0;  ///< resubstitution accuracy on the training set
  double seconds = 0;
};

class TemplateModel {
 public:
  /// Throws ModelError when a named feature is not in the layout, or a class has no sample.
  static TemplateModel train(const TrainSet& set, const TemplateTrainOptions& opt, TemplateTrainReport* report);
  Prediction predict(const std::vector<double>& x) const;  ///< `x` in the model's full layout

  const ModelHeader& header() const { return header_; }
  ModelHeader& header() { return header_; }
  ShapeMetric metric() const { return metric_; }
  const std::vector<std::string>& used_features() const { return used_; }
  struct Template {
    int cls = 0;
    std::vector<double> values;  ///< the used features only
  };
  const std::vector<Template>& templates() const { return templates_; }

  void save(const std::string& path) const;
  static TemplateModel load(const std::string& path);

 private:
  std::vector<double> pick(const std::vector<double>& x) const;
  ModelHeader header_;
  ShapeMetric metric_ = ShapeMetric::I1;
  std::vector<std::string> used_;
  std::vector<std::size_t> index_;  ///< positions of used_ in the layout
  std::vector<Template> templates_;
};

}  // namespace gf::learn
