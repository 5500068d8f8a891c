#pragma once
// Blend — the weighted sum of two frames of the same size (cv::addWeighted). Its two inputs are aligned by the
// runtime on one sequence number; Blend checks that and fails loudly if it ever receives frames of two
// different sequence numbers, so graph tests can prove the alignment.
//
// Inputs:  A (Frame), B (Frame)
// Outputs: OUT (Frame)
// Params:  alpha double [0, 1] = 0.5 (weight of A; B gets 1 - alpha)
//
//   - id: mix
//     type: Blend
//     inputs: {A: left, B: right}
//     outputs: {OUT: mixed}
#include "gf/param_schema.hpp"

namespace gf {

struct BlendParams {
  double alpha = 0.5;
  static const ParamSchema<BlendParams>& schema();
};

class BlendNode : public Node {
 public:
  static constexpr In<Frame> kA{"A", "first frame"};
  static constexpr In<Frame> kB{"B", "second frame, same size"};
  static constexpr Out<Frame> kOut{"OUT", "blended frame"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  BlendParams p_;
};

}  // namespace gf
