#pragma once
// SkinYCbCrOtsu — pipeline P1's skin step (NAO paper, skin segmentation): BGR to YCbCr, a skin-similarity image
// from a 2-D Gaussian on (Cb, Cr), p = exp(-1/2 (x - m)^T C^-1 (x - m)) scaled to 0..255 — a 256 x 256 lookup table
// built at open, no per-pixel exp — and Otsu's threshold on it. Defaults are the classic YCbCr skin model,
// m = (117.4361, 156.5599), C = [[160.1301, 12.1430], [12.1430, 299.4574]]; `gestureflow fit-skin` fits them from a
// labeled pixel table.
//
// Inputs:  FRAME (Frame)
// Outputs: MASK (Mask, 0/255)
// Params:  mean list of 2 doubles [0, 255], cov list of 4 doubles (row-major, symmetric positive definite),
//          threshold int [0, 255] = 0 (0 = Otsu; else a fixed similarity threshold)
//
//   - id: skin
//     type: SkinYCbCrOtsu
//     inputs: {FRAME: frames}
//     outputs: {MASK: skin}
#include "gf/node.hpp"
#include "skin_model.hpp"

namespace gf {

class SkinYCbCrOtsuNode : public Node {
 public:
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  cv::Mat lut_;
  int threshold_ = 0;
};

}  // namespace gf
