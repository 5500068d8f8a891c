#pragma once
// The trainers of SvmClassifier and TemplateClassifier (what `gestureflow train` runs for them), and the common
// step from the collected Features packets to a labeled training set.
#include "gf/node.hpp"
#include "learn.hpp"

namespace gf {

/// The accepted Features samples of `data` as a TrainSet (class order = data.classes, or the labels seen).
/// Rejected frames (a non-empty reject_reason) are counted by reason in `report`, not used. Throws
/// learn::ModelError when the layout changes between frames.
learn::TrainSet features_train_set(const TrainData& data, TrainReport& report);

TrainerSpec svm_trainer();
TrainerSpec template_trainer();

}  // namespace gf
