#pragma once
// SvmClassifier and TemplateClassifier: a model file trained by `gestureflow train`, features in, a gesture out,
// with the same outputs as FingerCountRule (label, score in [0, 1], rejection with a reason).
#include <functional>
#include <optional>
#include <string>

#include "gf/param_schema.hpp"
#include "svm_model.hpp"
#include "template_model.hpp"

namespace gf {

/// What the two nodes share: upstream rejections pass through, the model's feature layout is checked against the
/// stream's on the first frame, a score under `min_score` rejects with `low_score` (the label is kept).
class TrainedClassifierBase : public Node {
 public:
  static constexpr In<Features> kFeatures{"FEATURES", "the feature vector the model was trained on"};
  static constexpr Out<Gesture> kGestureOut{"GESTURE", ""};  ///< what classify() emits on (the subclasses' GESTURE)

 protected:
  void open_common(const std::string& model, double min_score);
  Status classify(ProcessContext& ctx, const learn::ModelHeader& h, const std::function<learn::Prediction(const std::vector<double>&)>& predict,
                  double max_distance = 0);
  std::string path_;
  double min_score_ = 0;
  bool checked_ = false;
};

/// P1's classifier (paper: libsvm SVM, RBF kernel, svm-scale to [-1, 1], grid-searched C/gamma).
struct SvmClassifierParams {
  std::string model;
  double min_score = 0;
  static const ParamSchema<SvmClassifierParams>& schema();
};

struct TemplateClassifierParams {
  std::string model;
  double min_score = 0, max_distance = 0;
  static const ParamSchema<TemplateClassifierParams>& schema();
};

class SvmClassifierNode : public TrainedClassifierBase {
 public:
  static constexpr Out<Gesture> kGesture{"GESTURE", "label with its probability, or a rejection"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  std::optional<learn::SvmModel> model_;
};

/// P1's baseline (paper: template matching): nearest per-class template by a Hu-moment shape distance.
class TemplateClassifierNode : public TrainedClassifierBase {
 public:
  static constexpr Out<Gesture> kGesture{"GESTURE", "label with its margin score, or a rejection"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  std::optional<learn::TemplateModel> model_;
  double max_distance_ = 0;
};

}  // namespace gf
