#pragma once
// Threshold — a binary mask from the grey level of a frame (cv::cvtColor to grey, then cv::threshold).
//
// Inputs:  FRAME (Frame)
// Outputs: MASK (Mask)
// Params:  threshold double [0, 255] = 128, invert bool = false
//
//   - id: thr
//     type: Threshold
//     inputs: {FRAME: frames}
//     outputs: {MASK: mask}
#include "gf/node.hpp"

namespace gf {

class ThresholdNode : public Node {
 public:
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  double threshold_ = 128;
  bool invert_ = false;
};

}  // namespace gf
