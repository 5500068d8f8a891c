#include "threshold_node.hpp"

#include <opencv2/imgproc.hpp>

namespace gf {

const ParamSchema<ThresholdParams>& ThresholdParams::schema() {
  static const auto s = ParamSchema<ThresholdParams>::build([](auto& d) {
    d.field(&ThresholdParams::threshold, "threshold", "grey level").range(0, 255);
    d.field(&ThresholdParams::invert, "invert", "mask the dark side instead");
  });
  return s;
}

NodeSpec ThresholdNode::spec() {
  NodeSpec s;
  s.type = "Threshold";
  s.summary = "Binary mask from grey level (cv::threshold)";
  s.doc = "MASK = 255 where grey(FRAME) > threshold (or <= with invert), else 0.";
  s.input(kFrame).output(kMask).params_from(ThresholdParams::schema());
  s.example = "- id: thr\n  type: Threshold\n  inputs: {FRAME: frames}\n  outputs: {MASK: mask}";
  return s;
}

Status ThresholdNode::open(const Params& p) {
  p_ = ThresholdParams::schema().read(p);
  return Status::ok();
}

Status ThresholdNode::process(ProcessContext& ctx) {
  const Frame& f = ctx.in(kFrame);
  cv::Mat grey;
  cv::cvtColor(f.bgr, grey, cv::COLOR_BGR2GRAY);
  Mask m;
  cv::threshold(grey, m.mask, p_.threshold, 255, p_.invert ? cv::THRESH_BINARY_INV : cv::THRESH_BINARY);
  ctx.emit(kMask, std::move(m));
  return Status::ok();
}

}  // namespace gf
