#pragma once
// SkinYCbCrOtsu — pipeline P1's skin step (NAO paper, skin segmentation): BGR to YCbCr, a skin-similarity image
// from a 2-D Gaussian on (Cb, Cr), p = exp(-1/2 (x - m)^T C^-1 (x - m)) scaled to 0..255 — a 256 x 256 lookup table
// built at open, no per-pixel exp — and Otsu's threshold on it. Defaults are the classic YCbCr skin model,
// m = (117.4361, 156.5599), C = [[160.1301, 12.1430], [12.1430, 299.4574]]. Its trainer fits m and C from a labeled
// pixel table: `gestureflow train --type SkinYCbCrOtsu --data TABLE [--out skin.model]` (alias: `gestureflow
// fit-skin TABLE`); a `model` file, when set, replaces mean/cov.
//
// Inputs:  FRAME (Frame)
// Outputs: MASK (Mask, 0/255)
// Params:  mean list of 2 doubles [0, 255], cov list of 4 doubles (row-major, symmetric positive definite),
//          threshold int [0, 255] = 0 (0 = Otsu; else a fixed similarity threshold), model string = "" (a fitted file)
//
//   - id: skin
//     type: SkinYCbCrOtsu
//     inputs: {FRAME: frames}
//     outputs: {MASK: skin}
#include "gf/image_pool.hpp"
#include "gf/param_schema.hpp"
#include "skin_model.hpp"

namespace gf {

struct SkinYCbCrOtsuParams {
  std::vector<double> mean{117.4361, 156.5599};
  std::vector<double> cov{160.1301, 12.1430, 12.1430, 299.4574};
  int threshold = 0;
  std::string model;
  static const ParamSchema<SkinYCbCrOtsuParams>& schema();
};

class SkinYCbCrOtsuNode : public Node {
 public:
  static constexpr In<Frame> kFrame{"FRAME", "BGR frame"};
  static constexpr Out<Mask> kMask{"MASK", "skin mask, 0/255"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  cv::Mat lut_;
  int threshold_ = 0;
  cv::Mat ycrcb_, sim_;  // per-frame scratch, kept
  ImagePool masks_;
};

/// The skin model file the trainer writes and the node reads (`gestureflow_model: 1, kind: skin_gaussian`).
void write_skin_model(const std::string& path, const SkinGaussian& g, const YAML::Node& training);
SkinGaussian read_skin_model(const std::string& path);

}  // namespace gf
