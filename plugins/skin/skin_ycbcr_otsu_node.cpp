#include "skin_ycbcr_otsu_node.hpp"

#include <opencv2/imgproc.hpp>

namespace gf {

NodeSpec SkinYCbCrOtsuNode::spec() {
  NodeSpec s;
  s.type = "SkinYCbCrOtsu";
  s.summary = "P1 skin: Gaussian (Cb,Cr) similarity via a 256x256 table, Otsu threshold";
  s.doc = "Pipeline P1's skin segmentation. p = exp(-1/2 (x-m)^T C^-1 (x-m)) on (Cb, Cr), scaled to 0-255 through a "
          "lookup table; Otsu's threshold on it (or a fixed one). Fit mean/cov with `gestureflow fit-skin`.";
  s.input("FRAME", PortType::Frame, "BGR frame");
  s.output("MASK", PortType::Mask, "skin mask, 0/255");
  s.param(param_doubles("mean", {117.4361, 156.5599}, "Gaussian mean (Cb, Cr)").size(2).range(0, 255));
  s.param(param_doubles("cov", {160.1301, 12.1430, 12.1430, 299.4574}, "covariance, row-major 2x2").size(4).range(-1e6, 1e6));
  s.param(param_int("threshold", 0, "similarity threshold (0 = Otsu)").range(0, 255));
  s.example = "- id: skin\n  type: SkinYCbCrOtsu\n  inputs: {FRAME: frames}\n  outputs: {MASK: skin}";
  return s;
}

Status SkinYCbCrOtsuNode::open(const Params& p) {
  SkinGaussian g;
  auto m = p.get<std::vector<double>>("mean");
  auto c = p.get<std::vector<double>>("cov");
  g.mean = {m[0], m[1]};
  g.cov = {c[0], c[1], c[2], c[3]};
  if (auto why = check_model(g); !why.empty()) return Status::error(why);
  lut_ = similarity_lut(g);
  threshold_ = p.get<int>("threshold");
  return Status::ok();
}

Status SkinYCbCrOtsuNode::process(ProcessContext& ctx) {
  cv::Mat sim;
  similarity_map(ctx.in<Frame>("FRAME").bgr, lut_, sim);
  Mask m;
  if (threshold_ > 0)
    cv::threshold(sim, m.mask, threshold_, 255, cv::THRESH_BINARY);
  else
    cv::threshold(sim, m.mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  ctx.emit("MASK", std::move(m));
  return Status::ok();
}

}  // namespace gf
