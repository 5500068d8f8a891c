#pragma once
// The robust pipeline's straight-line reference for `gestureflow bench`: its steps written plainly with OpenCV and
// libsvm calls, sharing no code with the robust plugin. It is a module of its own
// (<libdir>/gestureflow/bench/gf_bench_robust.so, loaded by the bench when `--pipelines` names robust), because it
// links OpenCV's objdetect (the face cascade and HOG, which pull in dnn, calib3d and BLAS) and libsvm: the command
// links neither, so its start-up stays small.
#include <string>
#include <vector>

#include "bench_reference.hpp"

namespace gf::cli::bench {

class RobustReference {
 public:
  virtual ~RobustReference() = default;
  static std::vector<std::string> stages() { return {"faces", "skin", "hand", "features", "svm"}; }
  /// Fits its SVM (libsvm, RBF, one grid point, probability estimates) on its own features of `frames`, where
  /// frame i shows i % 6 fingers. False (with `error`) when fewer than two classes yield a hand.
  virtual bool train(const std::vector<cv::Mat>& frames, std::string& error) = 0;
  /// One frame: faces (cv::CascadeClassifier on a copy scaled to 240 px wide), skin (the classic (Cb, Cr) Gaussian,
  /// thresholded, faces and the band below them blanked), the hand (the largest blob; its palm centre and radius from
  /// cv::distanceTransform; everything more than 1.5 radii below the centre is the forearm, cut off), features
  /// (cv::HOGDescriptor of the hand's box scaled to 64 x 64) and the SVM's class (-1 below 0.3 probability).
  virtual RefResult run(const cv::Mat& bgr) = 0;
};

}  // namespace gf::cli::bench

/// The module's one entry point: a reference using the cascade file `cascade` (empty: Debian opencv-data's LBP
/// frontal-face cascade, else its Haar one). nullptr, with the reason in `error` (of `error_len` bytes), when no
/// cascade loads.
extern "C" __attribute__((visibility("default"))) gf::cli::bench::RobustReference* gf_bench_robust_reference(
    const char* cascade, char* error, int error_len);
