#pragma once
// SyntheticSource — generated frames for demos, tests and benchmarks: a disc moving over a gradient
// (`moving_disc`), uniform noise (`noise`) or a flat grey image (`blank`). Frame n has sequence number n and
// timestamp n / fps. With `live: true` it is paced to the wall clock and its output defaults to `latest`.
//
// Outputs: FRAME (Frame)
// Params:  count int [0, 1e9] = 100 (0 = endless), width int [16, 8192] = 640, height int [16, 8192] = 480,
//          fps double (0, 1000] = 30, pattern enum moving_disc|noise|blank = moving_disc, seed int = 1,
//          live bool = false, share bool = false (emit the same pixels every frame: no per-frame drawing)
//
//   - id: src
//     type: SyntheticSource
//     params: {count: 300, width: 640, height: 480}
//     outputs: {FRAME: frames}
#include <opencv2/core.hpp>

#include "gf/param_schema.hpp"

namespace gf {

struct SyntheticSourceParams {
  long long count = 100;
  int width = 640, height = 480;
  double fps = 30;
  std::string pattern = "moving_disc";
  long long seed = 1;
  bool live = false, share = false;
  static const ParamSchema<SyntheticSourceParams>& schema();
};

class SyntheticSourceNode : public Node {
 public:
  static constexpr Out<Frame> kFrame{"FRAME", "generated BGR frame"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  long long count_ = 0, n_ = 0;
  int w_ = 0, h_ = 0;
  double fps_ = 30;
  std::string pattern_;
  bool live_ = false, share_ = false;
  cv::Mat background_, shared_;
  cv::RNG rng_;
  double t0_ = 0;
};

}  // namespace gf
