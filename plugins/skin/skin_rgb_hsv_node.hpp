#pragma once
// SkinRgbHsv — the skin rule of pipeline P2 (TurtleBot paper, skin detection step): a pixel is skin when
// R > G > B and its HSV hue H is in (h_min, h_max) and its saturation S in (s_min, s_max), with the paper's
// H in (2°, 28°) and S in (50, 200) as defaults.
//
// Units: H in degrees (0–360), S on 0–255 (OpenCV's 8-bit scale: S = 255·(max − min)/max). OpenCV's 8-bit HSV
// stores H/2 (0–180), so the paper's (2°, 28°) is (1, 14) there; this node works in degrees and never builds an
// HSV image. Because R > G > B makes R the maximum and B the minimum, H = 60°·(G − B)/(R − B) and
// S = 255·(R − B)/R, and every test is a comparison of products — one fused integer pass per pixel.
//
// Inputs:  FRAME (Frame)
// Outputs: MASK (Mask, 0/255)
// Params:  h_min double [0, 60] = 2, h_max double [0, 60] = 28 (degrees; R > G > B bounds hue to [0°, 60°]),
//          s_min double [0, 255] = 50, s_max double [0, 255] = 200 (all bounds exclusive)
//
//   - id: skin
//     type: SkinRgbHsv
//     inputs: {FRAME: frames}
//     outputs: {MASK: skin}
#include <opencv2/core.hpp>

#include "gf/image_pool.hpp"
#include "gf/param_schema.hpp"

namespace gf {

/// The rule on one image (exposed for benchmarks and the straight-line reference).
void skin_rgb_hsv(const cv::Mat& bgr, cv::Mat& mask, double h_min, double h_max, double s_min, double s_max);

struct SkinRgbHsvParams {
  double h_min = 2, h_max = 28, s_min = 50, s_max = 200;
  static const ParamSchema<SkinRgbHsvParams>& schema();
};

class SkinRgbHsvNode : public Node {
 public:
  static constexpr In<Frame> kFrame{"FRAME", "BGR frame"};
  static constexpr Out<Mask> kMask{"MASK", "skin mask, 0/255"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  SkinRgbHsvParams p_;
  ImagePool masks_;
};

}  // namespace gf
