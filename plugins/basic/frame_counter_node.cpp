#include "frame_counter_node.hpp"

#include <opencv2/core.hpp>

#include "gf/log.hpp"

namespace gf {

const ParamSchema<FrameCounterParams>& FrameCounterParams::schema() {
  static const auto s = ParamSchema<FrameCounterParams>::build([](auto& d) {
    d.field(&FrameCounterParams::every, "every", "log a progress line every N frames (0 = summary only)").range(0, 1e9);
  });
  return s;
}

NodeSpec FrameCounterNode::spec() {
  NodeSpec s;
  s.type = "FrameCounter";
  s.summary = "Sink that counts frames (and mask coverage) and logs a summary";
  s.doc = "Logs at close: frames received, first/last sequence number, skipped sequence numbers, mean mask coverage.";
  s.input(kFrame).input(kMask).params_from(FrameCounterParams::schema());
  s.example = "- id: count\n  type: FrameCounter\n  inputs: {FRAME: frames, MASK: mask}";
  return s;
}

Status FrameCounterNode::open(const Params& p) {
  every_ = FrameCounterParams::schema().read(p).every;
  return Status::ok();
}

Status FrameCounterNode::process(ProcessContext& ctx) {
  id_ = ctx.node_id();
  const std::uint64_t seq = ctx.seq();
  if (frames_ == 0)
    first_ = seq;
  else if (seq > last_ + 1)
    gaps_ += seq - last_ - 1;
  last_ = seq;
  ++frames_;
  if (ctx.has(kMask)) {
    const Mask& m = ctx.in(kMask);
    if (!m.mask.empty()) {
      coverage_sum_ += static_cast<double>(cv::countNonZero(m.mask)) / static_cast<double>(m.mask.total());
      ++masks_;
    }
  }
  if (every_ > 0 && frames_ % static_cast<std::uint64_t>(every_) == 0)
    log().info("{}: {} frames (last seq {})", id_, frames_, seq);
  return Status::ok();
}

Status FrameCounterNode::close() {
  if (masks_ > 0)
    log().info("{}: {} frames, seq {}..{}, {} skipped, mean mask coverage {:.1f}%", id_, frames_, first_, last_, gaps_,
               100.0 * coverage_sum_ / static_cast<double>(masks_));
  else
    log().info("{}: {} frames, seq {}..{}, {} skipped", id_, frames_, first_, last_, gaps_);
  return Status::ok();
}

}  // namespace gf
