#include "blend_node.hpp"

#include <opencv2/core.hpp>

namespace gf {

const ParamSchema<BlendParams>& BlendParams::schema() {
  static const auto s = ParamSchema<BlendParams>::build(
      [](auto& d) { d.field(&BlendParams::alpha, "alpha", "weight of A").range(0, 1); });
  return s;
}

NodeSpec BlendNode::spec() {
  NodeSpec s;
  s.type = "Blend";
  s.summary = "Weighted sum of two aligned frames (cv::addWeighted)";
  s.doc = "OUT = alpha*A + (1-alpha)*B. Fails if A and B differ in sequence number or size.";
  s.input(kA).input(kB).output(kOut).params_from(BlendParams::schema());
  s.example = "- id: mix\n  type: Blend\n  inputs: {A: left, B: right}\n  outputs: {OUT: mixed}";
  return s;
}

Status BlendNode::open(const Params& p) {
  p_ = BlendParams::schema().read(p);
  return Status::ok();
}

Status BlendNode::process(ProcessContext& ctx) {
  const Packet& a = ctx.packet(kA);
  const Packet& b = ctx.packet(kB);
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
  cv::addWeighted(fa.bgr, p_.alpha, fb.bgr, 1.0 - p_.alpha, 0.0, out.bgr);
  ctx.emit(kOut, std::move(out));
  return Status::ok();
}

}  // namespace gf
