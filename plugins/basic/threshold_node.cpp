#include "threshold_node.hpp"

#include <opencv2/imgproc.hpp>

namespace gf {

NodeSpec ThresholdNode::spec() {
  NodeSpec s;
  s.type = "Threshold";
  s.summary = "Binary mask from grey level (cv::threshold)";
  s.doc = "MASK = 255 where grey(FRAME) > threshold (or <= with invert), else 0.";
  s.input("FRAME", PortType::Frame, "BGR frame");
  s.output("MASK", PortType::Mask, "0/255 mask");
  s.param(param_double("threshold", 128, "grey level").range(0, 255));
  s.param(param_bool("invert", false, "mask the dark side instead"));
  s.example = "- id: thr\n  type: Threshold\n  inputs: {FRAME: frames}\n  outputs: {MASK: mask}";
  return s;
}

Status ThresholdNode::open(const Params& p) {
  threshold_ = p.get<double>("threshold");
  invert_ = p.get<bool>("invert");
  return Status::ok();
}

Status ThresholdNode::process(ProcessContext& ctx) {
  const Frame& f = ctx.in<Frame>("FRAME");
  cv::Mat grey;
  cv::cvtColor(f.bgr, grey, cv::COLOR_BGR2GRAY);
  Mask m;
  cv::threshold(grey, m.mask, threshold_, 255, invert_ ? cv::THRESH_BINARY_INV : cv::THRESH_BINARY);
  ctx.emit("MASK", std::move(m));
  return Status::ok();
}

}  // namespace gf
