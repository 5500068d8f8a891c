#pragma once
// Identity — passes frames through unchanged (the same shared pixels). For debugging and testing a graph, like
// GStreamer's `identity`: it can sleep per frame, fail on chosen frames (returning an error or throwing) to
// exercise `on_error`, and drop frames to exercise stream alignment.
//
// Inputs:  IN (Frame)
// Outputs: OUT (Frame)
// Params:  sleep_ms double [0, 600000] = 0, fail_every int [0, 1e9] = 0 (0 = never), fail_offset int = 0,
//          throw bool = false, drop_every int [0, 1e9] = 0 (emit nothing for frames with seq % n == offset)
//
//   - id: pass
//     type: Identity
//     inputs: {IN: frames}
//     outputs: {OUT: frames2}
#include "gf/param_schema.hpp"

namespace gf {

struct IdentityParams {
  double sleep_ms = 0;
  long long fail_every = 0, fail_offset = 0;
  bool throws = false;
  long long drop_every = 0, drop_offset = 0;
  static const ParamSchema<IdentityParams>& schema();
};

class IdentityNode : public Node {
 public:
  static constexpr In<Frame> kIn{"IN", "any frame"};
  static constexpr Out<Frame> kOut{"OUT", "the same frame"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  double sleep_ms_ = 0;
  long long fail_every_ = 0, fail_offset_ = 0, drop_every_ = 0, drop_offset_ = 0;
  bool throw_ = false;
};

}  // namespace gf
