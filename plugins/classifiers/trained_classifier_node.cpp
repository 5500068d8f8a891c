#include "trained_classifier_node.hpp"

#include <filesystem>

#include "trainers.hpp"

namespace gf {

namespace {
Status model_error(const std::string& path, const std::string& what) {
  std::string m = what;
  if (!std::filesystem::exists(path))
    m += "; train one with: gestureflow train PIPELINE.yaml --dataset DIR --out " + path;
  return Status::error(m);
}
}  // namespace

void TrainedClassifierBase::open_common(const std::string& model, double min_score) {
  path_ = model;
  min_score_ = min_score;
}

const ParamSchema<SvmClassifierParams>& SvmClassifierParams::schema() {
  static const auto s = ParamSchema<SvmClassifierParams>::build([](auto& d) {
    d.field(&SvmClassifierParams::model, "model", "model file written by gestureflow train").require();
    d.field(&SvmClassifierParams::min_score, "min_score", "reject (low_score) when the probability is below this").range(0, 1);
  });
  return s;
}

const ParamSchema<TemplateClassifierParams>& TemplateClassifierParams::schema() {
  static const auto s = ParamSchema<TemplateClassifierParams>::build([](auto& d) {
    using P = TemplateClassifierParams;
    d.field(&P::model, "model", "model file written by gestureflow train").require();
    d.field(&P::min_score, "min_score", "reject (low_score) when the margin 1 - d1/d2 is below this").range(0, 1);
    d.field(&P::max_distance, "max_distance", "reject (too_far) when the nearest template is farther (0 = off)").at_least(0);
  });
  return s;
}

Status TrainedClassifierBase::classify(ProcessContext& ctx, const learn::ModelHeader& h,
                                       const std::function<learn::Prediction(const std::vector<double>&)>& predict,
                                       double max_distance) {
  const Features& f = ctx.in(kFeatures);
  Gesture g;
  if (!f.reject_reason.empty()) {
    g.rejected = true;
    g.reason = f.reject_reason;
    ctx.emit(kGestureOut, std::move(g));
    return Status::ok();
  }
  if (!checked_) {
    if (auto e = learn::layout_mismatch(path_, h.features, f.names); !e.empty()) return Status::error(e);
    checked_ = true;
  } else if (f.values.size() != h.features.size()) {
    return Status::error("features changed size mid-stream: " + std::to_string(f.values.size()) + " values, the model reads " +
                         std::to_string(h.features.size()));
  }
  const learn::Prediction p = predict(f.values);
  g.label = h.classes[static_cast<std::size_t>(p.cls)];
  g.score = p.score;
  if (max_distance > 0 && p.distance > max_distance) {
    g.rejected = true;
    g.reason = "too_far";
  } else if (p.score < min_score_) {
    g.rejected = true;
    g.reason = "low_score";
  }
  ctx.emit(kGestureOut, std::move(g));
  return Status::ok();
}

NodeSpec SvmClassifierNode::spec() {
  NodeSpec s;
  s.type = "SvmClassifier";
  s.summary = "P1 classifier: libsvm RBF SVM over a feature vector, probability as the score";
  s.doc = "Reads a model trained by its trainer, `gestureflow train` (svm-scale ranges to [-1, 1], C and gamma by grid search, "
          "probability estimates). Label = the most probable class, score = its probability. Rejects with the "
          "features' reason, or low_score below min_score. The model's feature layout must match the stream's "
          "(checked on the first frame). See docs/models.md.";
  s.input(kFeatures).output(kGesture).params_from(SvmClassifierParams::schema());
  s.trainable(svm_trainer());
  s.example =
      "- id: svm\n  type: SvmClassifier\n  params: {model: out/models/p1_svm.model, min_score: 0.4}\n"
      "  inputs: {FEATURES: features}\n  outputs: {GESTURE: gesture}";
  return s;
}

Status SvmClassifierNode::open(const Params& p) {
  const SvmClassifierParams cfg = SvmClassifierParams::schema().read(p);
  open_common(cfg.model, cfg.min_score);
  try {
    model_ = learn::SvmModel::load(path_);
  } catch (const learn::ModelError& e) {
    return model_error(path_, e.what());
  }
  return Status::ok();
}

Status SvmClassifierNode::process(ProcessContext& ctx) {
  return classify(ctx, model_->header(), [this](const std::vector<double>& x) { return model_->predict(x); });
}

NodeSpec TemplateClassifierNode::spec() {
  NodeSpec s;
  s.type = "TemplateClassifier";
  s.summary = "P1 baseline: nearest per-class template by a Hu-moment shape distance (as cv::matchShapes)";
  s.doc = "Reads a model trained by `gestureflow train` (per-class k-medoid templates; distance i1, i2 or i3 of "
          "cv::matchShapes on the log-scaled Hu moments). Label = the nearest template's class, score = 1 - d1/d2 "
          "(d2: the nearest template of another class). Rejects with the features' reason, too_far beyond "
          "max_distance, or low_score below min_score. See docs/models.md.";
  s.input(kFeatures).output(kGesture).params_from(TemplateClassifierParams::schema());
  s.trainable(template_trainer());
  s.example =
      "- id: template\n  type: TemplateClassifier\n  params: {model: out/models/p1_template.model}\n"
      "  inputs: {FEATURES: features}\n  outputs: {GESTURE: gesture}";
  return s;
}

Status TemplateClassifierNode::open(const Params& p) {
  const TemplateClassifierParams cfg = TemplateClassifierParams::schema().read(p);
  open_common(cfg.model, cfg.min_score);
  max_distance_ = cfg.max_distance;
  try {
    model_ = learn::TemplateModel::load(path_);
  } catch (const learn::ModelError& e) {
    return model_error(path_, e.what());
  }
  return Status::ok();
}

Status TemplateClassifierNode::process(ProcessContext& ctx) {
  return classify(ctx, model_->header(), [this](const std::vector<double>& x) { return model_->predict(x); }, max_distance_);
}

}  // namespace gf
