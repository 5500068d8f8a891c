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
#include "gf/param_schema.hpp"

namespace gf {

struct ThresholdParams {
  double threshold = 128;
  bool invert = false;
  static const ParamSchema<ThresholdParams>& schema();
};

class ThresholdNode : public Node {
 public:
  static constexpr In<Frame> kFrame{"FRAME", "BGR frame"};
  static constexpr Out<Mask> kMask{"MASK", "0/255 mask"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  ThresholdParams p_;
};

}  // namespace gf
