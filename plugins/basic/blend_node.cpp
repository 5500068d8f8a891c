#include "blend_node.hpp"

#include <opencv2/core.hpp>

namespace gf {

NodeSpec BlendNode::spec() {
  NodeSpec s;
  s.type = "Blend";
  s.summary = "Weighted sum of two aligned frames (cv::addWeighted)";
  s.doc = "OUT = alpha*A + (1-alpha)*B. Fails if A and B differ in sequence number or size.";
  s.input("A", PortType::Frame, "first frame");
  s.input("B", PortType::Frame, "second frame, same size");
  s.output("OUT", PortType::Frame, "blended frame");
  s.param(param_double("alpha", 0.5, "weight of A").range(0, 1));
  s.example = "- id: mix\n  type: Blend\n  inputs: {A: left, B: right}\n  outputs: {OUT: mixed}";
  return s;
}

Status BlendNode::open(const Params& p) {
  alpha_ = p.get<double>("alpha");
  return Status::ok();
}

Status BlendNode::process(ProcessContext& ctx) {
  const Packet& a = ctx.input("A");
  const Packet& b = ctx.input("B");
  if (a.seq() != b.seq())
    return Status::error("inputs from different frames: A is frame " + std::to_string(a.seq()) + ", B is frame " +
                         std::to_string(b.seq()));
  const Frame& fa = a.get<Frame>();
  const Frame& fb = b.get<Frame>();
  if (fa.bgr.size() != fb.bgr.size() || fa.bgr.type() != fb.bgr.type())
    return Status::error("A and B differ in size or type");
  Frame out;
  out.source = fa.source;
  out.label = fa.label;
  out.truth_mask = fa.truth_mask;
  // A fresh buffer: packets are immutable and shared, so never write into an input's pixels.
  cv::addWeighted(fa.bgr, alpha_, fb.bgr, 1.0 - alpha_, 0.0, out.bgr);
  ctx.emit("OUT", std::move(out));
  return Status::ok();
}

}  // namespace gf
