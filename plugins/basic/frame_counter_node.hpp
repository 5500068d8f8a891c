#pragma once
// FrameCounter — a sink that counts the frames (and, if connected, masks) it receives and logs a summary at
// close: how many, the first and last sequence number, how many sequence numbers were skipped, and the mean
// mask coverage. The demo's last stage.
//
// Inputs:  FRAME (Frame), MASK (Mask, optional)
// Params:  every int [0, 1e9] = 0 (log a line every N frames; 0 = only the summary)
//
//   - id: count
//     type: FrameCounter
//     inputs: {FRAME: frames, MASK: mask}
#include <cstdint>

#include "gf/param_schema.hpp"

namespace gf {

struct FrameCounterParams {
  long long every = 0;
  static const ParamSchema<FrameCounterParams>& schema();
};

class FrameCounterNode : public Node {
 public:
  static constexpr In<Frame> kFrame{"FRAME", "frames to count"};
  static constexpr In<Mask> kMask = optional_in<Mask>("MASK", "masks whose coverage to average");
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;
  Status close() override;

 private:
  std::string id_;
  long long every_ = 0;
  std::uint64_t frames_ = 0, first_ = 0, last_ = 0, gaps_ = 0, masks_ = 0;
  double coverage_sum_ = 0;
};

}  // namespace gf
